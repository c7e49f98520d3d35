#include "treevo/envs/cartpole_swingup.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cartpole_physics.hpp"
#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

void CartPoleSwingUp::start(Rng& rng) {
  for (double& v : state_) v = rng.uniform(-0.05, 0.05);
  state_[2] += std::numbers::pi;  // hanging down
}

StepResult CartPoleSwingUp::advance(const double* action) {
  const int a = discrete_action(kTraits.id, action, kTraits.discrete_actions);
  state_ = cartpole::euler_step(state_, a == 1 ? cartpole::force_mag : -cartpole::force_mag);
  const double x = state_[0];
  const bool terminated = x < -cartpole::x_threshold || x > cartpole::x_threshold;
  const double reward = (1.0 + std::cos(state_[2])) / 2.0;
  return {reward, terminated};
}

void CartPoleSwingUp::observe(double* obs) const {
  const auto [x, x_dot, theta, theta_dot] = state_;
  obs[0] = x;
  obs[1] = x_dot;
  obs[2] = std::cos(theta);
  obs[3] = std::sin(theta);
  obs[4] = theta_dot;
}

}  // namespace treevo
