#pragma once
// Collision-return planner: the paper's operational method (seed 001, "метод оперативного
// керування"; docs/MODELS.md section 2).
//
// Frames and units: x east, y north [m]; courses clockwise from north [rad]; time [s]
// from the moment of planning (t = 0 at the given own-ship state).
//
// Programmed track: the straight line through (x_m, y_m) on course K0. Cross-track offset
// d = (p − p0)·(cos K0, −sin K0), positive to starboard of the track direction; the side
// to turn to reach the track is q = −sign(d) (seed 001, q_v = −sign(Δ_yv)). On the track
// (|d| ≤ 1 mm) the side is the one the ship is drifting away to; on the track and on K0
// there is nothing to do (ok = false, reason says so).
//
// Trajectory types (shipauto's reading, docs/MODELS.md section 2):
//   type 1: turn onto the return course K_b = K0 + q·α the short way, run straight, turn
//           onto K0 so as to end on the track;
//   type 2: the same with the first turn the long way round (through 360° − |ΔK|);
//   type 3: hold the evasion course for an extra time t_e = n·type3_step_s, then a type-1
//           return, n = 1, 2, … ≤ max_type3_iterations until admissible.
// For each type in order: first approximation, then simulation at steps dt of own ship
// (third-order turn model, turn_model.hpp) and of every target (straight, or on a circle
// at its rate of turn), distance L(t) to every target and min L; the first type with
// min L ≥ L_d is chosen (seed 001: "min L ≥ L_d → допустима").
//
// Rudder schedule: each turn is the two-phase rudder turn (+β for τ1, −β for τ2, then
// amidships) of solve_settled_turn, i.e. with the *settled* course change equal to the
// wanted one, because with the paper's turn (K = ΔK, K' = 0 at the end) the course drifts
// a further 1°–17° once the rudder is amidships (docs/MODELS.md) and the leg would not run on
// K_b. The simulated heading therefore crosses K_b (and K0) and relaxes back onto it.
//
// Refined times (seed 001, the t_bn … t_kk paragraph, docs/MODELS.md):
//   t_bn = start of the turn onto K_b (0, or t_e for type 3);
//   t_bk = the simulated moment the heading first reaches K_b;
//   t_kn = t_bk + (L_b − L_k)/(Vv·|sin(K0 − K_b)|), L_b the distance to the track at t_bk
//          of the straight leg (the settled leg line, so the heading overshoot after t_bk
//          is accounted for), L_k the distance towards the track the final turn covers
//          (simulated final turn until settled); then corrected from a simulation of the
//          whole manoeuvre so that the settled track after the final turn has no offset;
//   t_kk = t_kn + τ_k, τ_k the simulated time from t_kn until the heading reaches K0.
// Own ship is taken to be on a steady course at t = 0 (own.rate_of_turn_radps is not
// used); targets keep their speed and rate of turn.
//
// min L is taken over [0, horizon_s]: the manoeuvre and the run along the track after it
// (a return that ends on a collision course is not admissible), from samples at dt with
// the relative position linear between samples. A return whose t_kk is beyond the horizon
// is not admissible.
//
// Table 1 classification (situations G1..G18 → paired manoeuvres M_{i,j}, situation.hpp):
// it needs q_c, the side the target must turn to reach *its* programmed track, which the
// planner's inputs above do not contain. The four-argument plan_return therefore leaves
// `situation` and `paired_maneuver` empty (as the service does, having no target tracks);
// the overload with target_tracks fills them for one target, the nearest by CPA
// (situation_target_index): `situation` = "G1".."G18" or "unclassified: <why>" (also when
// that target's track is not given), `paired_maneuver` = "M(+,-)" etc. or "". The
// classification is reported next to the plan; the trajectory type is still chosen by
// simulation as above. See situation.hpp for the reading of γ, K_1, K_vmin/max and the
// typos of G4 and G7 (docs/MODELS.md: "G4 looks column-swapped, G7 repeats G8").
//
// Outcomes are typed (PlanOutcome; Situation::classified and g): code decides on those;
// Plan::reason, Plan::situation and the notes are the texts for people and the outputs.
//
// Pure: no clocks, no logging, no global state; thread-safe.
//
// The pieces (services/return_planner/README.md "Planner internals"): rudder_schedule.hpp
// (turns as rudder events, the closed-form heading, root_finder.hpp for t_bk and t_kk),
// own_ship_sim.hpp (own ship stepped through a schedule), exposure.hpp (min L: the one
// distance loop, with the trace as an optional sink), candidates.hpp (one return of a type
// after a hold); this header and planner.cpp are the API and the order the types are tried.

#include <optional>
#include <string>
#include <vector>

#include "services/return_planner/core/relative_motion.hpp"
#include "services/return_planner/core/rudder_schedule.hpp"
#include "services/return_planner/core/situation.hpp"
#include "services/return_planner/core/turn_model.hpp"

