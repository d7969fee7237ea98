#pragma once
// `shipauto calc turn | relative | plan`: the collision-return planner's models on the command
// line (seed 001; docs/MODELS.md section 2; services/return_planner/README.md "Command line").
// Degrees and metres at this edge, radians inside the core.
//
// Exit codes: 0 ok; 2 bad arguments or input (the message names the argument or lists every
// problem of the scenario file with file:line:col); 1 runtime failure. `calc plan` also
// returns 1 when no return is admissible within the horizon (the plan, with every trial, is
// still printed), and 0 with `"ok": false` when own ship is already on its track and course
// (nothing to do).

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "services/cli/command.hpp"
#include "services/return_planner/core/planner.hpp"

namespace shipauto::cli {

// `calc turn`: the paper's two-phase rudder turn (planner::solve_turn), initial course 0.
struct TurnArgs {
  double t1_s = 0;               // --t1, > 0
  double t2_s = 0;               // --t2, > 0
  double k_omega_per_s = 0;      // --k-omega, > 0
  double rudder_deg = 0;         // --rudder-deg, (0, 90]
  double course_change_deg = 0;  // --course-change-deg, [-720, 720], + to starboard
  double speed_mps = 0;          // --speed-mps, >= 0
};
// JSON: {"tau1_s", "tau2_s", "dx_m", "dy_m"} (x east, y north).
int calc_turn(const TurnArgs& args, bool json, std::ostream& out, std::ostream& err);

// `calc relative`: relative motion and CPA (planner::relative_motion).
struct RelativeArgs {
  std::string own;     // --own "X,Y,V,K" (m, m, m/s, deg)
  std::string target;  // --target "X,Y,V,K"
};
// JSON: {"relative_speed_mps", "relative_course_deg", "dkot_dkv", "d2kot_dkv_dkc", "dcpa_m",
// "tcpa_s"}; NaN (no relative motion) → null.
int calc_relative(const RelativeArgs& args, bool json, std::ostream& out, std::ostream& err);

// A scenario file for `calc plan` (keys in services/return_planner/README.md).
struct ScenarioTarget {
  std::string id;
  planner::ShipState state;
  std::optional<planner::Track> track;  // its programmed track (Table 1's q_c), if given
};
struct Scenario {
  std::string file;
  std::string name;  // `name:`, or the file's stem
  planner::ShipState own{};
  planner::Track track{};
  std::vector<ScenarioTarget> targets;
  planner::PlannerSettings settings;

  std::vector<planner::ShipState> target_states() const;
  std::vector<std::optional<planner::Track>> target_tracks() const;
};
// Reads a scenario with config::Document; throws config::ConfigError listing every problem.
Scenario load_scenario(const std::string& path);

// The plan of a scenario (planner::plan_return with the targets' tracks, so the Table 1
// situation is filled).
planner::Plan plan_scenario(const Scenario& scenario);

// The `calc plan --json` document.
nlohmann::json plan_to_json(const Scenario& scenario, const planner::Plan& plan);

// Both ships' simulated tracks (planner::trace_plan) as CSV: t_s, own_x_m, own_y_m,
// own_course_deg, own_yaw_rate_dps, cross_track_m, min_target_distance_m, then per target
// <id>_x_m, <id>_y_m, <id>_course_deg. Empty string on success, else the error.
std::string write_trace_csv(const std::string& path, const Scenario& scenario,
                            const std::vector<planner::TraceSample>& trace);

struct PlanArgs {
  std::string scenario;     // --scenario FILE.yaml
  std::string trace_file;   // --trace FILE.csv (optional)
  std::string figure_dir;   // --figure DIR (optional): write_plan_figure (plan_figure.hpp)
  std::string figure_stem;  // --figure-stem NAME (default: the scenario file's stem)
};
int calc_plan(const PlanArgs& args, bool json, std::ostream& out, std::ostream& err);

// Registration on the `shipauto calc` parent; each sets `action` when its subcommand is parsed.
void add_calc_turn_command(CLI::App& calc, Action& action);
void add_calc_relative_command(CLI::App& calc, Action& action);
void add_calc_plan_command(CLI::App& calc, Action& action);

}  // namespace shipauto::cli
