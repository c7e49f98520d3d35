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
  static constexpr std::string_view kId = "CartPole-v1";

  int observation_dim() const override { return 4; }
  ActionSpace action_space() const override { return ActionSpace::discrete(2); }
  int max_episode_steps() const override { return 500; }
  std::optional<double> reward_threshold() const override { return 475.0; }

  void reset(std::uint64_t seed, double* obs) override;
  StepResult step(const double* action, double* obs) override;
  // get_state() / set_state(): (x, x_dot, theta, theta_dot), Gymnasium's env.unwrapped.state.
  void set_state(std::span<const double> state, double* obs) override {
    StateEnv::set_state(state, obs);
    terminated_ = false;  // a state set from outside has not terminated yet
  }

 private:
  friend StateEnv<CartPole, 4>;  // calls observe
  void observe(double* obs) const;

  bool terminated_ = false;  // Gymnasium's steps_beyond_terminated is not None
};

}  // namespace treevo
