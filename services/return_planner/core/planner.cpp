#include "services/return_planner/core/planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <utility>

#include "common/core/angles.hpp"

namespace shipauto::planner {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr double kOnTrackM = 1e-3;        // |offset| at or below: on the track
constexpr double kOnCourseRad = 1e-9;     // |K − K0| at or below: on the programmed course
constexpr double kMinTurnRad = 1e-9;      // first turns smaller than this are skipped
// A turn has settled after this many slow time constants: the heading overshoot has decayed
// to e^-16 ≈ 1e-7 of itself, the remaining lateral drift is below ~1e-5 m.
constexpr double kSettleTimeConstants = 16.0;
constexpr double kCrossTrackToleranceM = 1e-3;  // t_kn correction stops below this offset
constexpr int kMaxTknCorrections = 6;
constexpr double kMaxSteps = 1e7;         // horizon_s / dt_s bound (run time)
constexpr int kBisections = 60;

double sign_of(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

bool finite_ship(const ShipState& s) {
  return std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.course_rad) &&
         std::isfinite(s.speed_mps) && std::isfinite(s.rate_of_turn_radps);
}

// Rudder schedule: normalised rudder u (−1, 0, +1) switched at event times, ascending.
// The heading in closed form is the superposition of step responses (turn_model.hpp):
// K(t) = K(0) + aω·Σ (u_i − u_{i−1})·h(t − t_i).
struct Schedule {
  double course0 = 0.0;  // heading at rest before the first event [rad, unwrapped]
  std::array<double, 6> t{};
  std::array<double, 6> u{};
  int n = 0;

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

// sin and cos of k0 + d from those of k0, for |d| ≤ kSeriesMaxRad, by the Taylor series
// of sin d and cos d to d⁷ and d⁸: the first omitted terms, d⁹/9! and d¹⁰/10!, are below
// 3e-15 there, i.e. at the rounding of libm's own result.
constexpr double kSeriesMaxRad = 0.1;
// Rudder amidships and heading, K'·T1 and K''·T1² all within this of rest: the heading
// stays within ~1e-12 rad of K∞ for good, so the ship runs straight on K∞ (the position
// error this makes is below V·T1·1e-12, i.e. nanometres).
constexpr double kRestRad = 1e-12;
inline void sincos_near(double s0, double c0, double d, double& s, double& c) {
  constexpr double k6 = 1.0 / 6.0, k20 = 1.0 / 20.0, k42 = 1.0 / 42.0;
  constexpr double k12 = 1.0 / 12.0, k30 = 1.0 / 30.0, k56 = 1.0 / 56.0;
  const double d2 = d * d;
  const double sd = d * (1.0 - d2 * k6 * (1.0 - d2 * k20 * (1.0 - d2 * k42)));
  const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 * k12 * (1.0 - d2 * k30 * (1.0 - d2 * k56)));
  s = s0 * cd + c0 * sd;
  c = c0 * cd - s0 * sd;
}

// Own ship: exact yaw propagation, positions by Simpson on each (sub)step from the heading
// at the start, middle and end. Starts at rest (K' = K'' = 0) at time t0 ≤ first event.
// With the rudder amidships the heading relaxes onto its rest heading K∞ (exact,
// YawDynamics::rest_heading); within kSeriesMaxRad of it the sines and cosines come from
// those of K∞ by sincos_near, which is most of a plan's steps (the legs and the run along
// the track), instead of from libm.
class OwnSim {
 public:
  OwnSim(const YawDynamics& dyn, const Schedule& sch, double x, double y, double t0,
         double speed, double dt)
      : dyn_(dyn), sch_(sch), half_(dyn.step(0.5 * dt)), dt_(dt), speed_(speed), t_(t0), x_(x),
        y_(y) {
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
        std::fabs(s_.yaw_accel_radps2) * dyn_.slow_time_constant_s() * dyn_.slow_time_constant_s() <=
            kRestRad) {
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
  bool at_rest_ = false;   // u = 0 and the yaw motion left is below kRestRad
  double rest_heading_ = 0.0;
  double rest_sin_ = 0.0;
  double rest_cos_ = 1.0;
};

// Runs own ship alone from (x, y) at t0 to t1; returns the end position.
void run_own(const YawDynamics& dyn, const Schedule& sch, double x, double y, double t0,
             double t1, double speed, double dt, double& xe, double& ye) {
  OwnSim sim(dyn, sch, x, y, t0, speed, dt);
  while (sim.t() < t1) sim.advance(std::min(dt, t1 - sim.t()));
  xe = sim.x();
  ye = sim.y();
}

// First t in [t_from, t_to] with side·(K(t) − target) ≥ 0: scan at dt, then refine on
// the closed-form heading by regula falsi (Illinois variant) until the bracket is at the
// resolution of t. NaN if it is never reached.
double first_crossing(const YawDynamics& dyn, const Schedule& sch, double target, double side,
                      double t_from, double t_to, double dt) {
  auto f = [&](double t) { return side * (sch.heading(dyn, t) - target); };
  double fa = f(t_from);
  if (fa >= 0.0) return t_from;
  double lo = t_from;
  while (lo < t_to) {
    const double hi = std::min(t_to, lo + dt);
    double fb = f(hi);
    if (fb >= 0.0) {
      // Invariant: f(a) < 0 ≤ f(b); b is returned, so the result has reached the target.
      double a = lo;
      double b = hi;
      int stale = 0;  // which end was kept last (−1 a, +1 b), for the Illinois halving
      for (int i = 0; i < kBisections; ++i) {
        if (!(b - a > 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(b)))) break;
        double m = (fb - fa) > 0.0 ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
        if (!(m > a && m < b)) m = 0.5 * (a + b);
        const double fm = f(m);
        if (fm >= 0.0) {
          b = m;
          fb = fm;
          if (stale == -1) fa *= 0.5;
          stale = -1;
        } else {
          a = m;
          fa = fm;
          if (stale == 1) fb *= 0.5;
          stale = 1;
        }
      }
      return b;
    }
    lo = hi;
    fa = fb;
  }
  return kNaN;
}

struct Exposure {
  double min_distance = kInf;
  double min_time = kNaN;
};

// Relative positions p (previous sample) and r (this one), linear in between: the squared
// distance of the closest point of the segment p → r to the origin, and its fraction s.
inline double segment_closest_d2(double px, double py, double rx, double ry, double& s) {
  const double dx = rx - px;
  const double dy = ry - py;
  const double len2 = dx * dx + dy * dy;
  s = std::clamp(len2 > 0.0 ? -(px * dx + py * dy) / len2 : 0.0, 0.0, 1.0);
  const double cx = px + s * dx;
  const double cy = py + s * dy;
  return cx * cx + cy * cy;
}

// The targets do not react to own ship, so what the trials need of them is the same in every
// trial of a plan and prepared once: the time grid t_0 = 0, t_k = t_{k−1} + min(dt,
// horizon − t_{k−1}) (the times OwnSim reaches), the positions of the turning targets on it
// ([target][step]); straight targets (rate of turn 0) are x0 + vx·t, computed on the fly;
// and the order of the targets by present range with the speed bound used for pruning.
class TargetPositions {
 public:
  TargetPositions(const std::vector<ShipState>& targets, double horizon, double dt) : targets_(targets) {
    double t = 0.0;
    times_.push_back(t);
    while (t < horizon) {
      t = t + std::min(dt, horizon - t);
      times_.push_back(t);
    }
    const std::size_t n = targets.size();
    slot_.assign(n, kStraight);
    vx_.resize(n);
    vy_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const ShipState& tg = targets[i];
      vx_[i] = tg.speed_mps * std::sin(tg.course_rad);
      vy_[i] = tg.speed_mps * std::cos(tg.course_rad);
      if (tg.rate_of_turn_radps != 0.0) slot_[i] = kNotTabulated;
    }
  }
  // A turning target's positions are tabulated on its first use (a target the speed bound
  // always rules out is never tabulated).
  void prepare(std::size_t i) {
    if (slot_[i] != kNotTabulated) return;
    slot_[i] = xy_.size() / (2 * times_.size());
    for (double tk : times_) {
      const ShipState at = advance_ship(targets_[i], tk);
      xy_.push_back(at.x_m);
      xy_.push_back(at.y_m);
    }
  }
  const std::vector<double>& times() const { return times_; }
  std::size_t size() const { return targets_.size(); }
  const ShipState& target(std::size_t i) const { return targets_[i]; }
  // Position of target i at step k (k = 0 always; k > 0 after prepare(i)).
  void at(std::size_t i, std::size_t k, double& x, double& y) const {
    if (slot_[i] == kStraight || k == 0) {
      x = targets_[i].x_m + vx_[i] * times_[k];  // times_[0] = 0: the present position
      y = targets_[i].y_m + vy_[i] * times_[k];
    } else {
      const double* p = &xy_[2 * (slot_[i] * times_.size() + k)];
      x = p[0];
      y = p[1];
    }
  }

