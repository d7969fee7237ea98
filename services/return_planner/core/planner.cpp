#include "services/return_planner/core/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/core/angles.hpp"
#include "services/return_planner/core/candidates.hpp"
#include "services/return_planner/core/exposure.hpp"
#include "services/return_planner/core/own_ship_sim.hpp"

namespace shipauto::planner {

namespace {

using detail::Candidate;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr double kMaxSteps = 1e7;  // horizon_s / dt_s bound (run time)

bool finite_ship(const ShipState& s) {
  return std::isfinite(s.x_m) && std::isfinite(s.y_m) && std::isfinite(s.course_rad) && std::isfinite(s.speed_mps) &&
         std::isfinite(s.rate_of_turn_radps);
}

[[nodiscard]] std::string validate_inputs(const ShipState& own, const Track& track,
                                          const std::vector<ShipState>& targets, const PlannerSettings& settings) {
  if (!finite_ship(own)) return "own ship state is not finite";
  if (!(own.speed_mps > 0.0)) return "own ship speed must be > 0";
  if (!std::isfinite(track.x_m) || !std::isfinite(track.y_m) || !std::isfinite(track.course_rad)) {
    return "programmed track is not finite";
  }
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (!finite_ship(targets[i])) return "target " + std::to_string(i) + " state is not finite";
    if (targets[i].speed_mps < 0.0) return "target " + std::to_string(i) + " speed must be >= 0";
  }
  return validate_settings(settings);
}

// A plan rejected before any simulation: reason names the problem.
Plan invalid_input(const PlannerSettings& settings, std::string why) {
  Plan bad;
  bad.outcome = PlanOutcome::kInvalidInput;
  bad.safe_distance_m = settings.safe_distance_m;
  bad.reason = std::move(why);
  return bad;
}

// trace_plan's sink: one TraceSample per sample of own ship, with the targets at that time.
class TraceRecorder final : public detail::OwnShipSink {
 public:
  TraceRecorder(const Track& track, const std::vector<ShipState>& targets, std::vector<TraceSample>& out)
      : track_(track), targets_(targets), out_(out) {}

  void sample(const detail::OwnSim& sim) override {
    const double t = sim.t();
    out_.push_back(TraceSample{t,
                               sim.x(),
                               sim.y(),
                               wrap_two_pi(sim.yaw().heading_rad),
                               sim.yaw().yaw_rate_radps,
                               cross_track_offset(track_, sim.x(), sim.y()),
                               kNaN,
                               {}});
    TraceSample& ts = out_.back();
    ts.targets.reserve(targets_.size());
    double nearest = kInf;
    for (const ShipState& target : targets_) {
      const ShipState tg = advance_ship(target, t);
      ts.targets.push_back(tg);
      nearest = std::min(nearest, std::hypot(tg.x_m - sim.x(), tg.y_m - sim.y()));
    }
    if (!targets_.empty()) ts.min_target_distance_m = nearest;
  }

 private:
  const Track& track_;
  const std::vector<ShipState>& targets_;
  std::vector<TraceSample>& out_;
};

}  // namespace

const char* to_string(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::kPlanned: return "planned";
    case PlanOutcome::kAlreadyOnTrack: return "own ship is already on the programmed track and course";
    case PlanOutcome::kNoAdmissibleReturn: return "no admissible return within the horizon";
    case PlanOutcome::kInvalidInput: return "invalid input";
  }
  return "unknown plan outcome";
}

double cross_track_offset(const Track& track, double x_m, double y_m) {
  // Starboard normal of the track direction (sin K0, cos K0) is (cos K0, −sin K0).
  return (x_m - track.x_m) * std::cos(track.course_rad) - (y_m - track.y_m) * std::sin(track.course_rad);
}

