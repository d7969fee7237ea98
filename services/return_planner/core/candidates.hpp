#pragma once
// Candidate returns of the planner (planner.hpp): one return of a given trajectory type after
// a given hold, from the first approximation of its times through their simulated
// refinement to its exposure (min L over the horizon). plan_return tries them in order.

#include <deque>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "services/return_planner/core/exposure.hpp"
#include "services/return_planner/core/planner.hpp"
#include "services/return_planner/core/rudder_schedule.hpp"
#include "services/return_planner/core/turn_model.hpp"

namespace shipauto::planner::detail {

// A turn has settled after this many slow time constants: the heading overshoot has decayed
// to e^-16 ≈ 1e-7 of itself, the remaining lateral drift is below ~1e-5 m.
inline constexpr double kSettleTimeConstants = 16.0;

// A single turn from rest simulated alone until settled: its displacement and the first
// moment the heading reaches the new course. The same turn (same course, course change and
// rudder times) recurs in the trials of a plan — every type-3 hold turns onto the same K_b
// from the same course, and every final turn is K_b → K0 — and depends on the start point
// only by a translation, so each is simulated once per plan.
struct TurnAlone {
  double course0 = 0.0;
  TurnCommand turn;  // start_s = 0
  double t_end = 0.0;
  double dx = 0.0;  // displacement over [0, t_end]
  double dy = 0.0;
  double t_reach = 0.0;  // first time the heading reaches course0 + dk (NaN: never)
};

// What the candidates of one plan share (same turn parameters and own speed): the turn
// solutions, the turns simulated alone, and the scratch of the distance loop.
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
  const TurnAlone& get(const YawDynamics& dyn, double course0, const TurnCommand& turn, double t_end, double speed,
                       double dt);

 private:
  std::deque<TurnAlone> runs_;                             // stable references
  std::deque<std::pair<double, TurnSolution>> solutions_;  // one plan: same params and speed
};

// The inputs of one plan (validated) and what its candidates share.
struct Context {
  const ShipState& own;
  const Track& track;
  const std::vector<ShipState>& targets;
  const PlannerSettings& settings;
  YawDynamics dyn;
  double settle_s;  // kSettleTimeConstants slow time constants
  TargetPositions* positions;
  TurnCache* turns;
};

struct Candidate {
  bool feasible = false;        // simulated over the horizon: exposure is set
  bool beyond_horizon = false;  // the return would end after the horizon
  std::string note;             // why not feasible
  int q = 0;
  double k_b = 0.0;  // unwrapped, K0 + q·α
  TurnCommand first;
  TurnCommand final;
  double t_bn = 0.0;
  double t_bk = 0.0;
  double t_kn = 0.0;
  double t_kk = 0.0;
  double final_offset = std::numeric_limits<double>::quiet_NaN();
  Exposure exposure;
  Schedule schedule;  // the whole manoeuvre, own ship at rest on its course at t = 0
};

// Side to turn to the track from (x, y) on course k: q = −sign(offset) (seed 001); on the
// track, the side the ship is drifting away to; 0 if on the track and on K0.
[[nodiscard]] int side_to_track(const Track& track, double x, double y, double k);

// One return of the given type (1, 2, 3) after holding the present course for `hold`
// seconds: first approximation, simulated refinement of the times, then min L over the
// horizon. Not feasible (note says why) if it cannot be flown or ends beyond the horizon.
[[nodiscard]] Candidate build_candidate(const Context& cx, int type, double hold);

}  // namespace shipauto::planner::detail