 private:
  static constexpr std::size_t kStraight = static_cast<std::size_t>(-1);
  static constexpr std::size_t kNotTabulated = static_cast<std::size_t>(-2);
  const std::vector<ShipState>& targets_;
  std::vector<double> times_;
  std::vector<std::size_t> slot_;  // row in xy_ of a turning target, kNotTabulated, or kStraight
  std::vector<double> vx_, vy_;
  std::vector<double> xy_;
};

// Minimum distance over [0, horizon] between own ship (schedule from t = 0) and every
// target, as simulate_exposure below without the trace: the same grid, steps and arithmetic
// per target. Own ship is simulated once into an array; then each target, nearest first, is
// swept over it — unless it cannot come closer than the minimum found so far: its distance
// is at least |r(0)| − (V_own + V_target)·horizon at every time (both speeds are constant),
// so a target for which that bound is not below the current minimum cannot change min L or
// its time, and is skipped. The result is exactly the unpruned minimum.
Exposure min_distance_over_horizon(const YawDynamics& dyn, const Schedule& sch,
                                   const ShipState& own, double horizon, double dt,
                                   TargetPositions& tp, std::vector<double>& own_xy) {
  const std::vector<double>& times = tp.times();
  const std::size_t nk = times.size();
  own_xy.resize(2 * nk);
  OwnSim sim(dyn, sch, own.x_m, own.y_m, 0.0, own.speed_mps, dt);
  own_xy[0] = sim.x();
  own_xy[1] = sim.y();
  for (std::size_t k = 1; k < nk; ++k) {
    sim.advance(std::min(dt, horizon - sim.t()));  // reaches times[k] exactly (same sums)
    own_xy[2 * k] = sim.x();
    own_xy[2 * k + 1] = sim.y();
  }
  // Targets by present range, nearest first, so the bound prunes as early as possible.
  const std::size_t nt = tp.size();
  std::vector<std::pair<double, std::size_t>> order(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    double x = 0.0, y = 0.0;
    tp.at(i, 0, x, y);
    order[i] = {std::hypot(x - own_xy[0], y - own_xy[1]), i};
  }
  std::sort(order.begin(), order.end());

  Exposure ex;
  double min_d2 = kInf;
  for (const auto& [range0, i] : order) {
    const double reach = (own.speed_mps + tp.target(i).speed_mps) * horizon;
    if (range0 - reach >= std::sqrt(min_d2)) continue;
    tp.prepare(i);
    double px = 0.0, py = 0.0;
    tp.at(i, 0, px, py);
    px -= own_xy[0];
    py -= own_xy[1];
    {
      const double d2 = px * px + py * py;
      if (d2 < min_d2) {
        min_d2 = d2;
        ex.min_time = 0.0;
      }
    }
    for (std::size_t k = 1; k < nk; ++k) {
      double rx = 0.0, ry = 0.0;
      tp.at(i, k, rx, ry);
      rx -= own_xy[2 * k];
      ry -= own_xy[2 * k + 1];
      double s = 0.0;
      const double d2 = segment_closest_d2(px, py, rx, ry, s);
      if (d2 < min_d2) {
        min_d2 = d2;
        ex.min_time = times[k - 1] + s * (times[k] - times[k - 1]);
      }
      px = rx;
      py = ry;
    }
  }
  ex.min_distance = std::sqrt(min_d2);
  return ex;
}

