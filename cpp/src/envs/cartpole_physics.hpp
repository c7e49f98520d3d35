#pragma once
// Gymnasium's CartPole-v1 physics (Barto, Sutton & Anderson's cart-pole with
// euler integration), shared by CartPole-v1 and CartPoleSwingUp-v1. Private to
// cpp/src/envs, whose sources are compiled without floating-point
// contraction, so every expression rounds as NumPy's does.
#include <array>
#include <cmath>
#include <numbers>

namespace treevo::envs_detail::cartpole {

// Gymnasium's constants, derived the way it derives them so each is the same double.
inline constexpr double gravity = 9.8;
inline constexpr double masscart = 1.0;
inline constexpr double masspole = 0.1;
inline constexpr double total_mass = masspole + masscart;
inline constexpr double length = 0.5;  // half the pole's length
inline constexpr double polemass_length = masspole * length;
inline constexpr double force_mag = 10.0;
inline constexpr double tau = 0.02;  // seconds per step
inline constexpr double x_threshold = 2.4;
inline constexpr double theta_threshold_radians = 12 * 2 * std::numbers::pi / 360;

// x, x_dot, theta (0 is upright), theta_dot.
using State = std::array<double, 4>;

// One euler step of CartPoleEnv.step, term for term in Gymnasium's order.
inline State euler_step(const State& s, double force) {
  const auto [x, x_dot, theta, theta_dot] = s;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass;
  const double thetaacc = (gravity * sintheta - costheta * temp) /
                          (length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  return {x + tau * x_dot, x_dot + tau * xacc, theta + tau * theta_dot, theta_dot + tau * thetaacc};
}

}  // namespace treevo::envs_detail::cartpole
