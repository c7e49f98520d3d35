#include "treevo/envs/pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

namespace {

using std::numbers::pi;

constexpr double max_speed = 8;
constexpr double max_torque = 2.0;
constexpr double dt = 0.05;
constexpr double g = 10.0;
constexpr double m = 1.0;
constexpr double l = 1.0;

double angle_normalize(double x) { return floor_mod(x + pi, 2 * pi) - pi; }

}  // namespace

void Pendulum::start(Rng& rng) {
  const double th = rng.uniform(-pi, pi);
  const double thdot = rng.uniform(-1.0, 1.0);
  state_ = {th, thdot};
}

// PendulumEnv.step for a float32 action: u and the terms NumPy computes from
// it alone (u**2 * 0.001 and 3.0 * u) are float32, the rest float64.
StepResult Pendulum::advance(const double* action) {
  const auto [th, thdot] = state_;
  const double u = std::clamp(f32(action[0]), -max_torque, max_torque);
  const double costs = angle_normalize(th) * angle_normalize(th) + 0.1 * (thdot * thdot) + f32(f32(0.001) * f32(u * u));
  double newthdot = thdot + (3 * g / (2 * l) * std::sin(th) + f32(3.0 / (m * (l * l)) * u)) * dt;
  newthdot = std::clamp(newthdot, -max_speed, max_speed);
  const double newth = th + newthdot * dt;
  state_ = {newth, newthdot};
  return {-costs, false};
}

void Pendulum::observe(double* obs) const {
  obs[0] = std::cos(state_[0]);
  obs[1] = std::sin(state_[0]);
  obs[2] = state_[1];
}

}  // namespace treevo