// Minimum distance over [0, horizon] between own ship (schedule from t = 0) and every
// target with the trace of both ships (trace_plan); relative positions linear between
// samples. The planner's trials use min_distance_over_horizon, the same without the trace.
Exposure simulate_exposure(const YawDynamics& dyn, const Schedule& sch, const ShipState& own,
                           const std::vector<ShipState>& targets, double horizon, double dt,
                           std::vector<TraceSample>* trace, const Track* track) {
  Exposure ex;
  double min_d2 = kInf;
  OwnSim sim(dyn, sch, own.x_m, own.y_m, 0.0, own.speed_mps, dt);
  const std::size_t nt = targets.size();
  std::vector<double> prev(2 * nt);
  double prev_time = 0.0;
  auto sample = [&](double t, bool first) {
    double nearest = kInf;
    TraceSample* ts = nullptr;
    if (trace) {
      trace->push_back(TraceSample{t, sim.x(), sim.y(), wrap_two_pi(sim.yaw().heading_rad),
                                   sim.yaw().yaw_rate_radps,
                                   cross_track_offset(*track, sim.x(), sim.y()), kNaN, {}});
      ts = &trace->back();
      ts->targets.reserve(nt);
    }
    for (std::size_t i = 0; i < nt; ++i) {
      const ShipState tg = advance_ship(targets[i], t);
      if (ts) ts->targets.push_back(tg);
      const double tx = tg.x_m;
      const double ty = tg.y_m;
      const double rx = tx - sim.x();
      const double ry = ty - sim.y();
      // Squared distances; the root only when the minimum improves.
      if (first) {
        const double d2 = rx * rx + ry * ry;
        if (d2 < min_d2) {
          min_d2 = d2;
          ex.min_time = t;
        }
      } else {
        double s = 0.0;
        const double d2 = segment_closest_d2(prev[2 * i], prev[2 * i + 1], rx, ry, s);
        if (d2 < min_d2) {
          min_d2 = d2;
          ex.min_time = prev_time + s * (t - prev_time);
        }
      }
      if (ts) nearest = std::min(nearest, std::hypot(rx, ry));
      prev[2 * i] = rx;
      prev[2 * i + 1] = ry;
    }
    if (ts && nt > 0) ts->min_target_distance_m = nearest;
    prev_time = t;
  };
  sample(0.0, true);
  while (sim.t() < horizon) {
    sim.advance(std::min(dt, horizon - sim.t()));
    sample(sim.t(), false);
  }
  ex.min_distance = std::sqrt(min_d2);
  return ex;
}


