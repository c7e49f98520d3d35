#include "treevo/envs/cartpole.hpp"

#include "cartpole_physics.hpp"
#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

void CartPole::start(Rng& rng) {
  for (double& v : state_) v = rng.uniform(-0.05, 0.05);
  terminated_ = false;
}

StepResult CartPole::advance(const double* action) {
  const int a = discrete_action(kTraits.id, action, kTraits.discrete_actions);
  state_ = cartpole::euler_step(state_, a == 1 ? cartpole::force_mag : -cartpole::force_mag);
  const auto [x, x_dot, theta, theta_dot] = state_;
  const bool terminated = x < -cartpole::x_threshold || x > cartpole::x_threshold ||
                          theta < -cartpole::theta_threshold_radians || theta > cartpole::theta_threshold_radians;
  // Gymnasium rewards the terminating step, and only that one, once terminated.
  const double reward = !terminated || !terminated_ ? 1.0 : 0.0;
  terminated_ = terminated_ || terminated;
  return {reward, terminated};
}

}  // namespace treevo
