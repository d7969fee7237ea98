#include "services/return_planner/core/turn_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/angles.hpp"

namespace shipauto::planner {

namespace {

// Below this relative separation of T1, T2 the critically damped limit is used (see header).
constexpr double kCriticalRelSeparation = 1e-5;
// The paper says nothing about when to stop; 200 sweeps is ~5x what the reference rows need
// (at most 38), slow cases (small ΔK, T1 ≈ T2) go to Newton instead.
constexpr int kMaxSimpleIterations = 200;
constexpr int kMaxNewtonIterations = 100;
constexpr double kTauTolerance = 1e-12;      // relative step tolerance on τ [s/s]
constexpr double kResidualTolerance = 1e-9;  // accepted |heading error| [rad] and |K'|/aω
constexpr double kMaxTurnRad = 4.0 * kPi;
// Simpson panel width for ΔX, ΔY [s]; error ~ V·h⁴·max|d⁴ sin K/dt⁴|·τ/180 < 1e-9 m.
constexpr double kSimpsonStepS = 0.25;

double sign_of(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// Composite Simpson of V·sin K, V·cos K over [t0, t1] with K(t) = heading(t).
template <typename Heading>
void simpson_increments(const Heading& heading, double t0, double t1, double speed, double& dx, double& dy) {
  const double len = t1 - t0;
  if (!(len > 0.0)) return;
  int n = static_cast<int>(std::ceil(len / kSimpsonStepS));
  n = std::max(n, 64);
  if (n % 2 != 0) ++n;
  const double h = len / n;
  double sx = 0.0;
  double sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    const double k = heading(t0 + i * h);
    sx += w * std::sin(k);
    sy += w * std::cos(k);
  }
  dx += speed * sx * h / 3.0;
  dy += speed * sy * h / 3.0;
}

// ΔX, ΔY over the two rudder phases (seed 001, the ΔX_V, ΔY_V integrals, K_V0 = 0).
void turn_increments(const YawDynamics& dyn, double side, double tau1, double tau2, double speed, TurnSolution& out) {
  const double a = dyn.a_omega() * side;
  auto heading = [&](double t) { return a * (dyn.step_heading(t) - 2.0 * dyn.step_heading(t - tau1)); };
  out.dx_m = 0.0;
  out.dy_m = 0.0;
  simpson_increments(heading, 0.0, tau1, speed, out.dx_m, out.dy_m);
  simpson_increments(heading, tau1, tau1 + tau2, speed, out.dx_m, out.dy_m);
}

// Shared input checks of solve_turn / solve_settled_turn. Empty if usable.
std::string check_turn_input(const TurnParams& params, double dk_rad, double speed_mps) {
  std::string bad = validate_turn_params(params);
  if (!bad.empty()) return bad;
  if (!std::isfinite(dk_rad) || std::fabs(dk_rad) > kMaxTurnRad) {
    return "dk_rad must be finite with |dk| <= 4*pi";
  }
  if (!std::isfinite(speed_mps) || speed_mps < 0.0) return "speed_mps must be finite and >= 0";
  return {};
}

// Heading and yaw-rate conditions at the end of the second phase, in units of 1/aω
// (seconds) and of aω: F1 = h(τ1+τ2) − 2h(τ2) − ΔK/aω, F2 = g(τ1+τ2) − 2g(τ2).
struct EndConditions {
  double f1;
  double f2;
};
EndConditions end_conditions(const YawDynamics& dyn, double tau1, double tau2, double d) {
  const double t = tau1 + tau2;
  return {dyn.step_heading(t) - 2.0 * dyn.step_heading(tau2) - d, dyn.step_rate(t) - 2.0 * dyn.step_rate(tau2)};
}

bool converged(const YawDynamics& dyn, double tau1, double tau2, double d) {
  const EndConditions e = end_conditions(dyn, tau1, tau2, d);
  const double a = dyn.a_omega();
  return std::isfinite(tau1) && std::isfinite(tau2) && tau1 > 0.0 && tau2 >= 0.0 &&
         std::fabs(e.f1 * a) <= kResidualTolerance && std::fabs(e.f2) <= kResidualTolerance;
}

// τ2 for a given τ1 from the yaw-rate condition alone, by bisection: F2(0) = g(τ1) > 0
// and F2 → −1 as τ2 → ∞.
double tau2_for_tau1(const YawDynamics& dyn, double tau1) {
  auto f2 = [&](double tau2) { return dyn.step_rate(tau1 + tau2) - 2.0 * dyn.step_rate(tau2); };
  double lo = 0.0;
  double hi = std::max(1.0, dyn.slow_time_constant_s());
  for (int i = 0; i < 200 && f2(hi) > 0.0; ++i) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > kTauTolerance * (1.0 + hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    (f2(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Newton on (F1, F2) with backtracking on the scaled residual. Start: τ1 = ΔK/aω, τ2
// from the yaw-rate condition (the Jacobian is singular at τ2 = 0).
bool newton_turn(const YawDynamics& dyn, double d, double& tau1, double& tau2, int& iterations) {
  const double scale2 = dyn.slow_time_constant_s();  // F2 [-] → seconds, like F1
  auto norm = [&](double t1, double t2) {
    const EndConditions e = end_conditions(dyn, t1, t2, d);
    return std::hypot(e.f1, e.f2 * scale2);
  };
  tau1 = d;
  tau2 = tau2_for_tau1(dyn, tau1);
  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    ++iterations;
    const EndConditions e = end_conditions(dyn, tau1, tau2, d);
    const double t = tau1 + tau2;
    const double gt = dyn.step_rate(t);
    const double gdt = dyn.step_accel(t);
    // Jacobian of (F1, F2) with respect to (τ1, τ2); h' = g, g' = step_accel.
    const double j11 = gt;
    const double j12 = gt - 2.0 * dyn.step_rate(tau2);
    const double j21 = gdt;
    const double j22 = gdt - 2.0 * dyn.step_accel(tau2);
    const double det = j11 * j22 - j12 * j21;
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det)) return false;
    const double d1 = (e.f1 * j22 - e.f2 * j12) / det;
    const double d2 = (j11 * e.f2 - j21 * e.f1) / det;
    const double n0 = std::hypot(e.f1, e.f2 * scale2);
    double lambda = 1.0;
    double n1 = tau1;
    double n2 = tau2;
    for (int k = 0; k < 60; ++k) {
      n1 = tau1 - lambda * d1;
      n2 = tau2 - lambda * d2;
      if (n1 > 0.0 && n2 >= 0.0 && norm(n1, n2) < n0) break;
      lambda *= 0.5;
    }
    const bool small_step =
        std::fabs(n1 - tau1) <= kTauTolerance * (1.0 + tau1) && std::fabs(n2 - tau2) <= kTauTolerance * (1.0 + tau2);
    if (n1 > 0.0 && n2 >= 0.0) {
      tau1 = n1;
      tau2 = n2;
    }
    if (small_step || n0 == 0.0) break;
  }
  return converged(dyn, tau1, tau2, d);
}

// Time constants ordered (slow, fast) as YawDynamics sees them.
void ordered_constants(const TurnParams& p, double& t_slow, double& t_fast, bool& critical) {
  t_slow = std::max(p.t1_s, p.t2_s);
  t_fast = std::min(p.t1_s, p.t2_s);
  critical = (t_slow - t_fast) <= kCriticalRelSeparation * t_slow;
  if (critical) t_slow = t_fast = 0.5 * (p.t1_s + p.t2_s);
}

}  // namespace

std::string validate_turn_params(const TurnParams& p) {
  if (!std::isfinite(p.t1_s) || !(p.t1_s > 0.0)) return "turn.t1_s must be finite and > 0";
  if (!std::isfinite(p.t2_s) || !(p.t2_s > 0.0)) return "turn.t2_s must be finite and > 0";
  if (!std::isfinite(p.k_omega_per_s) || !(p.k_omega_per_s > 0.0)) {
    return "turn.k_omega_per_s must be finite and > 0";
  }
  if (!std::isfinite(p.rudder_rad) || !(p.rudder_rad > 0.0) || p.rudder_rad > 0.5 * kPi) {
    return "turn.rudder_rad must be in (0, pi/2]";
  }
  return {};
}

// ---------------------------------------------------------------------------------------
// YawDynamics

YawDynamics::YawDynamics(const TurnParams& params)
    : t1_(0.0),
      t2_(0.0),
      critical_(false),
      a_omega_(params.k_omega_per_s * params.rudder_rad),
      inv_t1_(0.0),
      inv_t2_(0.0),
      inv_sep_(0.0) {
  ordered_constants(params, t1_, t2_, critical_);
  inv_t1_ = 1.0 / t1_;
  inv_t2_ = 1.0 / t2_;
  inv_sep_ = critical_ ? 0.0 : 1.0 / (t1_ - t2_);
}

double YawDynamics::step_heading(double t) const {
  if (!(t > 0.0)) return 0.0;
  if (critical_) {
    const double m = -std::expm1(-t / t1_);
    const double e = 1.0 - m;
    return t - (2.0 * t1_ * m - t * e);
  }
  const double m1 = -std::expm1(-t / t1_);
  const double m2 = -std::expm1(-t / t2_);
  return t - (t1_ * t1_ * m1 - t2_ * t2_ * m2) / (t1_ - t2_);
}

double YawDynamics::step_rate(double t) const {
  if (!(t > 0.0)) return 0.0;
  if (critical_) {
    const double m = -std::expm1(-t / t1_);
    return m - (t / t1_) * (1.0 - m);
  }
  const double m1 = -std::expm1(-t / t1_);
  const double m2 = -std::expm1(-t / t2_);
  return (t1_ * m1 - t2_ * m2) / (t1_ - t2_);
}

double YawDynamics::step_accel(double t) const {
  if (!(t > 0.0)) return 0.0;
  if (critical_) return (t / (t1_ * t1_)) * std::exp(-t / t1_);
  return (std::exp(-t / t1_) - std::exp(-t / t2_)) / (t1_ - t2_);
}

YawDynamics::Step YawDynamics::step(double h) const {
  Step s{};
  s.h_s = h;
  s.m1 = -std::expm1(-h / t1_);
  s.m2 = critical_ ? s.m1 : -std::expm1(-h / t2_);
  s.e1 = 1.0 - s.m1;
  s.e2 = 1.0 - s.m2;
  return s;
}

// Closed-form state transition of T1T2 r'' + (T1+T2) r' + r = aω·u (r = K') over one step
// with constant u: r − aω·u = A e^(−t/T1) + B e^(−t/T2) (or (C1 + C2 t) e^(−t/T) when
// critically damped), A, B from r(0), r'(0); K is its integral.
YawState YawDynamics::propagate(const YawState& s, double u, const Step& st) const {
  const double target = a_omega_ * u;
  const double r0 = s.yaw_rate_radps - target;
  const double a0 = s.yaw_accel_radps2;
  const double h = st.h_s;
  YawState out;
  if (critical_) {
    const double tc = t1_;
    const double c1 = r0;
    const double c2 = a0 + r0 * inv_t1_;
    const double poly = c1 + c2 * h;
    out.yaw_rate_radps = target + poly * st.e1;
    out.yaw_accel_radps2 = (c2 - poly * inv_t1_) * st.e1;
    out.heading_rad = s.heading_rad + target * h + c1 * tc * st.m1 + c2 * (tc * tc * st.m1 - tc * h * st.e1);
    return out;
  }
  const double a = t1_ * (t2_ * a0 + r0) * inv_sep_;
  const double b = -t2_ * (r0 + t1_ * a0) * inv_sep_;
  out.yaw_rate_radps = target + a * st.e1 + b * st.e2;
  out.yaw_accel_radps2 = -a * st.e1 * inv_t1_ - b * st.e2 * inv_t2_;
  out.heading_rad = s.heading_rad + target * h + a * t1_ * st.m1 + b * t2_ * st.m2;
  return out;
}

// Free motion: r = A e^(−t/T1) + B e^(−t/T2) (critical: (C1 + C2 t) e^(−t/T)), so the
// heading still to come is A·T1 + B·T2 (critical: C1·T + C2·T²); A, B as in propagate.
double YawDynamics::rest_heading(const YawState& s) const {
  const double r0 = s.yaw_rate_radps;
  const double a0 = s.yaw_accel_radps2;
  if (critical_) {
    const double c2 = a0 + r0 * inv_t1_;
    return s.heading_rad + r0 * t1_ + c2 * t1_ * t1_;
  }
  const double a = t1_ * (t2_ * a0 + r0) * inv_sep_;
  const double b = -t2_ * (r0 + t1_ * a0) * inv_sep_;
  return s.heading_rad + a * t1_ + b * t2_;
}

// ---------------------------------------------------------------------------------------
// Turns

TurnSolution solve_turn(const TurnParams& params, double dk_rad, double speed_mps) {
  TurnSolution out;
  out.reason = check_turn_input(params, dk_rad, speed_mps);
  if (!out.reason.empty()) return out;
  if (dk_rad == 0.0) {
    out.ok = true;
    return out;
  }
  const YawDynamics dyn(params);
  const double a = dyn.a_omega();
  const double d = std::fabs(dk_rad) / a;  // ΔK/aω [s]
  double t1 = 0.0;
  double t2 = 0.0;
  bool critical = false;
  ordered_constants(params, t1, t2, critical);

  // Simple iteration, seed 001 (6)-(7), in the exact form of the two end conditions:
  //  (7) from K'(τ1+τ2) = 0, solved for the slow exponential (T1 the larger constant):
  //      τ2 = −T1 ln{ [(T1−T2)/T1 + (T2/T1) e^(−τ2/T2) (2 − e^(−τ1/T2))] / (2 − e^(−τ1/T1)) }
  //  (6) from K(τ1+τ2) = ΔK:
  //      τ1 = τ2 + c(τ1+τ2) − 2c(τ2) + ΔK/aω,  c(t) = [T1²(1−e^(−t/T1)) − T2²(1−e^(−t/T2))]/(T1−T2)
  // The printed (6)-(7) drop/mix factors (as printed they converge to τ2 ≈ 0, far from
  // turn.csv); these are the same relations derived exactly, iterated the paper's way:
  // start τ1 = ΔK/aω, τ2 = 0 (first-order model), τ2 by (7), then τ1 by (6).
  // When T1 ≈ T2 (critically damped) (7) degenerates to τ2 = τ2: go straight to Newton.
  double tau1 = d;
  double tau2 = 0.0;
  bool simple_ok = false;
  if (!critical) {
    auto c = [&](double t) { return t - dyn.step_heading(t); };
    for (int it = 0; it < kMaxSimpleIterations; ++it) {
      ++out.iterations;
      const double e2 = std::exp(-tau2 / t2);
      const double e1 = ((t1 - t2) / t1 + (t2 / t1) * e2 * (2.0 - std::exp(-tau1 / t2))) / (2.0 - std::exp(-tau1 / t1));
      if (!(e1 > 0.0) || !std::isfinite(e1)) break;
      const double n2 = std::max(0.0, -t1 * std::log(e1));
      const double n1 = n2 + c(tau1 + n2) - 2.0 * c(n2) + d;
      if (!std::isfinite(n1) || !(n1 > 0.0)) break;
      const bool small =
          std::fabs(n1 - tau1) <= kTauTolerance * (1.0 + tau1) && std::fabs(n2 - tau2) <= kTauTolerance * (1.0 + tau2);
      tau1 = n1;
      tau2 = n2;
      if (small) {
        simple_ok = converged(dyn, tau1, tau2, d);
        break;
      }
    }
  }
  if (!simple_ok) {
    out.used_newton = true;
    if (!newton_turn(dyn, d, tau1, tau2, out.iterations)) {
      out.reason = "turn solver did not converge (simple iteration and Newton)";
      return out;
    }
  }
  out.ok = true;
  out.tau1_s = tau1;
  out.tau2_s = tau2;
  turn_increments(dyn, sign_of(dk_rad), tau1, tau2, speed_mps, out);
  return out;
}

TurnSolution solve_settled_turn(const TurnParams& params, double dk_rad, double speed_mps, bool with_increments) {
  TurnSolution out;
  out.reason = check_turn_input(params, dk_rad, speed_mps);
  if (!out.reason.empty()) return out;
  if (dk_rad == 0.0) {
    out.ok = true;
    return out;
  }
  const YawDynamics dyn(params);
  const double d = std::fabs(dk_rad) / dyn.a_omega();
  // aω(τ1 − τ2) = |dk| → τ1 = τ2 + d; K'(τ1+τ2) = 0 → F(τ2) = g(2τ2 + d) − 2g(τ2) = 0,
  // F(0) = g(d) > 0, F → −1: bracket and safeguarded Newton.
  auto f = [&](double x) { return dyn.step_rate(2.0 * x + d) - 2.0 * dyn.step_rate(x); };
  auto fp = [&](double x) { return 2.0 * dyn.step_accel(2.0 * x + d) - 2.0 * dyn.step_accel(x); };
  double lo = 0.0;
  double hi = std::max(1.0, dyn.slow_time_constant_s());
  for (int i = 0; i < 200 && f(hi) > 0.0; ++i) hi *= 2.0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    ++out.iterations;
    const double fx = f(x);
    if (fx == 0.0) break;
    (fx > 0.0 ? lo : hi) = x;
    const double dfx = fp(x);
    double nx = (dfx != 0.0) ? x - fx / dfx : 0.5 * (lo + hi);
    if (!(nx > lo && nx < hi)) nx = 0.5 * (lo + hi);
    const bool small = std::fabs(nx - x) <= kTauTolerance * (1.0 + x) || hi - lo <= kTauTolerance * (1.0 + hi);
    x = nx;
    if (small) break;
  }
  out.used_newton = true;
  const double tau2 = x;
  const double tau1 = x + d;
  if (!std::isfinite(tau1) || std::fabs(f(x)) > kResidualTolerance) {
    out.reason = "settled-turn solver did not converge";
    return out;
  }
  out.ok = true;
  out.tau1_s = tau1;
  out.tau2_s = tau2;
  if (with_increments) turn_increments(dyn, sign_of(dk_rad), tau1, tau2, speed_mps, out);
  return out;
}

HeadingState turn_heading(const TurnParams& params, double tau1_s, double tau2_s, double side, double t_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!validate_turn_params(params).empty() || !std::isfinite(tau1_s) || !std::isfinite(tau2_s) ||
      !std::isfinite(side) || !std::isfinite(t_s) || tau1_s < 0.0 || tau2_s < 0.0) {
    return {nan, nan, nan};
  }
  const YawDynamics dyn(params);
  const double a = dyn.a_omega() * sign_of(side);
  const double ta = t_s - tau1_s;
  const double tb = t_s - tau1_s - tau2_s;
  HeadingState out;
  // Superposition of rudder steps +1 at 0, −2 at τ1, +1 at τ1+τ2.
  out.heading_rad = a * (dyn.step_heading(t_s) - 2.0 * dyn.step_heading(ta) + dyn.step_heading(tb));
  out.yaw_rate_radps = a * (dyn.step_rate(t_s) - 2.0 * dyn.step_rate(ta) + dyn.step_rate(tb));
  out.yaw_accel_radps2 = a * (dyn.step_accel(t_s) - 2.0 * dyn.step_accel(ta) + dyn.step_accel(tb));
  return out;
}

}  // namespace shipauto::planner
