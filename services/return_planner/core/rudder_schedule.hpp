#pragma once
// The rudder of a planned manoeuvre: two-phase rudder turns (TurnCommand) as a schedule of
// normalised rudder steps, with the heading it gives in closed form and the moments that
// heading reaches a course (planner.hpp: t_bk, t_kk).

#include <array>

#include "services/return_planner/core/turn_model.hpp"

namespace shipauto::planner {

// One two-phase rudder turn of the plan: rudder +side·β at start_s for tau1_s, −side·β for
// tau2_s, then amidships; dk_rad the settled course change (sign = side, + starboard).
struct TurnCommand {
  double start_s = 0;
  double dk_rad = 0;
  double tau1_s = 0;
  double tau2_s = 0;
};

namespace detail {

inline double sign_of(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Rudder schedule: normalised rudder u (−1, 0, +1) switched at event times, ascending.
// The heading in closed form is the superposition of step responses (turn_model.hpp):
// K(t) = K(0) + aω·Σ (u_i − u_{i−1})·h(t − t_i). Room for the two turns of a plan.
struct Schedule {
  double course0 = 0.0;  // heading at rest before the first event [rad, unwrapped]
  std::array<double, 6> t{};
  std::array<double, 6> u{};
  int n = 0;

  // Appends the three rudder events of c (nothing if c.dk_rad = 0); turns in time order.
  void add_turn(const TurnCommand& c) {
    if (c.dk_rad == 0.0) return;
    const double s = sign_of(c.dk_rad);
    push(c.start_s, s);
    push(c.start_s + c.tau1_s, -s);
    push(c.start_s + c.tau1_s + c.tau2_s, 0.0);
  }
  void push(double time, double value) {
    if (n < static_cast<int>(t.size())) {
      t[n] = time;
      u[n] = value;
      ++n;
    }
  }
  double heading(const YawDynamics& dyn, double time) const {
    double k = 0.0;
    double prev = 0.0;
    for (int i = 0; i < n; ++i) {
      k += (u[i] - prev) * dyn.step_heading(time - t[i]);
      prev = u[i];
    }
    return course0 + dyn.a_omega() * k;
  }
};

// The schedule of a plan's two turns, own ship at rest on course0 before the first.
Schedule two_turn_schedule(double course0, const TurnCommand& first, const TurnCommand& final);

// First t in [t_from, t_to] with side·(K(t) − course) ≥ 0, K the schedule's closed-form
// heading: scanned at dt, then refined to the resolution of t (root_finder.hpp). NaN if the
// heading never gets there.
[[nodiscard]] double first_heading_crossing(const YawDynamics& dyn, const Schedule& sch, double course, double side,
                                            double t_from, double t_to, double dt);

}  // namespace detail
}  // namespace shipauto::planner
