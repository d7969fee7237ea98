// Unit tests of the Table 1 classification (seed 001, Table 1; situation.hpp).
#include "services/return_planner/core/situation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "common/core/angles.hpp"
#include "services/return_planner/core/planner.hpp"

namespace shipauto::planner {
namespace {

double deg(double d) { return deg_to_rad(d); }

SituationInput in(int q_v, int q_c, double kv_deg, double kc_deg, double vv, double vc, double gamma_deg) {
  SituationInput s;
  s.q_v = q_v;
  s.q_c = q_c;
  s.own_course_rad = deg(kv_deg);
  s.target_course_rad = deg(kc_deg);
  s.own_speed_mps = vv;
  s.target_speed_mps = vc;
  s.gamma_rad = deg(gamma_deg);
  return s;
}

struct Case {
  int expected_g;
  SituationInput input;
  std::vector<int> also;  // rows whose conditions hold as well
};

// One input per row, built from the row's conditions (Vv = 10, Vc = 5: ρ = 0.5,
// arccos ρ = 60°; Vv = 5, Vc = 10 for the Vc > Vv rows).
std::vector<Case> row_cases() {
  return {
      {1, in(1, -1, 0, -45, 8, 6, 135), {2}},  // ΔK = 45 in [0, 90]
      {2, in(1, -1, 0, 180, 8, 6, 135), {}},   // ΔK = 180: only the "–" row
      {3, in(-1, 1, 0, 45, 8, 6, 225), {4}},   // ΔK = 315 in [270, 360]
      {4, in(-1, 1, 0, 180, 8, 6, 225), {}},
      {5, in(1, 1, 30, 200, 8, 6, 180), {6}},    // G6: identical conditions
      {7, in(-1, -1, 30, 200, 8, 6, 200), {8}},  // G8: identical conditions
      {9, in(0, 1, 0, 180, 10, 5, 135), {}},     // Kc = 180 in [Kcmin, Kcmax] = [60, 300]
      {10, in(0, 1, 0, 180, 5, 10, 135), {}},
      {11, in(0, 1, 0, 10, 10, 5, 225), {}},  // Kc = 10 in [Kcmax, Kcmin] = [300, 60]
      {12, in(0, -1, 0, 180, 10, 5, 225), {}},
      {13, in(0, -1, 0, 180, 5, 5, 225), {}},  // Vv = Vc: Vv ≤ Vc
      {14, in(1, 0, 180, 0, 5, 10, 135), {}},  // Kv = 180 in [Kvmin, Kvmax] = [60, 300]
      {15, in(1, 0, 180, 0, 10, 5, 135), {}},
      {16, in(1, 0, 10, 0, 5, 10, 225), {}},  // Kv = 10 in [Kvmax, Kvmin] = [300, 60]
      {17, in(-1, 0, 180, 0, 5, 10, 225), {}},
      {18, in(-1, 0, 180, 0, 10, 10, 225), {}},  // Vc = Vv: Vc ≤ Vv
  };
}

TEST(Situation, EveryRowConstructedFromItsConditionsIsClassifiedBack) {
  for (const Case& c : row_cases()) {
    SCOPED_TRACE("G" + std::to_string(c.expected_g));
    const Situation s = classify_situation(c.input);
    ASSERT_TRUE(s.classified) << s.reason;
    EXPECT_EQ(s.g, c.expected_g);
    EXPECT_EQ(to_string(s), "G" + std::to_string(c.expected_g));
    EXPECT_TRUE(s.reason.empty()) << s.reason;
    const Table1Row& row = table1()[c.expected_g - 1];
    EXPECT_EQ(row.g, c.expected_g);
    EXPECT_EQ(s.maneuver, row.maneuver);
    EXPECT_EQ(s.own_type, row.tr_v);
    EXPECT_EQ(s.target_type, row.tr_c);
    EXPECT_EQ(s.also_matching, c.also);
    EXPECT_TRUE(std::isfinite(s.gamma_deg));
    EXPECT_TRUE(std::isfinite(s.delta_k_deg));
  }
}

TEST(Situation, ExpectedPairsAndTypes) {
  auto check = [](int g, const char* m, int tv, int tc) {
    for (const Case& c : row_cases()) {
      if (c.expected_g != g) continue;
      const Situation s = classify_situation(c.input);
      EXPECT_EQ(maneuver_name(s.maneuver), m) << "G" << g;
      EXPECT_EQ(s.own_type, tv) << "G" << g;
      EXPECT_EQ(s.target_type, tc) << "G" << g;
      return;
    }
    ADD_FAILURE() << "no case for G" << g;
  };
  check(1, "M(+,-)", 1, 1);
  check(2, "M(+,+)", 1, 2);
  check(3, "M(-,+)", 1, 1);
  check(4, "M(-,-)", 1, 2);  // printed Tr 2 / 1: column-swapped
  check(5, "M(+,+)", 1, 1);
  check(7, "M(-,-)", 1, 1);  // printed M(-,+): repeats G8
  check(9, "M(0,+)", 0, 1);
  check(12, "M(0,-)", 0, 1);
  check(14, "M(+,0)", 1, 0);
  check(17, "M(-,0)", 1, 0);
}

TEST(Situation, TableFollowsTheTrajectoryTypeRuleExceptTheTwoTypos) {
  for (const Table1Row& r : table1()) {
    SCOPED_TRACE("G" + std::to_string(r.g));
    // As used: Tr = 1 turning to the side q, 2 the other way, 0 holding.
    EXPECT_EQ(r.tr_v, trajectory_type_for(r.q_v, r.maneuver.own));
    EXPECT_EQ(r.tr_c, trajectory_type_for(r.q_c, r.maneuver.target));
    // A ship on its track (q = 0) holds its course in the pair; the other one turns.
    if (r.q_v == 0) {
      EXPECT_EQ(r.maneuver.own, 0);
    }
    if (r.q_c == 0) {
      EXPECT_EQ(r.maneuver.target, 0);
    }
    const bool printed_consistent = r.printed_tr_v == trajectory_type_for(r.q_v, r.printed_maneuver.own) &&
                                    r.printed_tr_c == trajectory_type_for(r.q_c, r.printed_maneuver.target);
    if (r.g == 4 || r.g == 7) {
      EXPECT_FALSE(printed_consistent);
      EXPECT_NE(std::string(r.note), "");
    } else {
      EXPECT_TRUE(printed_consistent);
      EXPECT_TRUE(r.printed_maneuver == r.maneuver);
      EXPECT_EQ(r.printed_tr_v, r.tr_v);
      EXPECT_EQ(r.printed_tr_c, r.tr_c);
    }
  }
  // G4: the printed manoeuvre is kept, the type columns are swapped.
  const Table1Row& g4 = table1()[3];
  EXPECT_TRUE(g4.printed_maneuver == g4.maneuver);
  EXPECT_EQ(g4.printed_tr_v, 2);
  EXPECT_EQ(g4.printed_tr_c, 1);
  EXPECT_EQ(g4.tr_v, 1);
  EXPECT_EQ(g4.tr_c, 2);
  // G7: the printed types are kept, the manoeuvre (a copy of G8's) becomes M(-,-).
  const Table1Row& g7 = table1()[6];
  const Table1Row& g8 = table1()[7];
  EXPECT_TRUE(g7.printed_maneuver == g8.printed_maneuver);
  EXPECT_EQ(maneuver_name(g7.maneuver), "M(-,-)");
  EXPECT_EQ(g7.tr_v, g7.printed_tr_v);
  EXPECT_EQ(g7.tr_c, g7.printed_tr_c);
  // The corrected table is mirror-symmetric where the paper lists both images:
  // (q_v, q_c, γ, M) ↔ (−q_v, −q_c, 360° − γ, −M), types equal.
  const int pairs[][2] = {{1, 3}, {2, 4}, {5, 7}, {6, 8}, {9, 12}, {10, 13}, {14, 17}, {15, 18}};
  for (const auto& p : pairs) {
    const Table1Row& a = table1()[p[0] - 1];
    const Table1Row& b = table1()[p[1] - 1];
    SCOPED_TRACE("G" + std::to_string(a.g) + " / G" + std::to_string(b.g));
    EXPECT_EQ(a.q_v, -b.q_v);
    EXPECT_EQ(a.q_c, -b.q_c);
    EXPECT_EQ(a.maneuver.own, -b.maneuver.own);
    EXPECT_EQ(a.maneuver.target, -b.maneuver.target);
    EXPECT_EQ(a.tr_v, b.tr_v);
    EXPECT_EQ(a.tr_c, b.tr_c);
    EXPECT_DOUBLE_EQ(a.gamma_lo_deg, 360 - b.gamma_hi_deg);
    EXPECT_DOUBLE_EQ(a.gamma_hi_deg, 360 - b.gamma_lo_deg);
  }
}

TEST(Situation, IdenticalRowsReturnTheFirstAndG6G8AreNeverReturned) {
  // G5/G6 and G7/G8: whatever ΔK and speeds, the first row wins.
  for (double dk : {0.0, 45.0, 180.0, 300.0}) {
    for (double g : {90.0, 150.0, 270.0}) {
      const Situation a = classify_situation(in(1, 1, 100, 100 - dk, 7, 9, g));
      EXPECT_EQ(a.g, 5);
      EXPECT_EQ(a.also_matching, std::vector<int>{6});
      EXPECT_NE(a.note.find("identical"), std::string::npos);
      const Situation b = classify_situation(in(-1, -1, 100, 100 - dk, 9, 7, g));
      EXPECT_EQ(b.g, 7);
      EXPECT_EQ(b.also_matching, std::vector<int>{8});
    }
  }
}

TEST(Situation, Boundaries) {
  // γ ranges are closed: 90 and 180 belong to [90, 180].
  EXPECT_EQ(classify_situation(in(1, -1, 0, -45, 8, 6, 90)).g, 1);
  EXPECT_EQ(classify_situation(in(1, -1, 0, -45, 8, 6, 180)).g, 1);
  EXPECT_FALSE(classify_situation(in(1, -1, 0, -45, 8, 6, 89.999)).classified);
  EXPECT_FALSE(classify_situation(in(1, -1, 0, -45, 8, 6, 180.001)).classified);
  EXPECT_EQ(classify_situation(in(-1, 1, 0, 45, 8, 6, 270)).g, 3);
  EXPECT_FALSE(classify_situation(in(-1, 1, 0, 45, 8, 6, 270.001)).classified);
  EXPECT_EQ(classify_situation(in(1, 1, 0, 0, 8, 6, 270)).g, 5);
  // ΔK ranges are closed: 0 and 90 in G1's [0, 90]; just beyond → G2.
  EXPECT_EQ(classify_situation(in(1, -1, 0, 0, 8, 6, 135)).g, 1);
  EXPECT_EQ(classify_situation(in(1, -1, 90, 0, 8, 6, 135)).g, 1);
  EXPECT_EQ(classify_situation(in(1, -1, 90.001, 0, 8, 6, 135)).g, 2);
  EXPECT_EQ(classify_situation(in(1, -1, 359.999, 0, 8, 6, 135)).g, 2);
  // [270, 360] contains 360 ≡ 0.
  EXPECT_EQ(classify_situation(in(-1, 1, 0, 0, 8, 6, 225)).g, 3);
  EXPECT_EQ(classify_situation(in(-1, 1, 270, 0, 8, 6, 225)).g, 3);
  EXPECT_EQ(classify_situation(in(-1, 1, 269.999, 0, 8, 6, 225)).g, 4);
  // Speed ratio: Vv = Vc is "Vv ≤ Vc" (G10), not "Vv > Vc" (G9).
  EXPECT_EQ(classify_situation(in(0, 1, 0, 180, 6, 6, 135)).g, 10);
  EXPECT_EQ(classify_situation(in(0, 1, 0, 180, 6.000001, 6, 135)).g, 9);
  EXPECT_EQ(classify_situation(in(1, 0, 180, 0, 6, 6, 135)).g, 15);
  EXPECT_EQ(classify_situation(in(1, 0, 180, 0, 6, 6.000001, 135)).g, 14);
  // K_c arc end points (Kv = 0, ρ = 0.5: Kcmin = 60°, Kcmax = 300°) belong to both arcs; at
  // γ = 180 both G9 and G11 hold and the first (G9) is returned.
  const Situation end = classify_situation(in(0, 1, 0, 60, 10, 5, 180));
  EXPECT_EQ(end.g, 9);
  EXPECT_EQ(end.also_matching, std::vector<int>{11});
  EXPECT_EQ(classify_situation(in(0, 1, 0, 60, 10, 5, 135)).g, 9);
  EXPECT_EQ(classify_situation(in(0, 1, 0, 60, 10, 5, 225)).g, 11);
  EXPECT_EQ(classify_situation(in(0, 1, 0, 300, 10, 5, 225)).g, 11);
  EXPECT_FALSE(classify_situation(in(0, 1, 0, 59.999, 10, 5, 135)).classified);
  EXPECT_FALSE(classify_situation(in(0, 1, 0, 60.001, 10, 5, 225)).classified);
  // Exact degrees survive the trip through radians (arcs are widened by 1e-9°).
  for (double g : {90.0, 180.0, 270.0}) {
    SituationInput s = in(1, 1, 0, 0, 8, 6, 0);
    s.gamma_rad = deg_to_rad(g);
    EXPECT_TRUE(classify_situation(s).classified) << g;
  }
}

TEST(Situation, CourseArcsAreWhereThePaperSaysTheDerivativeHasItsSign) {
  // Reading K_1 = Kv: [Kcmin, Kcmax] is where ∂Kot/∂Kc ≥ 0 (G9 with γ in [90, 180]) and
  // [Kcmax, Kcmin] where ∂Kot/∂Kc ≤ 0 (G11 with γ in [180, 270]); likewise for Kv with the
  // roles swapped (G14, G16).
  int checked = 0;
  for (double kv : {0.0, 37.0, 200.0}) {
    for (double kc = 0.5; kc < 360; kc += 1.0) {
      const RelativeMotion m = relative_motion({0, 0, deg(kv), 10}, {1000, -1000, deg(kc), 4});
      ASSERT_TRUE(m.defined);
      if (std::fabs(m.dkot_dkc) < 1e-6) continue;
      EXPECT_EQ(classify_situation(in(0, 1, kv, kc, 10, 4, 135)).g == 9, m.dkot_dkc > 0) << kv << " " << kc;
      EXPECT_EQ(classify_situation(in(0, 1, kv, kc, 10, 4, 225)).g == 11, m.dkot_dkc < 0) << kv << " " << kc;
      EXPECT_EQ(classify_situation(in(0, -1, kv, kc, 10, 4, 225)).g == 12, m.dkot_dkc > 0) << kv << " " << kc;
      const RelativeMotion n = relative_motion({0, 0, deg(kc), 4}, {1000, -1000, deg(kv), 10});
      if (std::fabs(n.dkot_dkv) < 1e-6) continue;
      EXPECT_EQ(classify_situation(in(1, 0, kc, kv, 4, 10, 135)).g == 14, n.dkot_dkv > 0) << kv << " " << kc;
      EXPECT_EQ(classify_situation(in(1, 0, kc, kv, 4, 10, 225)).g == 16, n.dkot_dkv < 0) << kv << " " << kc;
      EXPECT_EQ(classify_situation(in(-1, 0, kc, kv, 4, 10, 225)).g == 17, n.dkot_dkv > 0) << kv << " " << kc;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Situation, UnclassifiedInputsSayWhy) {
  auto why = [](const SituationInput& s) {
    const Situation r = classify_situation(s);
    EXPECT_FALSE(r.classified);
    EXPECT_EQ(r.g, 0);
    EXPECT_FALSE(r.reason.empty());
    EXPECT_EQ(to_string(r), "unclassified: " + r.reason);
    EXPECT_EQ(maneuver_name(r.maneuver), "M(0,0)");
    return r.reason;
  };
  EXPECT_NE(why(in(0, 0, 0, 0, 8, 6, 180)).find("q_v = q_c = 0"), std::string::npos);
  // Target forward of the beam: no row lists γ outside [90, 270].
  const std::string ahead = why(in(1, -1, 0, -45, 8, 6, 10));
  EXPECT_NE(ahead.find("gamma"), std::string::npos);
  EXPECT_NE(ahead.find("G1"), std::string::npos);
  EXPECT_NE(ahead.find("G2"), std::string::npos);
  // Combinations the table does not list: q_v = 0, q_c = +1, Vv > Vc, γ in [90, 180], Kc
  // inside (Kcmax, Kcmin); the mirror image of G11 (q_c = −1, γ in [90, 180]).
  EXPECT_NE(why(in(0, 1, 0, 10, 10, 5, 135)).find("Kc"), std::string::npos);
  why(in(0, -1, 0, 10, 10, 5, 135));
  why(in(0, 1, 0, 180, 5, 10, 225));  // Vv ≤ Vc with γ in [180, 270]: no row
  why(in(2, 1, 0, 0, 8, 6, 180));
  why(in(1, 1, std::nan(""), 0, 8, 6, 180));
  why(in(1, 1, 0, 0, -1, 6, 180));
  SituationInput same = in(1, 1, 0, 0, 8, 6, 180);
  same.gamma_rad = std::nan("");
  EXPECT_NE(why(same).find("gamma undefined"), std::string::npos);
}

TEST(Situation, TotalAndDeterministic) {
  int classified = 0;
  int total = 0;
  for (int qv = -1; qv <= 1; ++qv) {
    for (int qc = -1; qc <= 1; ++qc) {
      for (double g = 0; g < 360; g += 7.5) {
        for (double kc = 0; kc < 360; kc += 15) {
          for (double vc : {0.0, 4.0, 8.0, 12.0}) {
            const SituationInput s = in(qv, qc, 20, kc, 8, vc, g);
            const Situation a = classify_situation(s);
            const Situation b = classify_situation(s);
            ++total;
            EXPECT_EQ(to_string(a), to_string(b));
            EXPECT_EQ(a.g, b.g);
            if (a.classified) {
              ++classified;
              ASSERT_GE(a.g, 1);
              ASSERT_LE(a.g, 18);
              EXPECT_NE(a.g, 6);
              EXPECT_NE(a.g, 8);
              EXPECT_EQ(to_string(a), "G" + std::to_string(a.g));
              const Table1Row& r = table1()[a.g - 1];
              EXPECT_EQ(r.q_v, qv);
              EXPECT_EQ(r.q_c, qc);
              EXPECT_TRUE(a.gamma_deg >= r.gamma_lo_deg - 1e-9 && a.gamma_deg <= r.gamma_hi_deg + 1e-9);
              for (int later : a.also_matching) EXPECT_GT(later, a.g);
            } else {
              EXPECT_EQ(a.g, 0);
              EXPECT_EQ(to_string(a), "unclassified: " + a.reason);
            }
          }
        }
      }
    }
  }
  EXPECT_GT(classified, total / 5);
  EXPECT_LT(classified, total);
}

TEST(Situation, SideFromOffsetAndGammaFromPositions) {
  EXPECT_EQ(side_from_offset(250), -1);  // to starboard of the track: turn to port
  EXPECT_EQ(side_from_offset(-250), 1);
  EXPECT_EQ(side_from_offset(0.0005), 0);  // within 1 mm: on the track
  EXPECT_EQ(side_from_offset(-0.001), 0);
  // Target due east of own ship heading north: γ = 90; heading east: γ = 0.
  const ShipState own{100, 100, 0, 7};
  const ShipState east{1100, 100, deg(180), 5};
  EXPECT_NEAR(classify_situation(make_situation_input(own, 1, east, 1)).gamma_deg, 90, 1e-9);
  ShipState own_e = own;
  own_e.course_rad = deg(90);
  EXPECT_NEAR(make_situation_input(own_e, 1, east, 1).gamma_rad, 0, 1e-12);
  // Dead astern of a ship heading 45°.
  ShipState own_ne = own;
  own_ne.course_rad = deg(45);
  const ShipState astern{100 - 500, 100 - 500, deg(45), 5};
  EXPECT_NEAR(rad_to_deg(make_situation_input(own_ne, 1, astern, 1).gamma_rad), 180, 1e-9);
  EXPECT_TRUE(std::isnan(make_situation_input(own, 1, ShipState{100, 100, 0, 5}, 1).gamma_rad));
}

TEST(Situation, TargetNearestByCpa) {
  const ShipState own{0, 0, 0, 8};
  EXPECT_EQ(situation_target_index(own, {}), 0u);
  // Target 0 is nearer now but passes 3 km off; target 1 is farther but on a collision course.
  const std::vector<ShipState> t{{3000, 1000, 0, 8}, {0, 9000, deg(180), 6}};
  EXPECT_EQ(situation_target_index(own, t), 1u);
  // A target already past CPA counts with its present range.
  const std::vector<ShipState> u{{0, -1500, deg(180), 6}, {5000, 5000, 0, 8}};
  EXPECT_EQ(situation_target_index(own, u), 0u);
  // Ties: the lower index.
  const std::vector<ShipState> v{{2000, 0, 0, 8}, {-2000, 0, 0, 8}};
  EXPECT_EQ(situation_target_index(own, v), 0u);
}

TEST(Situation, PlanReturnFillsTheSituationOfTheNearestTarget) {
  // Own ship 1 km to port of its northbound track (q_v = +1); the target on own starboard
  // quarter (γ = 135°) on 315° (ΔK = 45°), 500 m to starboard of its own track (q_c = −1): G1.
  const Track own_track{0, 0, 0};
  const ShipState own{-1000, 0, 0, 7.5};
  const ShipState tgt{-1000 + 2000 * std::sin(deg(135)), 2000 * std::cos(deg(135)), deg(315), 6};
  const Track tgt_track{tgt.x_m - 500 * std::cos(deg(315)), tgt.y_m + 500 * std::sin(deg(315)), deg(315)};
  ASSERT_EQ(side_from_offset(cross_track_offset(tgt_track, tgt.x_m, tgt.y_m)), -1);
  PlannerSettings st;
  st.safe_distance_m = 500;
  const Plan p = plan_return(own, own_track, {tgt}, {tgt_track}, st);
  ASSERT_TRUE(p.ok) << p.reason;
  EXPECT_EQ(p.situation, "G1");
  EXPECT_EQ(p.paired_maneuver, "M(+,-)");
  EXPECT_EQ(p.situation_target, 0);
  EXPECT_EQ(p.situation_details.own_type, 1);
  EXPECT_NEAR(p.situation_details.gamma_deg, 135, 1e-9);
  EXPECT_NEAR(p.situation_details.delta_k_deg, 45, 1e-9);
  // The same plan as without classification.
  const Plan q = plan_return(own, own_track, {tgt}, st);
  EXPECT_TRUE(q.situation.empty());
  EXPECT_TRUE(q.paired_maneuver.empty());
  EXPECT_EQ(q.situation_target, -1);
  EXPECT_EQ(p.trajectory_type, q.trajectory_type);
  EXPECT_DOUBLE_EQ(p.t_kk_s, q.t_kk_s);
  EXPECT_DOUBLE_EQ(p.min_distance_m, q.min_distance_m);
  // Unknown target track: unclassified, with the reason.
  const Plan r = plan_return(own, own_track, {tgt}, {std::nullopt}, st);
  EXPECT_FALSE(r.situation_details.classified);
  EXPECT_EQ(r.situation_details.reason, "programmed track of target 0 not given (q_c undefined)");
  EXPECT_EQ(r.situation, "unclassified: programmed track of target 0 not given (q_c undefined)");
  EXPECT_TRUE(r.paired_maneuver.empty());
  // The nearest by CPA is classified: a far target first in the list does not count.
  const ShipState far{60000, 60000, 0, 5};
  const Plan s = plan_return(own, own_track, {far, tgt}, {std::nullopt, tgt_track}, st);
  EXPECT_EQ(s.situation_target, 1);
  EXPECT_EQ(s.situation, "G1");
  // Wrong number of tracks: invalid input.
  const Plan bad = plan_return(own, own_track, {tgt}, {tgt_track, tgt_track}, st);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.outcome, PlanOutcome::kInvalidInput);
  EXPECT_NE(bad.reason.find("target_tracks"), std::string::npos);
  EXPECT_EQ(bad.situation_target, -1);
  // No targets: nothing to classify.
  const Plan none = plan_return(own, own_track, {}, {}, st);
  EXPECT_TRUE(none.ok);
  EXPECT_TRUE(none.situation.empty());
}

}  // namespace
}  // namespace shipauto::planner
