#pragma once
// Helpers shared by the native environment implementations (private to cpp/src/envs).
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace treevo::envs_detail {

// The double nearest to rounding `x` to float32: NumPy 2 computes some of
// Gymnasium's terms in float32 (a float32 operand with a Python float stays
// float32), and reproducing a float32 operation as "exact in double, then
// rounded" gives IEEE float32's result for +, -, * and / (double has more than
// 2 * 24 + 2 bits, so the double rounding is harmless).
inline double f32(double x) { return static_cast<double>(static_cast<float>(x)); }

inline bool is_float32(double x) { return f32(x) == x; }

// The action index of a discrete env, from action[0]; std::invalid_argument
// for anything but an integer in [0, n).
inline int discrete_action(std::string_view env_id, const double* action, int n) {
  const double a = action[0];
  if (!(a >= 0.0 && a < n) || a != std::floor(a)) {
    std::ostringstream message;
    message << env_id << ": action " << a << " is not one of 0.." << n - 1;
    throw std::invalid_argument(message.str());
  }
  return static_cast<int>(a);
}

// Python's float modulo (the sign of the divisor), which NumPy's % also uses.
inline double floor_mod(double a, double b) {
  double mod = std::fmod(a, b);
  if (mod != 0.0) {
    if ((b < 0) != (mod < 0)) mod += b;
  } else {
    mod = std::copysign(0.0, b);
  }
  return mod;
}

}  // namespace treevo::envs_detail