// A single turn from rest simulated alone until settled: its displacement and the first
// moment the heading reaches the new course. The same turn (same course, course change and
// rudder times) recurs in the trials of a plan — every type-3 hold turns onto the same K_b
// from the same course, and every final turn is K_b → K0 — and depends on the start point
// only by a translation, so each is simulated once per plan.
struct TurnAlone {
  double course0 = 0.0;
  TurnCommand turn;   // start_s = 0
  double t_end = 0.0;
  double dx = 0.0;    // displacement over [0, t_end]
  double dy = 0.0;
  double t_reach = 0.0;  // first time the heading reaches course0 + dk (NaN: never)
};

class TurnCache {
 public:
  std::vector<double> own_xy;  // scratch for min_distance_over_horizon, reused by the trials

  // solve_settled_turn, memoised (the same course changes recur in the trials of a plan).
  const TurnSolution& solve(const TurnParams& params, double dk_rad, double speed_mps) {
    for (const auto& e : solutions_) {
      if (e.first == dk_rad) return e.second;
    }
    solutions_.emplace_back(dk_rad, solve_settled_turn(params, dk_rad, speed_mps, false));
    return solutions_.back().second;
  }
  const TurnAlone& get(const YawDynamics& dyn, double course0, const TurnCommand& turn,
                       double t_end, double speed, double dt);

 private:
  std::deque<TurnAlone> runs_;  // stable references
  std::deque<std::pair<double, TurnSolution>> solutions_;  // one plan: same params and speed
};

