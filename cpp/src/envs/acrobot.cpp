#include "treevo/envs/acrobot.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "env_support.hpp"
#include "treevo/rng.hpp"

namespace treevo {

using namespace envs_detail;

namespace {

using std::numbers::pi;
using State = std::array<double, 4>;

constexpr double dt = 0.2;
constexpr double link_length_1 = 1.0;
constexpr double link_mass_1 = 1.0;
constexpr double link_mass_2 = 1.0;
constexpr double link_com_pos_1 = 0.5;
constexpr double link_com_pos_2 = 0.5;
constexpr double link_moi = 1.0;
constexpr double max_vel_1 = 4 * pi;
constexpr double max_vel_2 = 9 * pi;
constexpr std::array<double, 3> avail_torque = {-1.0, 0.0, 1.0};

// AcrobotEnv._dsdt with book_or_nips = "book", term for term in Gymnasium's
// order. The torque is constant over the step, so it is an argument rather
// than a fifth state entry with derivative 0 (the sums are the same).
State dsdt(const State& s, double a) {
  constexpr double m1 = link_mass_1, m2 = link_mass_2, l1 = link_length_1;
  constexpr double lc1 = link_com_pos_1, lc2 = link_com_pos_2, I1 = link_moi, I2 = link_moi, g = 9.8;
  const auto [theta1, theta2, dtheta1, dtheta2] = s;
  const double d1 = m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * std::cos(theta2)) + I1 + I2;
  const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * std::cos(theta2)) + I2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - pi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - pi / 2) + phi2;
  const double ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * std::sin(theta2) - phi2) /
                          (m2 * (lc2 * lc2) + I2 - (d2 * d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2};
}

// acrobot.rk4 over t = [0, dt]: one classical Runge-Kutta step.
State rk4(const State& y0, double a) {
  constexpr double dt2 = dt / 2.0;
  auto shifted = [&](const State& k, double h) {
    State y;
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = y0[i] + h * k[i];
    return y;
  };
  const State k1 = dsdt(y0, a);
  const State k2 = dsdt(shifted(k1, dt2), a);
  const State k3 = dsdt(shifted(k2, dt2), a);
  const State k4 = dsdt(shifted(k3, dt), a);
  State y;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = y0[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return y;
}

// acrobot.wrap: by whole turns, as Gymnasium does (not fmod, which rounds differently).
double wrap(double x, double m, double M) {
  const double diff = M - m;
  while (x > M) x = x - diff;
  while (x < m) x = x + diff;
  return x;
}

}  // namespace

void Acrobot::start(Rng& rng) {
  for (double& v : state_) v = f32(rng.uniform(-0.1, 0.1));  // Gymnasium keeps its reset state in float32
}

StepResult Acrobot::advance(const double* action) {
  const int a = discrete_action(kTraits.id, action, kTraits.discrete_actions);
  State ns = rk4(state_, avail_torque[static_cast<std::size_t>(a)]);
  ns[0] = wrap(ns[0], -pi, pi);
  ns[1] = wrap(ns[1], -pi, pi);
  ns[2] = std::min(std::max(ns[2], -max_vel_1), max_vel_1);
  ns[3] = std::min(std::max(ns[3], -max_vel_2), max_vel_2);
  state_ = ns;
  const bool terminated = -std::cos(ns[0]) - std::cos(ns[1] + ns[0]) > 1.0;
  return {terminated ? 0.0 : -1.0, terminated};
}

void Acrobot::observe(double* obs) const {
  obs[0] = std::cos(state_[0]);
  obs[1] = std::sin(state_[0]);
  obs[2] = std::cos(state_[1]);
  obs[3] = std::sin(state_[1]);
  obs[4] = state_[2];
  obs[5] = state_[3];
}

}  // namespace treevo
