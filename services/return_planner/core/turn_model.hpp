#pragma once
// Third-order turn model of the collision-return planner (seed 001; docs/MODELS.md section 2).
//
//   T1·T2·K''' + (T1+T2)·K'' + K' = kω·β(t)          (seed 001, equation before (6))
//
// K is the heading [rad], clockwise from north; β the rudder angle [rad], starboard
// positive. With a constant rudder the yaw rate settles at aω = kω·β [rad/s].
//
// A turn by ΔK uses two rudder phases (seed 001, text before (6)): +β for τ1, then −β for
// τ2, chosen so that at τ1+τ2 the heading change is ΔK and the yaw rate K' is zero. The
// model is linear and time-invariant, so the heading is the superposition of step
// responses: with the unit-step heading response h(t) (the paper's first-phase K̄ with
// K0 = 0, aω = 1)
//   h(t) = t − [T1²(1 − e^(−t/T1)) − T2²(1 − e^(−t/T2))]/(T1 − T2)
//   K(t) = aω·[h(t) − 2·h(t − τ1) + h(t − τ1 − τ2)]   (terms with negative argument are 0)
// where the last term is the rudder going amidships at τ1+τ2. This is the exact form of
// the paper's second-phase K̃, whose printed form is garbled.
//
// Facts (docs/MODELS.md section 2, checked in the unit tests): (τ1, τ2) exist and are unique
// for every ΔK > 0; K'' is not zero at τ1+τ2, so with the rudder amidships afterwards the
// heading drifts on to the settled value aω·(τ1 − τ2) ≠ ΔK (the final value of a type-1
// system is aω times the rudder's time integral over β); the drift aω(τ1 − τ2) − ΔK is
// −1° to −17° for the reference ships (turn.csv, dK_drift_after_rudder_zero_deg).
//
// Time constants: the formulas are symmetric in T1, T2. When |T1 − T2| ≤ 1e-5·max(T1, T2)
// the two-exponential form loses precision to cancellation; the critically damped limit
// (double root T = (T1 + T2)/2) is used instead (relative model error ≤ ~1e-10).
//
// All functions are pure and thread-safe. Units: s, rad, rad/s, m, m/s.

#include <string>

namespace shipauto::planner {

struct TurnParams {
  double t1_s = 20.0;                      // T1 [s] > 0
  double t2_s = 2.0;                       // T2 [s] > 0
  double k_omega_per_s = 0.05;             // kω [1/s] > 0: settled yaw rate per radian of rudder
  double rudder_rad = 0.3490658503988659;  // β [rad], 0 < β ≤ π/2 (default 20°)
};

// Empty if the parameters are usable; otherwise names the bad field and the allowed range.
std::string validate_turn_params(const TurnParams& params);

struct TurnSolution {
  bool ok = false;
  std::string reason;   // why ok == false; empty when ok
  double tau1_s = 0.0;  // first rudder phase (+β to the turn side)
  double tau2_s = 0.0;  // second rudder phase (−β), ends with K' = 0
  double dx_m = 0.0;    // east increment over [0, τ1+τ2], start course 0
  double dy_m = 0.0;    // north increment over [0, τ1+τ2]
  int iterations = 0;   // simple iterations (6)-(7) plus Newton iterations, if any
  bool used_newton = false;
};

// Two-phase turn by dk_rad (sign = side: + to starboard, |dk| ≤ 4π, 0 gives an empty
// turn) from course 0 at speed_mps (≥ 0): K(τ1+τ2) = dk, K'(τ1+τ2) = 0.
// (τ1, τ2) by the paper's simple iteration (6)-(7) from τ1 = |ΔK|/aω, τ2 = 0; Newton on
// the exact superposed conditions when the iteration does not converge. ΔX, ΔY by
// composite Simpson (seed 001, the ΔX_V, ΔY_V integrals), error far below 1e-6 m.
TurnSolution solve_turn(const TurnParams& params, double dk_rad, double speed_mps);

// shipauto's variant for the planner (not in the paper): the same two-phase rudder, but
// with K'(τ1+τ2) = 0 and the *settled* heading after the rudder goes amidships equal to
// dk, i.e. aω(τ1 − τ2) = |dk|. The heading overshoots dk by about the drift above and
// relaxes back onto dk, so a straight leg after it really runs on the wanted course.
// dx_m, dy_m are the increments over [0, τ1+τ2], as in solve_turn; with
// with_increments = false they are left 0 (the planner simulates the turn itself).
TurnSolution solve_settled_turn(const TurnParams& params, double dk_rad, double speed_mps, bool with_increments = true);

struct HeadingState {
  double heading_rad = 0.0;       // K − K0
  double yaw_rate_radps = 0.0;    // K'
  double yaw_accel_radps2 = 0.0;  // K''
};

// Heading, yaw rate and yaw acceleration at t_s of a two-phase rudder turn from rest
// (K = K' = K'' = 0 at t = 0, rudder +side·β on [0, τ1), −side·β on [τ1, τ1+τ2), amidships
// after). side: the sign is used (+ starboard, − port, 0 no turn). Exact superposed
// solution of T1T2K''' + (T1+T2)K'' + K' = kω·β. Zero for t_s ≤ 0; NaN fields for invalid
// params or non-finite arguments.
HeadingState turn_heading(const TurnParams& params, double tau1_s, double tau2_s, double side, double t_s);

// State of the yaw dynamics for step-by-step simulation.
struct YawState {
  double heading_rad = 0.0;       // K
  double yaw_rate_radps = 0.0;    // K'
  double yaw_accel_radps2 = 0.0;  // K''
};

// Exact propagation of the yaw dynamics (closed-form state transition, no integration
// error) and the unit-step response functions. Precondition: validate_turn_params(params)
// is empty.
class YawDynamics {
 public:
  explicit YawDynamics(const TurnParams& params);

  // Settled yaw rate for full rudder, aω = kω·β [rad/s].
  double a_omega() const { return a_omega_; }
  // Larger time constant [s]; the slowest mode of the transients.
  double slow_time_constant_s() const { return t1_; }

  // Unit-step responses (aω = 1, rudder stepped at t = 0); 0 for t ≤ 0.
  double step_heading(double t_s) const;  // h(t) [s]
  double step_rate(double t_s) const;     // g(t) = h'(t), 0 → 1
  double step_accel(double t_s) const;    // g'(t) [1/s]

  // Coefficients for propagating over a fixed step (cache them for a fixed dt).
  struct Step {
    double h_s;
    double e1;  // e^(−h/T1)
    double e2;  // e^(−h/T2) (critically damped: equal to e1)
    double m1;  // 1 − e1, computed without cancellation
    double m2;  // 1 − e2
  };
  Step step(double h_s) const;

  // State after h_s with a constant normalised rudder u (−1..1, fraction of β to
  // starboard).
  YawState propagate(const YawState& s, double u, const Step& st) const;
  YawState propagate(const YawState& s, double u, double h_s) const { return propagate(s, u, step(h_s)); }

  // The heading the free motion (rudder amidships, u = 0) from s comes to rest at:
  // K + ∫₀^∞ K' dt, exact. Constant along the free motion.
  double rest_heading(const YawState& s) const;

 private:
  double t1_;      // larger time constant
  double t2_;      // smaller time constant
  bool critical_;  // |T1 − T2| tiny: double root t1_ used
  double a_omega_;
  double inv_t1_;   // 1/t1_
  double inv_t2_;   // 1/t2_
  double inv_sep_;  // 1/(t1_ − t2_) (0 when critically damped)
};

}  // namespace shipauto::planner
