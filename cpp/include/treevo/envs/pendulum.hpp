#pragma once
// Pendulum-v1 with Gymnasium 1.x's reference dynamics (gymnasium/envs/
// classic_control/pendulum.py, g = 10): a torque u in [-2, 2] (the action,
// clipped); thdot += (15 sin(th) + 3 u) * 0.05 clipped to +-8, th += thdot *
// 0.05. Reward -(normalize(th)^2 + 0.1 thdot^2 + 0.001 u^2), where normalize
// maps the angle into [-pi, pi) (th = 0 is upright) and the reward uses the
// state before the step. It never terminates; the time limit is 200 steps and
// there is no reward threshold.
//
// Precision: the action is taken as Gymnasium's float32 action (rounded to
// float32), and the terms NumPy 2 computes in float32 for a float32 action
// (3 u and 0.001 u^2) are rounded to float32 as there; everything else is
// float64. Without this, episodes drift from Gymnasium's by ~1e-3.
//
// State: (th, thdot), th unnormalised. reset draws th from U(-pi, pi) and
// thdot from U(-1, 1). Observation: (cos th, sin th, thdot) in float64;
// Gymnasium returns it rounded to float32.
#include "treevo/envs/state_env.hpp"

namespace treevo {

class Pendulum final : public StateEnv<Pendulum, 2> {
 public:
  static constexpr EnvTraits kTraits{.id = "Pendulum-v1", .observation_dim = 3,
                                     .box_low = -2.0, .box_high = 2.0, .max_episode_steps = 200,
                                     .reward_threshold = std::nullopt};
  // state_: (th, thdot), Gymnasium's env.unwrapped.state.

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);
  void observe(double* obs) const;
};

}  // namespace treevo