struct Context {
  const ShipState& own;
  const Track& track;
  const std::vector<ShipState>& targets;
  const PlannerSettings& settings;
  YawDynamics dyn;
  double settle_s;
  TargetPositions* positions;
  TurnCache* turns;
};

const TurnAlone& TurnCache::get(const YawDynamics& dyn, double course0, const TurnCommand& turn,
                                double t_end, double speed, double dt) {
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
                  : first_crossing(dyn, sch, course0 + turn.dk_rad, sign_of(turn.dk_rad), 0.0, t_end, dt);
  run_own(dyn, sch, 0.0, 0.0, 0.0, t_end, speed, dt, r.dx, r.dy);
  runs_.push_back(r);
  return runs_.back();
}

struct Candidate {
  bool feasible = false;
  bool beyond_horizon = false;
  std::string note;
  int q = 0;
  double k_b = 0.0;  // unwrapped, K0 + q·α
  TurnCommand first;
  TurnCommand final;
  double t_bn = 0.0;
  double t_bk = 0.0;
  double t_kn = 0.0;
  double t_kk = 0.0;
  double final_offset = kNaN;
  Exposure exposure;
  Schedule schedule;  // the whole manoeuvre, own ship at rest on its course at t = 0
};

// Side to turn to the track from (x, y) on course k: q = −sign(offset) (seed 001); on the
// track, the side the ship is drifting away to; 0 if on the track and on K0.
int side_to_track(const Track& track, double x, double y, double k) {
  const double d = cross_track_offset(track, x, y);
  if (std::fabs(d) > kOnTrackM) return d > 0.0 ? -1 : 1;
  const double rel = wrap_pi(k - track.course_rad);
  if (std::fabs(rel) <= kOnCourseRad) return 0;
  const double drift = std::sin(rel);  // d' / V, + drifting to starboard
  if (drift != 0.0) return drift > 0.0 ? -1 : 1;
  return 1;  // on the track on the reciprocal course: come round to starboard
}

// One return of the given type after holding the present course for `hold` seconds:
// first approximation, simulated refinement of the times, then min L over the horizon.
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
  const TurnAlone& run1 =
      cx.turns->get(cx.dyn, kv, TurnCommand{0.0, dk1, s1.tau1_s, s1.tau2_s}, t1_end, v, dt);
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
  const TurnAlone& run2 =
      cx.turns->get(cx.dyn, c.k_b, TurnCommand{0.0, dk2, s2.tau1_s, s2.tau2_s}, t2_end, v, dt);
  const double xk = run2.dx;
  const double yk = run2.dy;
  const double d_k = xk * std::cos(k0) - yk * std::sin(k0);  // signed, towards the track

  // Seed 001: t_kn = t_bk + (L_b − L_k)/(Vv·sin(K0 − K_b)), here with signed offsets.
  c.t_kn = c.t_bk + (-d_k - l_b) / v_n;
  const double earliest_kn = hold + t_b;
  const char* too_close =
      "too close to the programmed track to return at the intercept angle from here";
  if (!(c.t_kn >= earliest_kn)) {
    c.note = too_close;
    return c;
  }
  // Correct t_kn so that the settled track after the final turn has no offset. Needed only
  // when the final turn starts before the first one has settled; otherwise the two turns
  // superpose exactly and the formula above already gives a zero offset.
  for (int i = 0;; ++i) {
    c.final = TurnCommand{c.t_kn, dk2, s2.tau1_s, s2.tau2_s};
    c.schedule = Schedule{};
    c.schedule.course0 = kv;
    c.schedule.add_turn(c.first);
    c.schedule.add_turn(c.final);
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
  c.t_kk = first_crossing(cx.dyn, c.schedule, kv + dk1 + dk2, sign_of(dk2), c.t_kn,
                          c.t_kn + t2_end, dt);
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
  c.exposure = min_distance_over_horizon(cx.dyn, c.schedule, own, st.horizon_s, dt, *cx.positions,
                                         cx.turns->own_xy);
  return c;
}

