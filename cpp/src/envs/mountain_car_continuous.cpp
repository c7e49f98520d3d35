#include "treevo/envs/mountain_car_continuous.hpp"

#include <algorithm>
#include <cmath>

#include "env_support.hpp"
#include "mountain_car_track.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

namespace {

using namespace envs_detail::mountain_car;

constexpr double min_action = -1.0;
constexpr double max_action = 1.0;
constexpr double goal_position = 0.45;
constexpr double power = 0.0015;

// A Gymnasium value that is a NumPy float32 or float64 scalar (a Python float
// behaves as float64 in arithmetic but, being "weak", takes a float32
// partner's type in NumPy 2). Only the kind matters: the value is a double.
struct Typed {
  double v;
  bool f32;
};

// `bound` in the value's type: a Python float compared with a float32 is
// first rounded to float32.
double as_operand(double bound, bool in_float32) { return in_float32 ? f32(bound) : bound; }

}  // namespace

void MountainCarContinuous::start(Rng& rng) {
  state_ = {rng.uniform(-0.6, -0.4), 0.0};
}

// Continuous_MountainCarEnv.step line by line, tracking which values NumPy
// holds as float32 (see the header).
StepResult MountainCarContinuous::advance(const double* action) {
  const double a = f32(action[0]);  // Gymnasium's actions are float32
  // np.array(..., float32) after a step; a float64 array after reset.
  const bool state_f32 = is_float32(state_[0]) && is_float32(state_[1]);

  // force = min(max(action[0], -1.0), 1.0): the float32 action, or the Python bound when clipped.
  const bool force_f32 = a >= min_action && a <= max_action;
  const double force = std::min(std::max(a, min_action), max_action);

  // velocity += force * power - 0.0025 * math.cos(3 * position)
  const double pushed = force_f32 ? f32(force * f32(power)) : force * power;
  const double three_position = state_f32 ? f32(3 * state_[0]) : 3 * state_[0];
  const double slope = 0.0025 * std::cos(three_position);  // a Python float
  const double dv = force_f32 ? f32(pushed - f32(slope)) : pushed - slope;
  Typed velocity = state_f32 ? Typed{f32(state_[1] + f32(dv)), true} : Typed{state_[1] + dv, false};

  // Clipping assigns Python floats.
  if (velocity.v > as_operand(max_speed, velocity.f32)) velocity = {max_speed, false};
  if (velocity.v < as_operand(-max_speed, velocity.f32)) velocity = {-max_speed, false};

  // position += velocity: a float32 position stays float32 (the Python-float velocity is weak).
  Typed position = state_f32 ? Typed{f32(state_[0] + f32(velocity.v)), true} : Typed{state_[0] + velocity.v, false};
  if (position.v > as_operand(max_position, position.f32)) position = {max_position, false};
  if (position.v < as_operand(min_position, position.f32)) position = {min_position, false};
  if (position.v == as_operand(min_position, position.f32) && velocity.v < 0) velocity = {0.0, false};

  const bool terminated = position.v >= as_operand(goal_position, position.f32) && velocity.v >= goal_velocity;
  double reward = terminated ? 100.0 : 0.0;
  reward -= a * a * 0.1;  // of the unclipped action, as Gymnasium does

  state_ = {f32(position.v), f32(velocity.v)};  // Gymnasium stores the state as float32
  return {reward, terminated};
}

}  // namespace treevo
