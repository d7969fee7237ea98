#pragma once
// Own ship's simulation through a rudder schedule: exact yaw propagation (turn_model.hpp),
// positions by Simpson's rule on each (sub)step from the heading at its start, middle and end.
//
// Header-only class: its steps are the inner work of every trial (exposure.hpp) and of the
// refinement of the times (candidates.hpp), and are meant to be inlined there.

#include <cmath>

#include "services/return_planner/core/rudder_schedule.hpp"
#include "services/return_planner/core/turn_model.hpp"

namespace shipauto::planner::detail {

// sin and cos of k0 + d from those of k0, for |d| ≤ kSeriesMaxRad, by the Taylor series
// of sin d and cos d to d⁷ and d⁸: the first omitted terms, d⁹/9! and d¹⁰/10!, are below
// 3e-15 there, i.e. at the rounding of libm's own result.
inline constexpr double kSeriesMaxRad = 0.1;
// Rudder amidships and heading, K'·T1 and K''·T1² all within this of rest: the heading
// stays within ~1e-12 rad of K∞ for good, so the ship runs straight on K∞ (the position
// error this makes is below V·T1·1e-12, i.e. nanometres).
inline constexpr double kRestRad = 1e-12;

inline void sincos_near(double s0, double c0, double d, double& s, double& c) {
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
  const double d2 = d * d;
  const double sd = d * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42)));
  const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56)));
  s = s0 * cd + c0 * sd;
  c = c0 * cd - s0 * sd;
}

// Own ship from (x, y) at time t0 ≤ the schedule's first event, at rest (K' = K'' = 0) on
// the schedule's course0, at a constant speed. With the rudder amidships the heading relaxes
// onto its rest heading K∞ (exact, YawDynamics::rest_heading); within kSeriesMaxRad of it the
// sines and cosines come from those of K∞ by sincos_near, which is most of a plan's steps
// (the legs and the run along the track), instead of from libm. dyn and sch must outlive it.
class OwnSim {
 public:
  OwnSim(const YawDynamics& dyn, const Schedule& sch, double x, double y, double t0, double speed, double dt)
      : dyn_(dyn), sch_(sch), half_(dyn.step(0.5 * dt)), dt_(dt), speed_(speed), t_(t0), x_(x), y_(y) {
    s_.heading_rad = sch.course0;
    sin_ = std::sin(s_.heading_rad);
    cos_ = std::cos(s_.heading_rad);
    while (next_ < sch_.n && sch_.t[next_] <= t0) set_rudder(sch_.u[next_++]);
  }

  // Advances by h (= dt except possibly the last step), splitting at rudder events.
  void advance(double h) {
    const double t_end = t_ + h;
    if (next_ >= sch_.n || sch_.t[next_] > t_end) {
      sub_step(h, h == dt_ ? &half_ : nullptr);
    } else {
      while (next_ < sch_.n && sch_.t[next_] <= t_end) {
        sub_step(sch_.t[next_] - t_, nullptr);
        set_rudder(sch_.u[next_++]);
      }
      sub_step(t_end - t_, nullptr);
    }
    t_ = t_end;
  }

  double t() const { return t_; }
  double x() const { return x_; }
  double y() const { return y_; }
  const YawState& yaw() const { return s_; }

 private:
  void set_rudder(double u) {
    u_ = u;
    rest_valid_ = false;
    at_rest_ = false;
  }

  void trig(double heading, double& s, double& c) {
    if (u_ == 0.0) {
      if (!rest_valid_) {
        rest_heading_ = dyn_.rest_heading(s_);
        rest_sin_ = std::sin(rest_heading_);
        rest_cos_ = std::cos(rest_heading_);
        rest_valid_ = true;
      }
      const double d = heading - rest_heading_;
      if (std::fabs(d) <= kSeriesMaxRad) {
        sincos_near(rest_sin_, rest_cos_, d, s, c);
        return;
      }
    }
    s = std::sin(heading);
    c = std::cos(heading);
  }

  void sub_step(double hs, const YawDynamics::Step* cached) {
    if (!(hs > 0.0)) return;
    if (at_rest_) {  // straight on the rest heading: exact, no yaw left to propagate
      x_ += speed_ * hs * rest_sin_;
      y_ += speed_ * hs * rest_cos_;
      t_ += hs;
      return;
    }
    const YawDynamics::Step st = cached ? *cached : dyn_.step(0.5 * hs);
    const YawState mid = dyn_.propagate(s_, u_, st);
    const YawState end = dyn_.propagate(mid, u_, st);
    double sm = 0.0, cm = 0.0, se = 0.0, ce = 0.0;
    trig(mid.heading_rad, sm, cm);
    trig(end.heading_rad, se, ce);
    x_ += speed_ * hs / 6.0 * (sin_ + 4.0 * sm + se);
    y_ += speed_ * hs / 6.0 * (cos_ + 4.0 * cm + ce);
    t_ += hs;
    s_ = end;
    sin_ = se;
    cos_ = ce;
    if (u_ == 0.0 && rest_valid_ && std::fabs(s_.heading_rad - rest_heading_) <= kRestRad &&
        std::fabs(s_.yaw_rate_radps) * dyn_.slow_time_constant_s() <= kRestRad &&
        std::fabs(s_.yaw_accel_radps2) * dyn_.slow_time_constant_s() * dyn_.slow_time_constant_s() <= kRestRad) {
      at_rest_ = true;
      s_ = YawState{rest_heading_, 0.0, 0.0};
      sin_ = rest_sin_;
      cos_ = rest_cos_;
    }
  }

  const YawDynamics& dyn_;
  const Schedule& sch_;
  YawDynamics::Step half_;
  double dt_;
  double speed_;
  double t_;
  double x_;
  double y_;
  YawState s_{};
  double sin_ = 0.0;
  double cos_ = 1.0;
  double u_ = 0.0;
  int next_ = 0;
  bool rest_valid_ = false;
  bool at_rest_ = false;  // u = 0 and the yaw motion left is below kRestRad
  double rest_heading_ = 0.0;
  double rest_sin_ = 0.0;
  double rest_cos_ = 1.0;
};

// Runs own ship alone from (x, y) at t0 to t1 in steps of dt (the last one shorter);
// returns the end position.
void run_own(const YawDynamics& dyn, const Schedule& sch, double x, double y, double t0, double t1, double speed,
             double dt, double& xe, double& ye);

}  // namespace shipauto::planner::detail
