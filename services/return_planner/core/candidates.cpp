#include "services/return_planner/core/candidates.hpp"

#include <cmath>

#include "common/core/angles.hpp"
#include "services/return_planner/core/own_ship_sim.hpp"

namespace shipauto::planner::detail {

namespace {

constexpr double kOnTrackM = 1e-3;              // |offset| at or below: on the track
constexpr double kOnCourseRad = 1e-9;           // |K − K0| at or below: on the programmed course
constexpr double kMinTurnRad = 1e-9;            // first turns smaller than this are skipped
constexpr double kCrossTrackToleranceM = 1e-3;  // t_kn correction stops below this offset
constexpr int kMaxTknCorrections = 6;

}  // namespace

const TurnAlone& TurnCache::get(const YawDynamics& dyn, double course0, const TurnCommand& turn, double t_end,
                                double speed, double dt) {
  for (const TurnAlone& r : runs_) {
    if (r.course0 == course0 && r.turn.dk_rad == turn.dk_rad && r.turn.tau1_s == turn.tau1_s &&
        r.turn.tau2_s == turn.tau2_s && r.t_end == t_end) {
      return r;
    }
  }
  TurnAlone r;
  r.course0 = course0;
  r.turn = turn;
  r.turn.start_s = 0.0;
  r.t_end = t_end;
  Schedule sch;
  sch.course0 = course0;
  sch.add_turn(r.turn);
  r.t_reach = turn.dk_rad == 0.0
                  ? 0.0
                  : first_heading_crossing(dyn, sch, course0 + turn.dk_rad, sign_of(turn.dk_rad), 0.0, t_end, dt);
  run_own(dyn, sch, 0.0, 0.0, 0.0, t_end, speed, dt, r.dx, r.dy);
  runs_.push_back(r);
  return runs_.back();
}

int side_to_track(const Track& track, double x, double y, double k) {
  const double d = cross_track_offset(track, x, y);
  if (std::fabs(d) > kOnTrackM) return d > 0.0 ? -1 : 1;
  const double rel = wrap_pi(k - track.course_rad);
  if (std::fabs(rel) <= kOnCourseRad) return 0;
  const double drift = std::sin(rel);  // d' / V, + drifting to starboard
  if (drift != 0.0) return drift > 0.0 ? -1 : 1;
  return 1;  // on the track on the reciprocal course: come round to starboard
}

Candidate build_candidate(const Context& cx, int type, double hold) {
  Candidate c;
  const ShipState& own = cx.own;
  const PlannerSettings& st = cx.settings;
  const double v = own.speed_mps;
  const double dt = st.dt_s;
  const double k0 = cx.track.course_rad;
  const double kv = own.course_rad;
  c.t_bn = hold;
  const double xb = own.x_m + v * hold * std::sin(kv);
  const double yb = own.y_m + v * hold * std::cos(kv);
  c.q = side_to_track(cx.track, xb, yb, kv);
  if (c.q == 0) {
    c.note = "on the programmed track and course at the start of the return";
    return c;
  }
  const double alpha = st.intercept_angle_rad;
  c.k_b = k0 + c.q * alpha;
  double dk1 = wrap_pi(c.k_b - kv);  // the short way (type 1, 3)
  if (type == 2) {
    dk1 = dk1 > 0.0 ? dk1 - kTwoPi : (dk1 < 0.0 ? dk1 + kTwoPi : -c.q * kTwoPi);
  } else if (std::fabs(dk1) < kMinTurnRad) {
    dk1 = 0.0;
  }
  const double dk2 = -c.q * alpha;  // K_b → K0
  const TurnSolution& s1 = cx.turns->solve(st.turn, dk1, v);
  const TurnSolution& s2 = cx.turns->solve(st.turn, dk2, v);
  if (!s1.ok || !s2.ok) {
    c.note = "turn solver failed: " + (s1.ok ? s2.reason : s1.reason);
    return c;
  }
  c.first = TurnCommand{hold, dk1, s1.tau1_s, s1.tau2_s};
  const double t_b = s1.tau1_s + s1.tau2_s;
  const double t_k = s2.tau1_s + s2.tau2_s;
  const double v_n = v * std::sin(c.k_b - k0);  // d' on the leg, towards the track

  // First turn alone (from p_bn): t_bk, and the settled leg line.
  const double t1_end = t_b + cx.settle_s;
  const TurnAlone& run1 = cx.turns->get(cx.dyn, kv, TurnCommand{0.0, dk1, s1.tau1_s, s1.tau2_s}, t1_end, v, dt);
  const double t_bk_rel = run1.t_reach;
  if (!std::isfinite(t_bk_rel)) {
    c.note = "simulated heading never reached the return course";
    return c;
  }
  const double xs = xb + run1.dx;
  const double ys = yb + run1.dy;
  c.t_bk = hold + t_bk_rel;
  // Signed offset at t_bk of the straight leg (settled line extrapolated back).
  const double l_b = cross_track_offset(cx.track, xs, ys) + v_n * (t_bk_rel - t1_end);

  // Final turn alone (from the origin on K_b): τ_k and L_k.
  const double t2_end = t_k + cx.settle_s;
  const TurnAlone& run2 = cx.turns->get(cx.dyn, c.k_b, TurnCommand{0.0, dk2, s2.tau1_s, s2.tau2_s}, t2_end, v, dt);
  const double xk = run2.dx;
  const double yk = run2.dy;
  const double d_k = xk * std::cos(k0) - yk * std::sin(k0);  // signed, towards the track

  // Seed 001: t_kn = t_bk + (L_b − L_k)/(Vv·sin(K0 − K_b)), here with signed offsets.
  c.t_kn = c.t_bk + (-d_k - l_b) / v_n;
  const double earliest_kn = hold + t_b;
  const char* too_close = "too close to the programmed track to return at the intercept angle from here";
  if (!(c.t_kn >= earliest_kn)) {
    c.note = too_close;
    return c;
  }
  // Correct t_kn so that the settled track after the final turn has no offset. Needed only
  // when the final turn starts before the first one has settled; otherwise the two turns
  // superpose exactly and the formula above already gives a zero offset.
  for (int i = 0;; ++i) {
    c.final = TurnCommand{c.t_kn, dk2, s2.tau1_s, s2.tau2_s};
    c.schedule = two_turn_schedule(kv, c.first, c.final);
    if (c.t_kn >= hold + t1_end) {
      c.final_offset = l_b + v_n * (c.t_kn - c.t_bk) + d_k;
      break;
    }
    double xe = 0.0;
    double ye = 0.0;
    run_own(cx.dyn, c.schedule, xb, yb, hold, c.t_kn + t2_end, v, dt, xe, ye);
    c.final_offset = cross_track_offset(cx.track, xe, ye);
    if (std::fabs(c.final_offset) <= kCrossTrackToleranceM || i >= kMaxTknCorrections) break;
    c.t_kn -= c.final_offset / v_n;
    if (!(c.t_kn >= earliest_kn)) {
      c.note = too_close;
      return c;
    }
  }
  c.t_kk = first_heading_crossing(cx.dyn, c.schedule, kv + dk1 + dk2, sign_of(dk2), c.t_kn, c.t_kn + t2_end, dt);
  if (!std::isfinite(c.t_kk)) {
    c.note = "simulated heading never reached the programmed course";
    return c;
  }
  if (c.t_kk > st.horizon_s) {
    c.beyond_horizon = true;
    c.note = "return does not complete within the horizon";
    return c;
  }
  c.feasible = true;
  c.exposure = min_distance_over_horizon(cx.dyn, c.schedule, own, st.horizon_s, dt, *cx.positions, cx.turns->own_xy);
  return c;
}

}  // namespace shipauto::planner::detail