std::string validate_inputs(const ShipState& own, const Track& track,
                            const std::vector<ShipState>& targets,
                            const PlannerSettings& settings) {
  if (!finite_ship(own)) return "own ship state is not finite";
  if (!(own.speed_mps > 0.0)) return "own ship speed must be > 0";
  if (!std::isfinite(track.x_m) || !std::isfinite(track.y_m) ||
      !std::isfinite(track.course_rad)) {
    return "programmed track is not finite";
  }
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (!finite_ship(targets[i])) return "target " + std::to_string(i) + " state is not finite";
    if (targets[i].speed_mps < 0.0) return "target " + std::to_string(i) + " speed must be >= 0";
  }
  return validate_settings(settings);
}

}  // namespace

double cross_track_offset(const Track& track, double x_m, double y_m) {
  // Starboard normal of the track direction (sin K0, cos K0) is (cos K0, −sin K0).
  return (x_m - track.x_m) * std::cos(track.course_rad) -
         (y_m - track.y_m) * std::sin(track.course_rad);
}

std::string validate_settings(const PlannerSettings& s) {
  std::string bad = validate_turn_params(s.turn);
  if (!bad.empty()) return bad;
  if (!std::isfinite(s.intercept_angle_rad) || !(s.intercept_angle_rad > 0.0) ||
      s.intercept_angle_rad > 0.5 * kPi) {
    return "intercept_angle_rad must be in (0, pi/2]";
  }
  if (!std::isfinite(s.safe_distance_m) || s.safe_distance_m < 0.0) {
    return "safe_distance_m must be finite and >= 0";
  }
  if (!std::isfinite(s.dt_s) || !(s.dt_s > 0.0)) return "dt_s must be finite and > 0";
  if (!std::isfinite(s.horizon_s) || !(s.horizon_s > 0.0)) {
    return "horizon_s must be finite and > 0";
  }
  if (s.horizon_s / s.dt_s > kMaxSteps) return "horizon_s / dt_s must be <= 1e7";
  if (s.max_type3_iterations < 0) return "max_type3_iterations must be >= 0";
  if (!std::isfinite(s.type3_step_s) || !(s.type3_step_s > 0.0)) {
    return "type3_step_s must be finite and > 0";
  }
  return {};
}

Plan plan_return(const ShipState& own, const Track& programmed,
                 const std::vector<ShipState>& targets, const PlannerSettings& settings) {
  Plan plan;
  plan.safe_distance_m = settings.safe_distance_m;
  plan.reason = validate_inputs(own, programmed, targets, settings);
  if (!plan.reason.empty()) return plan;
  plan.cross_track_m = cross_track_offset(programmed, own.x_m, own.y_m);
  if (side_to_track(programmed, own.x_m, own.y_m, own.course_rad) == 0) {
    plan.reason = "own ship is already on the programmed track and course";
    return plan;
  }
  const YawDynamics dyn(settings.turn);
  TargetPositions positions(targets, settings.horizon_s, settings.dt_s);
  TurnCache turns;
  const Context cx{own, programmed, targets, settings, dyn,
                   kSettleTimeConstants * dyn.slow_time_constant_s(), &positions, &turns};
  const double ld = settings.safe_distance_m;

  double best_min = -kInf;
  auto try_candidate = [&](int type, double hold, Candidate& out) {
    out = build_candidate(cx, type, hold);
    TypeTrial trial;
    trial.trajectory_type = type;
    trial.hold_s = hold;
    trial.min_distance_m = out.feasible ? out.exposure.min_distance : kNaN;
    trial.admissible = out.feasible && out.exposure.min_distance >= ld;
    if (out.feasible && !trial.admissible) trial.note = "min L below the safe distance";
    if (!out.feasible) trial.note = out.note;
    if (out.feasible) best_min = std::max(best_min, out.exposure.min_distance);
    plan.trials.push_back(trial);
    return trial.admissible;
  };
  auto accept = [&](int type, int iterations, const Candidate& c) {
    plan.ok = true;
    plan.reason.clear();
    plan.trajectory_type = type;
    plan.return_course_rad = wrap_two_pi(c.k_b);
    plan.t_bn_s = c.t_bn;
    plan.t_bk_s = c.t_bk;
    plan.t_kn_s = c.t_kn;
    plan.t_kk_s = c.t_kk;
    plan.min_distance_m = c.exposure.min_distance;
    plan.min_distance_time_s = c.exposure.min_time;
    plan.admissible = true;
    plan.iterations = iterations;
    plan.turn_side = c.q;
    plan.first_turn = c.first;
    plan.final_turn = c.final;
    plan.final_cross_track_m = c.final_offset;
    return plan;
  };

  Candidate c;
  if (try_candidate(1, 0.0, c)) return accept(1, 0, c);
  if (try_candidate(2, 0.0, c)) return accept(2, 0, c);
  // Type 3: lengthen the evasion leg until admissible (seed 001: "трохи більше трьох
  // ітерацій"), bounded by max_type3_iterations and the horizon.
  for (int n = 1; n <= settings.max_type3_iterations; ++n) {
    const double hold = n * settings.type3_step_s;
    if (hold >= settings.horizon_s) break;
    if (try_candidate(3, hold, c)) return accept(3, n, c);
    if (c.beyond_horizon) break;  // a longer hold ends later still
  }
  plan.ok = false;
  plan.reason = "no admissible return within the horizon";
  plan.admissible = false;
  plan.min_distance_m = best_min == -kInf ? kNaN : best_min;
  plan.min_distance_time_s = kNaN;
  plan.iterations = 0;
  return plan;
}

