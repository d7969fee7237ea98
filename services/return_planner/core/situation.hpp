#pragma once
// Initial situations G1..G18 and paired manoeuvres M_{i,j} of Table 1 (seed 001, "Таблиця 1.
// Відповідність парних маневрів M_{i,j} початковим ситуаціям G_ξ"; docs/MODELS.md section 2).
//
// Paired manoeuvre M_{i,j} = (G_i^(v), G_j^(c)): own ship ("vessel", v) turns i and the target
// (c) turns j, each + (starboard), − (port) or 0 (holds its course); M_{0,0} is excluded by
// the paper, so there are eight. Table 1 lists the initial situations whose pair opens the
// distance (the paper's subset Mn_1) with the return-trajectory type of each ship.
//
// Reading of the symbols the paper leaves undefined (shipauto's, stated here and in
// services/return_planner/README.md "Situations (Table 1)"):
//   q_v, q_c  side each ship must turn to reach its own programmed track:
//             q = −sign(cross-track offset), offset + to starboard of the track direction
//             (the paper's q_v = −sign(Δ_yv)); |offset| ≤ 1 mm counts as on the track, q = 0.
//   ΔK        Kv − Kc (as in eqs. 2-4), wrapped to [0°, 360°).
//   γ         relative bearing of the target from own ship, measured from own ship's heading
//             (course), clockwise, in [0°, 360°): γ = bearing(own → target) − Kv. Every row
//             has γ in [90°, 270°], i.e. the target abaft own ship's beam: the ships have
//             passed each other and the distance opens, which is what the table is about.
//   K_1       in K_cmin = K_1 + arccos ρ, K_cmax = K_1 − arccos ρ (ρ = Vc/Vv < 1): K_1 = Kv.
//             Then, since ∂Kot/∂Kc = ρ(ρ − cosΔK)/D, the clockwise arc [K_cmin, K_cmax] is
//             exactly where ∂Kot/∂Kc ≥ 0 and [K_cmax, K_cmin] where ∂Kot/∂Kc ≤ 0, which is
//             what the paper states for M_{0,+} and M_{0,−}.
//   K_vmin,max  by the same argument with the ships' roles swapped (rows G14, G16, G17,
//             where Vc > Vv): K_vmin = Kc + arccos(Vv/Vc), K_vmax = Kc − arccos(Vv/Vc);
//             [K_vmin, K_vmax] is where ∂Kot/∂Kv = (1 − ρ cosΔK)/D ≥ 0, [K_vmax, K_vmin]
//             where it is ≤ 0. With these, every ranged row reads the same way: Kot
//             increasing with γ in [90°, 180°], Kot decreasing with γ in [180°, 270°].
//   [a, b]    a closed clockwise arc from a to b (so [270°, 360°] contains 0°), widened by
//             1e-9° for rounding. "–" in the ΔK column: any value.
//   Tr        trajectory type of a ship: 1 if its turn in the pair is to its side q (the short
//             return), 2 if to the other side (the long way round), "–" (0 here) if it holds.
//
// The two apparent typos (the rule for Tr holds for every other row):
//   G4  printed M_{−,−}, Tr_v = 2, Tr_c = 1. The mirror image of G2 (q_v = +1, q_c = −1,
//       M_{+,+}, Tr 1/2) is M_{−,−} with Tr 1/2, and by the Tr rule own ship turning −
//       with q_v = −1 is type 1: the two Tr columns are swapped. Used: M_{−,−}, Tr 1 / 2.
//   G7  printed M_{−,+}, Tr 1 / 1: the manoeuvre repeats G8's. The mirror image of G5
//       (M_{+,+}, Tr 1/1) is M_{−,−}, Tr 1/1, and M_{−,+} with q_c = −1 would make the
//       target type 2. Used: M_{−,−}, Tr 1 / 1.
// Identical conditions: G5/G6 (q = +1/+1, γ in [90°, 270°]) and G7/G8 (q = −1/−1). The
// classifier is first-match in table order, so it returns G5 and G7: the rows in which both
// ships use the type-1 return, the fastest (the paper: of admissible returns the one needing
// less time is chosen). G6 and G8 are never returned; they are reported in also_matching.
// The same first-match rule settles every other overlap: a "–" row after a ranged row with
// the same q (G2 after G1, G4 after G3) takes the rest, and a value on a shared boundary
// (γ = 180°, an arc end point) goes to the earlier row.
//
// Not covered by Table 1 (unclassified, Situation::reason says why; named "unclassified:
// <why>"): q_v = q_c = 0 (no pair); a target forward of the beam (γ outside the rows'
// ranges); the combinations the table does not list (e.g. q_v = 0, q_c = +1, γ in [90°,
// 180°], Vv > Vc, Kc in the open arc (K_cmax, K_cmin); the mirror images of G11 and G16 are
// missing from the table).
//
// The classification is a first approximation of which pair opens the distance; the planner
// still chooses own ship's trajectory type by simulation (planner.hpp). Pure, no state.

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "services/return_planner/core/relative_motion.hpp"

