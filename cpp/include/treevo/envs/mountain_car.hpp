#pragma once
// MountainCar-v0 with Gymnasium 1.x's reference dynamics (gymnasium/envs/
// classic_control/mountain_car.py): an under-powered car in a valley,
// velocity += (action - 1) * 0.001 - 0.0025 cos(3 position) clipped to
// +-0.07, position += velocity clipped to [-1.2, 0.6] (hitting the left wall
// stops the car). Actions 0, 1, 2 push left, not at all, right. Reward -1 per
// step, termination when position >= 0.5 with velocity >= 0, a time limit of
// 200 steps and a reward threshold of -110.
//
// State and observation: (position, velocity). reset draws position from
// U(-0.6, -0.4) with velocity 0. Gymnasium computes in float64 and returns the
// state rounded to float32; the observation here is the float64 state.
#include "treevo/envs/state_env.hpp"

namespace treevo {

class MountainCar final : public StateEnv<MountainCar, 2> {
 public:
  static constexpr EnvTraits kTraits{.id = "MountainCar-v0", .observation_dim = 2,
                                     .discrete_actions = 3, .max_episode_steps = 200, .reward_threshold = -110.0};
  // state_: (position, velocity), Gymnasium's env.unwrapped.state.

 private:
  friend StateEnv;
  void start(Rng& rng);
  StepResult advance(const double* action);
};

}  // namespace treevo
