#include "treevo/envs/cartpole.hpp"

#include <algorithm>

#include "cartpole_physics.hpp"
#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

void CartPole::reset(std::uint64_t seed, double* obs) {
  Rng rng(seed);
  for (double& v : state_) v = rng.uniform(-0.05, 0.05);
  terminated_ = false;
  observe(obs);
}

StepResult CartPole::step(const double* action, double* obs) {
  const int a = discrete_action(kId, action, 2);
  state_ = cartpole::euler_step(state_, a == 1 ? cartpole::force_mag : -cartpole::force_mag);
  const auto [x, x_dot, theta, theta_dot] = state_;
  const bool terminated = x < -cartpole::x_threshold || x > cartpole::x_threshold ||
                          theta < -cartpole::theta_threshold_radians || theta > cartpole::theta_threshold_radians;
  // Gymnasium rewards the terminating step, and only that one, once terminated.
  const double reward = !terminated || !terminated_ ? 1.0 : 0.0;
  terminated_ = terminated_ || terminated;
  observe(obs);
  return {reward, terminated};
}

void CartPole::observe(double* obs) const { std::copy(state_.begin(), state_.end(), obs); }

}  // namespace treevo