namespace shipauto::planner {

// The turn of each ship in a paired manoeuvre: +1 starboard, −1 port, 0 holds its course.
struct PairedManeuver {
  int own = 0;
  int target = 0;
};
bool operator==(const PairedManeuver& a, const PairedManeuver& b);

// "M(+,-)", "M(0,+)", ... (ASCII form of M_{i,j}).
std::string maneuver_name(const PairedManeuver& m);

// Condition of the ΔK column of Table 1.
enum class CourseCondition {
  kAny,                 // "–"
  kDeltaKArc,           // ΔK in [dk_lo_deg, dk_hi_deg]
  kTargetCourseMinMax,  // Kc in [K_cmin, K_cmax]
  kTargetCourseMaxMin,  // Kc in [K_cmax, K_cmin]
  kOwnCourseMinMax,     // Kv in [K_vmin, K_vmax]
  kOwnCourseMaxMin,     // Kv in [K_vmax, K_vmin]
};

// Condition of the note column (speed ratio).
enum class SpeedCondition {
  kAny,
  kOwnFaster,        // Vv > Vc
  kOwnNotFaster,     // Vv ≤ Vc
  kTargetFaster,     // Vc > Vv
  kTargetNotFaster,  // Vc ≤ Vv
};

struct Table1Row {
  int g;    // ξ of G_ξ
  int q_v;  // −1, 0, +1
  int q_c;
  CourseCondition course;
  double dk_lo_deg;  // kDeltaKArc only
  double dk_hi_deg;
  double gamma_lo_deg;
  double gamma_hi_deg;
  SpeedCondition speed;
  PairedManeuver printed_maneuver;  // as printed in the paper
  int printed_tr_v;                 // 1, 2; 0 for "–"
  int printed_tr_c;
  PairedManeuver maneuver;  // as used (typos corrected)
  int tr_v;
  int tr_c;
  const char* note;  // why the used values differ, or "" if they do not
};

// The 18 rows in the paper's order.
const std::array<Table1Row, 18>& table1();

// Trajectory type of a ship that must turn to side q and turns `turn` in the pair:
// 0 if it holds (turn = 0), 1 if turn = q, 2 otherwise.
int trajectory_type_for(int q, int turn);

struct SituationInput {
  int q_v = 0;                   // own ship's side to its track (−1, 0, +1)
  int q_c = 0;                   // the target's side to its track
  double own_course_rad = 0;     // Kv
  double target_course_rad = 0;  // Kc
  double own_speed_mps = 0;      // Vv ≥ 0
  double target_speed_mps = 0;   // Vc ≥ 0
  double gamma_rad = 0;          // γ, relative bearing of the target from own heading
};

struct Situation {
  bool classified = false;
  int g = 0;    // 1..18; 0 when unclassified
  int q_v = 0;  // the sides evaluated (copied from the input)
  int q_c = 0;
  std::string reason;              // unclassified: why no row applies ("" when classified)
  PairedManeuver maneuver;         // M_{i,j} (0, 0 when unclassified)
  int own_type = 0;                // Tr_v: 1, 2, or 0 when own ship holds its course
  int target_type = 0;             // Tr_c
  std::vector<int> also_matching;  // later rows whose conditions hold as well
  std::string note;                // the reading used for this row ("" when none needed)
  // The derived quantities as evaluated [deg]; NaN where not computable.
  double delta_k_deg = std::numeric_limits<double>::quiet_NaN();  // ΔK in [0, 360)
  double gamma_deg = std::numeric_limits<double>::quiet_NaN();    // γ in [0, 360)
};

// Table 1, first match in table order; total and deterministic (see the header comment).
Situation classify_situation(const SituationInput& in);

// The name of a situation, the one place it is spelt: "G5" when classified, else
// "unclassified: " + s.reason.
std::string to_string(const Situation& s);

// q = −sign(offset) with |offset| ≤ 1 mm → 0 (seed 001: q = −sign(Δ_y)).
int side_from_offset(double cross_track_offset_m);

// The input for own ship and a target from their states and sides; γ from the positions
// (NaN when the ships are at the same point).
SituationInput make_situation_input(const ShipState& own, int q_v, const ShipState& target, int q_c);

// The target the situation is classified for: the nearest by CPA on the present courses,
// i.e. the smallest future closest distance (DCPA if TCPA ≥ 0, else the present range; the
// present range when there is no relative motion); ties go to the lower index.
// targets.size() if there are none.
std::size_t situation_target_index(const ShipState& own, const std::vector<ShipState>& targets);

}  // namespace shipauto::planner
