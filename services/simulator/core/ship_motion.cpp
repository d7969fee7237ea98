#include "services/simulator/core/ship_motion.hpp"

#include <cmath>

#include "common/core/angles.hpp"

namespace shipauto::sim {
namespace {
// sin(x)/x, with its Taylor series near 0 (relative error < 1e-17 for |x| < 1e-3).
double sinc(double x) {
  if (std::abs(x) < 1e-3) {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 + x2 * x2 / 120.0;
  }
  return std::sin(x) / x;
}
}  // namespace

ShipMotion advance(const ShipMotion& state, double dt_s) {
  // Heading psi(t) = psi0 + r t, velocity V (sin psi, cos psi). Integrating exactly:
  //   d_east  = V/r (cos psi0 - cos(psi0 + r dt)) = V dt sin(psi0 + r dt / 2) sinc(r dt / 2)
  //   d_north = V/r (sin(psi0 + r dt) - sin psi0) = V dt cos(psi0 + r dt / 2) sinc(r dt / 2)
  // The sinc form has no 0/0 at r = 0 and no cancellation for small r.
  const double half_turn = 0.5 * state.rate_of_turn_radps * dt_s;
  const double chord = state.speed_mps * dt_s * sinc(half_turn);
  const double mid_course = state.course_rad + half_turn;
  ShipMotion next = state;
  next.east_m = state.east_m + chord * std::sin(mid_course);
  next.north_m = state.north_m + chord * std::cos(mid_course);
  next.course_rad = wrap_two_pi(state.course_rad + 2.0 * half_turn);
  return next;
}

Pose pose_of(const ShipMotion& state) { return {state.east_m, state.north_m, state.course_rad}; }

double heel_at(const RollMotion& roll, double t_s) {
  if (!(roll.period_s > 0.0)) return roll.mean_rad;
  return roll.mean_rad + roll.amplitude_rad * std::sin(kTwoPi * t_s / roll.period_s);
}

}  // namespace shipauto::sim