Plan plan_return(const ShipState& own, const Track& programmed,
                 const std::vector<ShipState>& targets,
                 const std::vector<std::optional<Track>>& target_tracks,
                 const PlannerSettings& settings) {
  if (!target_tracks.empty() && target_tracks.size() != targets.size()) {
    Plan bad;
    bad.safe_distance_m = settings.safe_distance_m;
    bad.reason = "target_tracks must be empty or have one entry per target";
    return bad;
  }
  for (std::size_t i = 0; i < target_tracks.size(); ++i) {
    const auto& tr = target_tracks[i];
    if (tr && (!std::isfinite(tr->x_m) || !std::isfinite(tr->y_m) || !std::isfinite(tr->course_rad))) {
      Plan bad;
      bad.safe_distance_m = settings.safe_distance_m;
      bad.reason = "programmed track of target " + std::to_string(i) + " is not finite";
      return bad;
    }
  }
  Plan plan = plan_return(own, programmed, targets, settings);
  if (target_tracks.empty() || targets.empty() ||
      !validate_inputs(own, programmed, targets, settings).empty()) {
    return plan;
  }
  // Table 1 (situation.hpp): q_v, q_c = −sign(offset) from each ship's own track at t = 0.
  const std::size_t i = situation_target_index(own, targets);
  plan.situation_target = static_cast<int>(i);
  const auto& tr = target_tracks[i];
  if (!tr) {
    plan.situation_details = Situation{};
    plan.situation_details.name =
        "unclassified: programmed track of target " + std::to_string(i) + " not given (q_c undefined)";
  } else {
    const int q_v = side_from_offset(cross_track_offset(programmed, own.x_m, own.y_m));
    const int q_c = side_from_offset(cross_track_offset(*tr, targets[i].x_m, targets[i].y_m));
    plan.situation_details = classify_situation(make_situation_input(own, q_v, targets[i], q_c));
  }
  plan.situation = plan.situation_details.name;
  plan.paired_maneuver =
      plan.situation_details.classified ? maneuver_name(plan.situation_details.maneuver) : std::string();
  return plan;
}

std::vector<TraceSample> trace_plan(const ShipState& own, const Track& programmed,
                                    const std::vector<ShipState>& targets,
                                    const PlannerSettings& settings, const Plan& plan) {
  std::vector<TraceSample> trace;
  if (!plan.ok || !validate_inputs(own, programmed, targets, settings).empty()) return trace;
  const YawDynamics dyn(settings.turn);
  Schedule sch;
  sch.course0 = own.course_rad;
  sch.add_turn(plan.first_turn);
  sch.add_turn(plan.final_turn);
  trace.reserve(static_cast<std::size_t>(std::ceil(settings.horizon_s / settings.dt_s)) + 1);
  simulate_exposure(dyn, sch, own, targets, settings.horizon_s, settings.dt_s, &trace,
                    &programmed);
  return trace;
}

}  // namespace shipauto::planner
