#include "treevo/envs/mountain_car.hpp"

#include <algorithm>
#include <cmath>

#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

namespace {

constexpr double min_position = -1.2;
constexpr double max_position = 0.6;
constexpr double max_speed = 0.07;
constexpr double goal_position = 0.5;
constexpr double goal_velocity = 0.0;
constexpr double force = 0.001;
constexpr double gravity = 0.0025;

}  // namespace

void MountainCar::reset(std::uint64_t seed, double* obs) {
  Rng rng(seed);
  state_ = {rng.uniform(-0.6, -0.4), 0.0};
  observe(obs);
}

StepResult MountainCar::step(const double* action, double* obs) {
  const int a = discrete_action(kId, action, 3);
  auto [position, velocity] = state_;
  velocity += (a - 1) * force + std::cos(3 * position) * (-gravity);
  velocity = std::clamp(velocity, -max_speed, max_speed);
  position += velocity;
  position = std::clamp(position, min_position, max_position);
  if (position == min_position && velocity < 0) velocity = 0.0;  // the left wall stops the car
  const bool terminated = position >= goal_position && velocity >= goal_velocity;
  state_ = {position, velocity};
  observe(obs);
  return {-1.0, terminated};
}

void MountainCar::observe(double* obs) const { std::copy(state_.begin(), state_.end(), obs); }

}  // namespace treevo