std::string validate_settings(const PlannerSettings& s) {
  std::string bad = validate_turn_params(s.turn);
  if (!bad.empty()) return bad;
  if (!std::isfinite(s.intercept_angle_rad) || !(s.intercept_angle_rad > 0.0) || s.intercept_angle_rad > 0.5 * kPi) {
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

Plan plan_return(const ShipState& own, const Track& programmed, const std::vector<ShipState>& targets,
                 const PlannerSettings& settings) {
  std::string bad = validate_inputs(own, programmed, targets, settings);
  if (!bad.empty()) return invalid_input(settings, std::move(bad));
  Plan plan;
  plan.safe_distance_m = settings.safe_distance_m;
  plan.cross_track_m = cross_track_offset(programmed, own.x_m, own.y_m);
  if (detail::side_to_track(programmed, own.x_m, own.y_m, own.course_rad) == 0) {
    plan.outcome = PlanOutcome::kAlreadyOnTrack;
    plan.reason = to_string(plan.outcome);
    return plan;
  }
  const YawDynamics dyn(settings.turn);
  detail::TargetPositions positions(targets, settings.horizon_s, settings.dt_s);
  detail::TurnCache turns;
  const detail::Context cx{own,        programmed, targets,
                           settings,   dyn,        detail::kSettleTimeConstants * dyn.slow_time_constant_s(),
                           &positions, &turns};
  const double ld = settings.safe_distance_m;

  double best_min = -kInf;
  auto try_candidate = [&](int type, double hold, Candidate& out) {
    out = detail::build_candidate(cx, type, hold);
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
    plan.outcome = PlanOutcome::kPlanned;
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
  plan.outcome = PlanOutcome::kNoAdmissibleReturn;
  plan.ok = false;
  plan.reason = to_string(plan.outcome);
  plan.admissible = false;
  plan.min_distance_m = best_min == -kInf ? kNaN : best_min;
  plan.min_distance_time_s = kNaN;
  plan.iterations = 0;
  return plan;
}

Plan plan_return(const ShipState& own, const Track& programmed, const std::vector<ShipState>& targets,
                 const std::vector<std::optional<Track>>& target_tracks, const PlannerSettings& settings) {
  if (!target_tracks.empty() && target_tracks.size() != targets.size()) {
    return invalid_input(settings, "target_tracks must be empty or have one entry per target");
  }
  for (std::size_t i = 0; i < target_tracks.size(); ++i) {
    const auto& tr = target_tracks[i];
    if (tr && (!std::isfinite(tr->x_m) || !std::isfinite(tr->y_m) || !std::isfinite(tr->course_rad))) {
      return invalid_input(settings, "programmed track of target " + std::to_string(i) + " is not finite");
    }
  }
  Plan plan = plan_return(own, programmed, targets, settings);
  if (target_tracks.empty() || targets.empty() || plan.outcome == PlanOutcome::kInvalidInput) {
    return plan;
  }
  // Table 1 (situation.hpp): q_v, q_c = −sign(offset) from each ship's own track at t = 0.
  const std::size_t i = situation_target_index(own, targets);
  plan.situation_target = static_cast<int>(i);
  const auto& tr = target_tracks[i];
  if (!tr) {
    plan.situation_details = Situation{};
    plan.situation_details.reason = "programmed track of target " + std::to_string(i) + " not given (q_c undefined)";
  } else {
    const int q_v = side_from_offset(cross_track_offset(programmed, own.x_m, own.y_m));
    const int q_c = side_from_offset(cross_track_offset(*tr, targets[i].x_m, targets[i].y_m));
    plan.situation_details = classify_situation(make_situation_input(own, q_v, targets[i], q_c));
  }
  plan.situation = to_string(plan.situation_details);
  plan.paired_maneuver =
      plan.situation_details.classified ? maneuver_name(plan.situation_details.maneuver) : std::string();
  return plan;
}

std::vector<TraceSample> trace_plan(const ShipState& own, const Track& programmed,
                                    const std::vector<ShipState>& targets, const PlannerSettings& settings,
                                    const Plan& plan) {
  std::vector<TraceSample> trace;
  if (!plan.ok || !validate_inputs(own, programmed, targets, settings).empty()) return trace;
  const YawDynamics dyn(settings.turn);
  const detail::Schedule sch = detail::two_turn_schedule(own.course_rad, plan.first_turn, plan.final_turn);
  detail::TargetPositions positions(targets, settings.horizon_s, settings.dt_s);
  trace.reserve(positions.times().size());
  TraceRecorder recorder(programmed, targets, trace);
  std::vector<double> own_xy;
  // The min L is the plan's own (the same loop); the trace is what is wanted here.
  (void)detail::min_distance_over_horizon(dyn, sch, own, settings.horizon_s, settings.dt_s, positions, own_xy,
                                          &recorder);
  return trace;
}

}  // namespace shipauto::planner