namespace shipauto::planner {

struct Track {
  double x_m;         // a point on the programmed track, east [m]
  double y_m;         // north [m]
  double course_rad;  // K0, the track direction [rad]
};

struct PlannerSettings {
  TurnParams turn;
  double intercept_angle_rad = 0.5235987755982988;  // α, 30°; in (0, π/2]
  double safe_distance_m = 1852.0;                  // L_d ≥ 0
  double dt_s = 1.0;                                // simulation step > 0
  double horizon_s = 1800.0;                        // simulated time > 0, ≤ 1e7·dt
  int max_type3_iterations = 20;                    // ≥ 0
  double type3_step_s = 60.0;                       // t_e increment > 0
};

// Empty if the settings are usable; otherwise names the bad field and the allowed range.
[[nodiscard]] std::string validate_settings(const PlannerSettings& settings);

struct TypeTrial {
  int trajectory_type = 0;    // 1, 2, 3
  bool admissible = false;    // min L ≥ L_d and the return completes within the horizon
  double min_distance_m = 0;  // min L over all targets (NaN if not simulated)
  double hold_s = 0;          // type 3: the extra time on the evasion course t_e
  std::string note;           // why not admissible (empty if admissible)
};

// TurnCommand, one two-phase rudder turn of a plan: rudder_schedule.hpp.

// How plan_return ended.
enum class PlanOutcome {
  kPlanned,             // an admissible return (Plan::ok)
  kAlreadyOnTrack,      // own ship on the programmed track and course: nothing to do
  kNoAdmissibleReturn,  // simulated (trials filled), no return admissible within the horizon
  kInvalidInput,        // rejected before any simulation (no trials); Plan::reason names why
};

// The name table of PlanOutcome: what Plan::reason says for it ("invalid input" for
// kInvalidInput, whose reason names the problem instead; "planned" for kPlanned, whose
// reason is empty).
const char* to_string(PlanOutcome outcome);

struct Plan {
  PlanOutcome outcome = PlanOutcome::kInvalidInput;
  bool ok = false;               // outcome == kPlanned
  std::string reason;            // "" if ok; else to_string(outcome), or the problem of invalid input
  int trajectory_type = 0;       // 1..3 (0 if none)
  double return_course_rad = 0;  // K_b in [0, 2π)
  double t_bn_s = 0;
  double t_bk_s = 0;
  double t_kn_s = 0;
  double t_kk_s = 0;
  double min_distance_m = 0;       // min L of the chosen plan (or best trial if none)
  double min_distance_time_s = 0;  // when min L occurs
  double safe_distance_m = 0;      // L_d used
  bool admissible = false;
  int iterations = 0;              // type-3 lengthening iterations (0 for types 1, 2)
  std::string situation;           // to_string(situation_details) ("G1".."G18" / "unclassified:
                                   // <why>"); "" if not asked
  std::string paired_maneuver;     // Table 1 "M(+,-)" etc.; "" if unclassified or not asked
  int situation_target = -1;       // index of the target classified (-1: none)
  Situation situation_details;     // the full classification (classified = false if none)
  std::vector<TypeTrial> trials;   // every simulated candidate, in order
  double cross_track_m = 0;        // own ship's offset at t = 0, + to starboard of the track
  int turn_side = 0;               // q = −sign(offset) used for the chosen return
  TurnCommand first_turn;          // onto K_b (dk_rad = 0: already on K_b)
  TurnCommand final_turn;          // onto K0
  double final_cross_track_m = 0;  // offset once the final turn has settled (≈ 0)
};

[[nodiscard]] Plan plan_return(const ShipState& own, const Track& programmed, const std::vector<ShipState>& targets,
                               const PlannerSettings& settings);

// As above, and classifies the initial situation (Table 1) of own ship and the target
// nearest by CPA. target_tracks: empty (no classification, as the overload above) or one
// entry per target, its programmed track or nullopt if unknown (→ "unclassified: ...").
// Any other size is invalid input (ok = false). The situation is filled whenever the inputs
// are valid, whatever the plan's outcome.
[[nodiscard]] Plan plan_return(const ShipState& own, const Track& programmed, const std::vector<ShipState>& targets,
                               const std::vector<std::optional<Track>>& target_tracks, const PlannerSettings& settings);

// Signed cross-track offset of (x, y) from the track, + to starboard of its direction.
double cross_track_offset(const Track& track, double x_m, double y_m);

// The simulated tracks of a plan, for --trace: one sample per dt over [0, horizon_s].
struct TraceSample {
  double t_s;
  double x_m;
  double y_m;
  double course_rad;  // own heading in [0, 2π)
  double yaw_rate_radps;
  double cross_track_m;            // own offset from the programmed track
  double min_target_distance_m;    // distance to the nearest target (NaN if none)
  std::vector<ShipState> targets;  // target states at t_s
};
// Own ship from the same simulation as the plan's min L (exposure.hpp); the targets (and the
// nearest one's distance) as advance_ship puts them at each sample. Empty if plan.ok is
// false or the inputs are invalid.
[[nodiscard]] std::vector<TraceSample> trace_plan(const ShipState& own, const Track& programmed,
                                                  const std::vector<ShipState>& targets,
                                                  const PlannerSettings& settings, const Plan& plan);

}  // namespace shipauto::planner
