#pragma once
// MountainCarContinuous-v0 with Gymnasium 1.x's reference dynamics
// (gymnasium/envs/classic_control/continuous_mountain_car.py): a force in
// [-1, 1] (the action, clipped), velocity += force * 0.0015 - 0.0025
// cos(3 position) clipped to +-0.07, position += velocity clipped to
// [-1.2, 0.6] (hitting the left wall stops the car). Reward -0.1 action^2 per
// step (of the unclipped action), +100 on reaching the goal; termination when
// position >= 0.45 with velocity >= 0; a time limit of 999 steps and a reward
// threshold of 90.
//
// Precision: Gymnasium stores this env's state in float32 after every step,
// and under NumPy 2 several terms are float32 arithmetic (a float32 operand
// with a Python float stays float32). This reproduces those roundings for a
// float32 action (Gymnasium's action dtype: the action is first rounded to
// float32), which is what keeps a 999-step episode within 1e-6 of Gymnasium's.
// A state whose position and velocity are both float32 values is taken to be
// Gymnasium's float32 state (any state after a step); otherwise (after reset,
// whose position is a float64 draw) the step runs in float64 as Gymnasium's
// first step does.
//
// State and observation: (position, velocity). reset draws position from
// U(-0.6, -0.4) with velocity 0.
#include "treevo/envs/state_env.hpp"

namespace treevo {

class MountainCarContinuous final : public StateEnv<MountainCarContinuous, 2> {
 public:
  static constexpr EnvTraits kTraits{.id = "MountainCarContinuous-v0", .observation_dim = 2, .box_low = -1.0,
                                     .box_high = 1.0, .max_episode_steps = 999, .reward_threshold = 90.0};
  // state_: (position, velocity), Gymnasium's env.unwrapped.state.

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);
};

}  // namespace treevo
