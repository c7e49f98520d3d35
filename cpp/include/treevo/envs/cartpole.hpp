#pragma once
// CartPole-v1 with Gymnasium 1.x's reference dynamics (gymnasium/envs/
// classic_control/cartpole.py): euler integration at tau = 0.02 s, a push of
// +-10 N (action 1 right, 0 left), reward +1 per step including the
// terminating one, termination when |x| > 2.4 or |theta| > 12 degrees, a time
// limit of 500 steps and a reward threshold of 475.
//
// State and observation: (x, x_dot, theta, theta_dot), theta = 0 upright.
// reset draws each from U(-0.05, 0.05) with treevo::Rng (Gymnasium's
// distribution, not its numbers). Observations are the float64 state;
// Gymnasium returns the same state rounded to float32.
//
// As in Gymnasium, a step after termination gives reward 0 (it warns that such
// steps are undefined); reset and set_state clear that.
#include "treevo/envs/state_env.hpp"

#include <span>

namespace treevo {

class CartPole final : public StateEnv<CartPole, 4> {
 public:
  static constexpr EnvTraits kTraits{.id = "CartPole-v1", .observation_dim = 4,
                                     .discrete_actions = 2, .max_episode_steps = 500, .reward_threshold = 475.0};
  // state_: (x, x_dot, theta, theta_dot), Gymnasium's env.unwrapped.state.
  void set_state(std::span<const double> state, double* obs) override {
    StateEnv::set_state(state, obs);
    terminated_ = false;  // a state set from outside has not terminated yet
  }

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);

  bool terminated_ = false;  // Gymnasium's steps_beyond_terminated is not None
};

}  // namespace treevo
