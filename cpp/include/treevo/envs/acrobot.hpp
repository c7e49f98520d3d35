#pragma once
// Acrobot-v1 with Gymnasium 1.x's reference dynamics (gymnasium/envs/
// classic_control/acrobot.py): two links swung from a fixed joint by a torque
// of -1, 0 or +1 (actions 0, 1, 2) at the second joint; the "book" equations
// of motion (Gymnasium's default book_or_nips choice, no torque noise),
// integrated by one classical RK4 step of dt = 0.2 s; the joint angles wrapped
// into [-pi, pi] and the velocities clipped to +-4 pi and +-9 pi. Reward -1
// per step and 0 on the terminating step, termination when the free end is
// more than one link length above the pivot (-cos(t1) - cos(t1 + t2) > 1),
// a time limit of 500 steps and a reward threshold of -100.
//
// State: (theta1, theta2, dtheta1, dtheta2). reset draws each from
// U(-0.1, 0.1) rounded to float32, as Gymnasium stores its reset state in
// float32 (the dynamics then run in float64). Observation: (cos theta1,
// sin theta1, cos theta2, sin theta2, dtheta1, dtheta2) in float64; Gymnasium
// returns it rounded to float32.
#include "treevo/envs/state_env.hpp"

namespace treevo {

class Acrobot final : public StateEnv<Acrobot, 4> {
 public:
  static constexpr EnvTraits kTraits{.id = "Acrobot-v1", .observation_dim = 6,
                                     .discrete_actions = 3, .max_episode_steps = 500, .reward_threshold = -100.0};
  // state_: (theta1, theta2, dtheta1, dtheta2), Gymnasium's env.unwrapped.state.

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);
  void observe(double* obs) const;
};

}  // namespace treevo
