#pragma once
// CartPoleSwingUp-v1: treevo's cart-pole swing-up, the thesis' motivating
// discontinuous task (§1.4): the pole starts hanging down and must be swung
// up, then balanced. A good policy switches between two behaviours (pump
// energy, then balance), which a tree expresses with one split.
//
// Dynamics: CartPole-v1's exactly (same constants, same euler step at
//   tau = 0.02 s; the cart-pole equations hold at every angle).
// Actions: Discrete(2) as in CartPole-v1: 0 pushes the cart left, 1 right,
//   with 10 N. There is no zero-force action, so CartPole policies and this
//   task share one action interface.
// Start: x, x_dot, theta_dot from U(-0.05, 0.05) and theta = pi + U(-0.05,
//   0.05), i.e. hanging down (theta = 0 is upright).
// Reward: (1 + cos theta) / 2 per step, of the state after the step: 1 upright,
//   0 hanging down, never negative, so leaving the track early never pays.
// Termination: the cart leaves the track, |x| > 2.4 (the pole may turn freely).
// Time limit: 500 steps (10 s). Reward threshold: 400, i.e. a mean of 0.8
//   per step, which takes swinging up within a couple of seconds and staying
//   near upright for the rest of the episode.
// State: (x, x_dot, theta, theta_dot), theta not wrapped.
// Observation: (x, x_dot, cos theta, sin theta, theta_dot), so the angle wraps
//   smoothly.
//
// python/treevo/swingup.py is the same task in pure Python
// (treevo/CartPoleSwingUpPy-v1) for comparison.
#include "treevo/envs/state_env.hpp"

namespace treevo {

class CartPoleSwingUp final : public StateEnv<CartPoleSwingUp, 4> {
 public:
  static constexpr EnvTraits kTraits{.id = "CartPoleSwingUp-v1", .observation_dim = 5,
                                     .discrete_actions = 2, .max_episode_steps = 500, .reward_threshold = 400.0};
  // state_: (x, x_dot, theta, theta_dot).

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);
  void observe(double* obs) const;
};

}  // namespace treevo
