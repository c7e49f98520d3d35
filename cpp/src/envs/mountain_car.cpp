#include "treevo/envs/mountain_car.hpp"

#include <algorithm>
#include <cmath>

#include "env_support.hpp"
#include "mountain_car_track.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

namespace {

using namespace envs_detail::mountain_car;

constexpr double goal_position = 0.5;
constexpr double force = 0.001;
constexpr double gravity = 0.0025;

}  // namespace

void MountainCar::start(Rng& rng) {
  state_ = {rng.uniform(-0.6, -0.4), 0.0};
}

StepResult MountainCar::advance(const double* action) {
  const int a = discrete_action(kTraits.id, action, kTraits.discrete_actions);
  auto [position, velocity] = state_;
  velocity += (a - 1) * force + std::cos(3 * position) * (-gravity);
  velocity = std::clamp(velocity, -max_speed, max_speed);
  position += velocity;
  position = std::clamp(position, min_position, max_position);
  if (position == min_position && velocity < 0) velocity = 0.0;  // the left wall stops the car
  const bool terminated = position >= goal_position && velocity >= goal_velocity;
  state_ = {position, velocity};
  return {-1.0, terminated};
}

}  // namespace treevo
