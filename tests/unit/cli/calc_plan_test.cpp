// Tests of `shipauto calc turn | relative | plan` through their functions (services/cli/
// calc_plan.hpp): every row of the shared reference tables, the scenario files in
// tests/data/scenarios, and every chosen plan re-simulated here independently (RK4 on the
// turn ODE and on both ships' positions, 0.05 s steps) from the JSON's rudder schedule.
#include "services/cli/calc_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/document.hpp"
#include "services/cli/plan_figure.hpp"
#include "tests/support/csv_table.hpp"

namespace shipauto::cli {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

const std::string kData = SHIPAUTO_TEST_DATA_DIR;
std::string scenario(const std::string& name) { return kData + "/scenarios/" + name + ".yaml"; }

using test::num;
using test::read_csv;

struct CmdRun {
  int rc;
  std::string out;
  std::string err;
};

CmdRun turn(const TurnArgs& a, bool as_json = true) {
  std::ostringstream out, err;
  const int rc = calc_turn(a, as_json, out, err);
  return {rc, out.str(), err.str()};
}
CmdRun relative(const std::string& own, const std::string& target, bool as_json = true) {
  std::ostringstream out, err;
  const int rc = calc_relative(RelativeArgs{own, target}, as_json, out, err);
  return {rc, out.str(), err.str()};
}
CmdRun plan(const PlanArgs& a, bool as_json = true) {
  std::ostringstream out, err;
  const int rc = calc_plan(a, as_json, out, err);
  return {rc, out.str(), err.str()};
}
CmdRun plan(const std::string& name) { return plan(PlanArgs{scenario(name), "", "", ""}); }

// ---------------------------------------------------------------------------------- turn

TEST(CalcTurn, EveryReferenceRow) {
  const auto rows = read_csv(kData + "/reference/turn.csv");
  ASSERT_GE(rows.size(), 40u);
  for (const auto& r : rows) {
    SCOPED_TRACE(r.at("T1") + "," + r.at("T2") + "," + r.at("k_omega") + "," + r.at("beta_deg") + "," + r.at("dK_deg") +
                 "," + r.at("V"));
    TurnArgs a;
    a.t1_s = num(r.at("T1"));
    a.t2_s = num(r.at("T2"));
    a.k_omega_per_s = num(r.at("k_omega"));
    a.rudder_deg = num(r.at("beta_deg"));
    a.course_change_deg = num(r.at("dK_deg"));
    a.speed_mps = num(r.at("V"));
    const CmdRun run = turn(a);
    ASSERT_EQ(run.rc, 0) << run.err;
    const json j = json::parse(run.out);
    ASSERT_EQ(j.size(), 4u);
    EXPECT_NEAR(j.at("tau1_s").get<double>(), num(r.at("tau1_s")), 1e-6);
    EXPECT_NEAR(j.at("tau2_s").get<double>(), num(r.at("tau2_s")), 1e-6);
    EXPECT_NEAR(j.at("dx_m").get<double>(), num(r.at("dX_m")), 1e-3);
    EXPECT_NEAR(j.at("dy_m").get<double>(), num(r.at("dY_m")), 1e-3);
    // To port: the same times, dX mirrored.
    a.course_change_deg = -a.course_change_deg;
    const json m = json::parse(turn(a).out);
    EXPECT_NEAR(m.at("tau1_s").get<double>(), num(r.at("tau1_s")), 1e-6);
    EXPECT_NEAR(m.at("dx_m").get<double>(), -num(r.at("dX_m")), 1e-3);
    EXPECT_NEAR(m.at("dy_m").get<double>(), num(r.at("dY_m")), 1e-3);
  }
}

TEST(CalcTurn, TextOutputAndBadArguments) {
  TurnArgs ok{20, 2, 0.05, 10, 30, 7.5};
  const CmdRun text = turn(ok, false);
  EXPECT_EQ(text.rc, 0);
  EXPECT_NE(text.out.find("tau1 = 73.7176466"), std::string::npos) << text.out;
  auto bad = [&](TurnArgs a, const std::string& name) {
    const CmdRun r = turn(a);
    EXPECT_EQ(r.rc, 2) << name;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  };
  TurnArgs a = ok;
  a.t1_s = -1;
  bad(a, "--t1");
  a = ok;
  a.t2_s = std::nan("");
  bad(a, "--t2");
  a = ok;
  a.k_omega_per_s = 0;
  bad(a, "--k-omega");
  a = ok;
  a.rudder_deg = 0;
  bad(a, "--rudder-deg");
  a.rudder_deg = 91;
  bad(a, "--rudder-deg");
  a = ok;
  a.course_change_deg = 800;
  bad(a, "--course-change-deg");
  a = ok;
  a.speed_mps = -0.1;
  bad(a, "--speed-mps");
  a = ok;
  a.speed_mps = std::numeric_limits<double>::infinity();
  bad(a, "--speed-mps");
  // Zero course change: an empty turn.
  a = ok;
  a.course_change_deg = 0;
  const CmdRun zero = turn(a);
  ASSERT_EQ(zero.rc, 0) << zero.err;
  EXPECT_EQ(json::parse(zero.out).at("tau1_s").get<double>(), 0.0);
}

// ------------------------------------------------------------------------------ relative

TEST(CalcRelative, EveryReferenceRow) {
  const auto rows = read_csv(kData + "/reference/relative_motion.csv");
  ASSERT_GE(rows.size(), 6u);
  for (const auto& r : rows) {
    // The table's own text for each number, in the order X,Y,V,K.
    const std::string own = r.at("Xv_m") + "," + r.at("Yv_m") + "," + r.at("Vv_mps") + "," + r.at("Kv_deg");
    const std::string tgt = r.at("Xc_m") + "," + r.at("Yc_m") + "," + r.at("Vc_mps") + "," + r.at("Kc_deg");
    SCOPED_TRACE(own + " / " + tgt);
    const CmdRun run = relative(own, tgt);
    ASSERT_EQ(run.rc, 0) << run.err;
    const json j = json::parse(run.out);
    ASSERT_EQ(j.size(), 6u);
    auto get = [&](const char* k) { return j.at(k).is_null() ? std::nan("") : j.at(k).get<double>(); };
    const double tcpa = num(r.at("TCPA_s"));
    if (std::isnan(tcpa)) {
      EXPECT_TRUE(j.at("tcpa_s").is_null());
      EXPECT_TRUE(j.at("relative_course_deg").is_null());
      continue;
    }
    EXPECT_NEAR(get("relative_speed_mps"), num(r.at("Vot_mps")), 1e-9);
    EXPECT_NEAR(get("relative_course_deg"), num(r.at("Kot_deg")), 1e-9);
    EXPECT_NEAR(get("dkot_dkv"), num(r.at("dKot_dKv")), 1e-11);
    EXPECT_NEAR(get("d2kot_dkv_dkc"), num(r.at("d2Kot_dKv_dKc")), 1e-11);
    EXPECT_NEAR(get("dcpa_m"), num(r.at("DCPA_m")), 1e-6);
    EXPECT_NEAR(get("tcpa_s"), tcpa, 1e-6);
    EXPECT_EQ(relative(own, tgt, false).rc, 0);
  }
}

TEST(CalcRelative, EqualVelocitiesGiveNulls) {
  const CmdRun run = relative("0,0,8,45", "1000,-2000,8,45");
  ASSERT_EQ(run.rc, 0);
  const json j = json::parse(run.out);
  EXPECT_EQ(j.at("relative_speed_mps").get<double>(), 0.0);
  for (const char* k : {"relative_course_deg", "dkot_dkv", "d2kot_dkv_dkc", "tcpa_s"}) {
    EXPECT_TRUE(j.at(k).is_null()) << k;
  }
  EXPECT_NEAR(j.at("dcpa_m").get<double>(), std::hypot(1000, 2000), 1e-9);  // the range stays
}

TEST(CalcRelative, BadArgumentsNameTheArgument) {
  auto bad = [](const std::string& own, const std::string& tgt, const std::string& name) {
    const CmdRun r = relative(own, tgt);
    EXPECT_EQ(r.rc, 2) << own << " " << tgt;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  };
  bad("0,0,10", "1,2,3,4", "--own");
  bad("0,0,10,0,5", "1,2,3,4", "--own");
  bad("", "1,2,3,4", "--own");
  bad("0,0,abc,0", "1,2,3,4", "--own");
  bad("0,0,10,0", "1,2,3,", "--target");
  bad("0,0,10,0", "1,2,-3,4", "--target");
  bad("0,0,10,0", "1,2,3,nan", "--target");
  bad("0,0,10,0", "1,2,3,4x", "--target");
  EXPECT_EQ(relative(" 0, 0 ,10,0", "-1e3,2,3,4").rc, 0);  // spaces and exponents are fine
}

// ---------------------------------------------------------------------------------- plan

struct TurnCmd {
  double start, dk, tau1, tau2;
};
TurnCmd turn_cmd(const json& j) {
  return {j.at("start_s").get<double>(), deg(j.at("course_change_deg").get<double>()), j.at("tau1_s").get<double>(),
          j.at("tau2_s").get<double>()};
}

struct Resim {
  double min_distance = std::numeric_limits<double>::infinity();
  double final_offset = 0;
  double final_course = 0;
};

// RK4 simulation of own ship (K, K', K'', x, y) through the plan's rudder schedule and of the
// targets (K, x, y, K' = rate of turn), min distance over [0, horizon].
Resim resimulate(const Scenario& sc, const std::vector<TurnCmd>& turns, double h = 0.05) {
  const planner::TurnParams& p = sc.settings.turn;
  const double aw = p.k_omega_per_s * p.rudder_rad;
  std::vector<std::pair<double, double>> events;
  for (const TurnCmd& c : turns) {
    if (c.dk == 0) continue;
    const double s = c.dk > 0 ? 1.0 : -1.0;
    events.push_back({c.start, s});
    events.push_back({c.start + c.tau1, -s});
    events.push_back({c.start + c.tau1 + c.tau2, 0.0});
  }
  std::vector<double> stops;
  for (auto& e : events) stops.push_back(e.first);
  const double horizon = sc.settings.horizon_s;
  const double t_end = std::max(horizon, turns.back().start + 20.0 * p.t1_s + 400.0);
  stops.push_back(horizon);
  stops.push_back(t_end);
  std::sort(stops.begin(), stops.end());
  struct S5 {
    double k, r, a, x, y;
  };
  const double v = sc.own.speed_mps;
  auto own_d = [&](const S5& s, double u) {
    return S5{s.r, s.a, (aw * u - s.r - (p.t1_s + p.t2_s) * s.a) / (p.t1_s * p.t2_s), v * std::sin(s.k),
              v * std::cos(s.k)};
  };
  auto add = [](const S5& s, const S5& d, double f) {
    return S5{s.k + f * d.k, s.r + f * d.r, s.a + f * d.a, s.x + f * d.x, s.y + f * d.y};
  };
  auto rk4 = [&](const S5& s, auto&& d, double step) {
    const S5 k1 = d(s), k2 = d(add(s, k1, step / 2)), k3 = d(add(s, k2, step / 2)), k4 = d(add(s, k3, step));
    return S5{
        s.k + step / 6 * (k1.k + 2 * k2.k + 2 * k3.k + k4.k), s.r + step / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r),
        s.a + step / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a), s.x + step / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
        s.y + step / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y)};
  };
  S5 o{sc.own.course_rad, 0, 0, sc.own.x_m, sc.own.y_m};
  std::vector<S5> tg;
  for (const auto& t : sc.targets)
    tg.push_back({t.state.course_rad, t.state.rate_of_turn_radps, 0, t.state.x_m, t.state.y_m});
  Resim out;
  auto measure = [&](double t) {
    if (t > horizon + 1e-9) return;
    for (const S5& s : tg) out.min_distance = std::min(out.min_distance, std::hypot(s.x - o.x, s.y - o.y));
  };
  double t = 0, u = 0;
  std::size_t ne = 0, ns = 0;
  measure(0);
  while (t < t_end) {
    while (ne < events.size() && events[ne].first <= t + 1e-12) u = events[ne++].second;
    while (ns < stops.size() && stops[ns] <= t + 1e-12) ++ns;
    double step = std::min(h, t_end - t);
    if (ns < stops.size()) step = std::min(step, stops[ns] - t);
    o = rk4(
        o, [&](const S5& s) { return own_d(s, u); }, step);
    for (std::size_t i = 0; i < tg.size(); ++i) {
      const double vt = sc.targets[i].state.speed_mps;
      tg[i] = rk4(
          tg[i],
          [&](const S5& s) {
            return S5{s.r, 0, 0, vt * std::sin(s.k), vt * std::cos(s.k)};
          },
          step);
    }
    t += step;
    measure(t);
  }
  out.final_offset = planner::cross_track_offset(sc.track, o.x, o.y);
  out.final_course = o.k;
  return out;
}

// Checks every chosen plan must pass; returns the parsed JSON.
json check_chosen_plan(const std::string& name) {
  SCOPED_TRACE(name);
  const CmdRun run = plan(name);
  EXPECT_EQ(run.rc, 0) << run.err;
  const json j = json::parse(run.out);
  const Scenario sc = load_scenario(scenario(name));
  EXPECT_TRUE(j.at("ok").get<bool>());
  EXPECT_TRUE(j.at("admissible").get<bool>());
  const double ld = j.at("safe_distance_m").get<double>();
  EXPECT_DOUBLE_EQ(ld, sc.settings.safe_distance_m);
  const int type = j.at("trajectory_type").get<int>();
  EXPECT_GE(type, 1);
  EXPECT_LE(type, 3);
  const auto& trials = j.at("trials");
  EXPECT_FALSE(trials.empty());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    EXPECT_EQ(trials[i].at("admissible").get<bool>(), i + 1 == trials.size());
    for (const char* k : {"trajectory_type", "hold_s", "min_distance_m", "admissible", "note"}) {
      EXPECT_TRUE(trials[i].contains(k)) << k;
    }
  }
  EXPECT_EQ(trials.back().at("trajectory_type").get<int>(), type);
  const double t_bn = j.at("t_bn_s").get<double>(), t_bk = j.at("t_bk_s").get<double>(),
               t_kn = j.at("t_kn_s").get<double>(), t_kk = j.at("t_kk_s").get<double>();
  EXPECT_LE(t_bn, t_bk);
  EXPECT_LE(t_bk, t_kn);
  EXPECT_LT(t_kn, t_kk);
  EXPECT_LE(t_kk, sc.settings.horizon_s);
  const double k_b = j.at("return_course_deg").get<double>();
  EXPECT_GE(k_b, 0.0);
  EXPECT_LT(k_b, 360.0);
  for (const char* k : {"situation", "paired_maneuver", "iterations", "min_distance_m"})
    EXPECT_TRUE(j.contains(k)) << k;
  const std::vector<TurnCmd> turns{turn_cmd(j.at("first_turn")), turn_cmd(j.at("final_turn"))};
  EXPECT_DOUBLE_EQ(turns[0].start, t_bn);
  EXPECT_DOUBLE_EQ(turns[1].start, t_kn);
  const Resim r = resimulate(sc, turns);
  if (!sc.targets.empty()) {
    const double min_l = j.at("min_distance_m").get<double>();
    EXPECT_GE(min_l, ld);
    EXPECT_GE(r.min_distance, ld - 0.1);  // the independent simulation keeps min L ≥ L_d
    EXPECT_NEAR(r.min_distance, min_l, 0.1);
  }
  EXPECT_NEAR(r.final_offset, 0.0, 0.05);  // ends on the programmed track ...
  const double dk = std::remainder(r.final_course - sc.track.course_rad, 2 * kPi);
  EXPECT_NEAR(dk, 0.0, 1e-7);  // ... on its course
  return j;
}

TEST(CalcPlan, FarTargetGivesType1) {
  const json j = check_chosen_plan("far_target_type1");
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 1);
  EXPECT_EQ(j.at("trials").size(), 1u);
  EXPECT_EQ(j.at("iterations").get<int>(), 0);
  EXPECT_NEAR(j.at("return_course_deg").get<double>(), 330.0, 1e-9);
}

TEST(CalcPlan, Type1And2PassTooCloseSoType3IsChosenWithIterations) {
  const json j = check_chosen_plan("type3_head_on");
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 3);
  const int n = j.at("iterations").get<int>();
  EXPECT_GT(n, 1);
  const auto& trials = j.at("trials");
  ASSERT_EQ(trials.size(), 2u + n);
  const double ld = j.at("safe_distance_m").get<double>();
  EXPECT_EQ(trials[0].at("trajectory_type").get<int>(), 1);
  EXPECT_EQ(trials[1].at("trajectory_type").get<int>(), 2);
  EXPECT_LT(trials[0].at("min_distance_m").get<double>(), ld);
  EXPECT_LT(trials[1].at("min_distance_m").get<double>(), ld);
  for (int i = 2; i < static_cast<int>(trials.size()); ++i) {
    EXPECT_EQ(trials[i].at("trajectory_type").get<int>(), 3);
    EXPECT_DOUBLE_EQ(trials[i].at("hold_s").get<double>(), 60.0 * (i - 1));
    if (i > 2) {
      EXPECT_GT(trials[i].at("min_distance_m").get<double>(), trials[i - 1].at("min_distance_m").get<double>() - 1e-6);
    }
  }
  EXPECT_DOUBLE_EQ(j.at("t_bn_s").get<double>(), 60.0 * n);
  // The head-on target is ahead (γ ≈ 343°): Table 1 has no row for it.
  EXPECT_EQ(j.at("situation").get<std::string>().rfind("unclassified: ", 0), 0u);
  EXPECT_EQ(j.at("paired_maneuver").get<std::string>(), "");
  EXPECT_EQ(j.at("situation_target").get<std::string>(), "T1");
}

TEST(CalcPlan, HeadOnGivesType2) {
  const json j = check_chosen_plan("head_on_type2");
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 2);
  EXPECT_EQ(j.at("trials").size(), 2u);
}

TEST(CalcPlan, CrossingFromStarboardAndPort) {
  const json s = check_chosen_plan("crossing_starboard");
  EXPECT_NEAR(s.at("return_course_deg").get<double>(), 330.0, 1e-9);
  const json p = check_chosen_plan("crossing_port");
  EXPECT_NEAR(p.at("return_course_deg").get<double>(), 30.0, 1e-9);
  const json b = check_chosen_plan("crossing_type1_blocked");
  EXPECT_GT(b.at("trajectory_type").get<int>(), 1);
  EXPECT_FALSE(b.at("trials")[0].at("admissible").get<bool>());
}

TEST(CalcPlan, OvertakingAndBeingOvertaken) {
  EXPECT_EQ(check_chosen_plan("overtaking").at("trajectory_type").get<int>(), 1);
  const json j = check_chosen_plan("being_overtaken");
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 2);
  EXPECT_FALSE(j.at("trials")[0].at("admissible").get<bool>());
}

TEST(CalcPlan, SeveralTargetsMinimumIsOverAllOfThem) {
  const json j = check_chosen_plan("several_targets");
  const Scenario sc = load_scenario(scenario("several_targets"));
  ASSERT_EQ(sc.targets.size(), 3u);
  EXPECT_NEAR(sc.targets[2].state.rate_of_turn_radps, deg(0.3), 1e-15);
  const std::vector<TurnCmd> turns{turn_cmd(j.at("first_turn")), turn_cmd(j.at("final_turn"))};
  double min_each = std::numeric_limits<double>::infinity();
  for (const auto& t : sc.targets) {
    Scenario one = sc;
    one.targets = {t};
    min_each = std::min(min_each, resimulate(one, turns).min_distance);
  }
  EXPECT_NEAR(j.at("min_distance_m").get<double>(), min_each, 0.1);
}

TEST(CalcPlan, SituationOfAPassedTargetIsG1) {
  const json j = check_chosen_plan("passed_g1");
  EXPECT_EQ(j.at("situation").get<std::string>(), "G1");
  EXPECT_EQ(j.at("paired_maneuver").get<std::string>(), "M(+,-)");
  const json& d = j.at("situation_details");
  EXPECT_EQ(d.at("q_v").get<int>(), 1);
  EXPECT_EQ(d.at("q_c").get<int>(), -1);
  EXPECT_NEAR(d.at("gamma_deg").get<double>(), 135.0, 1e-9);
  EXPECT_NEAR(d.at("delta_k_deg").get<double>(), 45.0, 1e-9);
  EXPECT_EQ(d.at("own_trajectory_type").get<int>(), 1);
  EXPECT_EQ(d.at("target_trajectory_type").get<int>(), 1);
}

TEST(CalcPlan, NoAdmissibleReturnExits1WithTheTrials) {
  const CmdRun run = plan("no_admissible");
  EXPECT_EQ(run.rc, 1);
  EXPECT_NE(run.err.find("no admissible return"), std::string::npos);
  const json j = json::parse(run.out);
  EXPECT_FALSE(j.at("ok").get<bool>());
  EXPECT_FALSE(j.at("admissible").get<bool>());
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 0);
  EXPECT_TRUE(j.at("t_kk_s").is_null());
  EXPECT_GT(j.at("trials").size(), 2u);
  for (const auto& t : j.at("trials")) EXPECT_FALSE(t.at("admissible").get<bool>());
  EXPECT_LT(j.at("min_distance_m").get<double>(), j.at("safe_distance_m").get<double>());
}

TEST(CalcPlan, AlreadyOnTrackIsNothingToDo) {
  const CmdRun run = plan("on_track");
  EXPECT_EQ(run.rc, 0);
  const json j = json::parse(run.out);
  EXPECT_FALSE(j.at("ok").get<bool>());
  EXPECT_EQ(j.at("reason").get<std::string>(), "own ship is already on the programmed track and course");
  EXPECT_EQ(j.at("trajectory_type").get<int>(), 0);
  EXPECT_TRUE(j.at("min_distance_m").is_null());  // no targets
}

TEST(CalcPlan, BadScenarioListsEveryProblemAndExits2) {
  const CmdRun run = plan("bad_several_errors");
  EXPECT_EQ(run.rc, 2);
  EXPECT_TRUE(run.out.empty());
  EXPECT_NE(run.err.find("8 configuration problem(s)"), std::string::npos) << run.err;
  for (const char* s : {"bad_several_errors.yaml:2:25: own_ship.y_m", "own_ship.speed_mps",
                        "programmed_track.y_m: required number missing", "targets[0].colour: unknown key",
                        "targets[1].id: duplicate target id 'T1'", "targets[1].speed_mps", "planner.time_step_s",
                        "turn_model.t2_s: must differ"}) {
    EXPECT_NE(run.err.find(s), std::string::npos) << s;
  }
  const CmdRun missing = plan("does_not_exist");
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("file not found"), std::string::npos);
}

TEST(CalcPlan, TraceHasBothShipsTracksAndKeepsTheSafeDistance) {
  const std::string path = testing::TempDir() + "/calc_plan_trace.csv";
  const CmdRun run = plan(PlanArgs{scenario("type3_head_on"), path, "", ""});
  ASSERT_EQ(run.rc, 0) << run.err;
  const json j = json::parse(run.out);
  const auto rows = read_csv(path);
  ASSERT_EQ(rows.size(), 1801u);
  for (const char* k : {"t_s", "own_x_m", "own_y_m", "own_course_deg", "cross_track_m", "min_target_distance_m",
                        "T1_x_m", "T1_y_m", "T1_course_deg"}) {
    EXPECT_EQ(rows[0].count(k), 1u) << k;
  }
  EXPECT_DOUBLE_EQ(num(rows[0].at("own_x_m")), 2500.0);
  EXPECT_DOUBLE_EQ(num(rows[0].at("T1_y_m")), 8000.0);
  double min_d = std::numeric_limits<double>::infinity();
  for (const auto& r : rows) {
    min_d = std::min(min_d, num(r.at("min_target_distance_m")));
    // The target runs straight south at 7.5 m/s.
    EXPECT_NEAR(num(r.at("T1_y_m")), 8000.0 - 7.5 * num(r.at("t_s")), 1e-6);
  }
  EXPECT_GE(min_d, j.at("safe_distance_m").get<double>());
  EXPECT_NEAR(min_d, j.at("min_distance_m").get<double>(), 1.0);
  EXPECT_NEAR(num(rows.back().at("cross_track_m")), 0.0, 1e-2);
  std::remove(path.c_str());
}

TEST(CalcPlan, TextOutput) {
  const CmdRun run = plan(PlanArgs{scenario("type3_head_on"), "", "", ""}, false);
  ASSERT_EQ(run.rc, 0);
  EXPECT_NE(run.out.find("plan: type 3"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("type 1 hold 0 s"), std::string::npos);
}

TEST(CalcPlan, FigureIsWritten) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot not installed";
  const std::string dir = testing::TempDir() + "/calc_plan_figure";
  std::filesystem::remove_all(dir);
  const auto r = write_plan_figure_from_file(dir, scenario("type3_head_on"), "plan_type3");
  ASSERT_TRUE(r.ok()) << r.error();
  for (const std::string& f : {r.value().csv, r.value().script, r.value().png}) {
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  }
  std::ifstream png(r.value().png, std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream gp(r.value().script);
  const std::string script((std::istreambuf_iterator<char>(gp)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("x, m east"), std::string::npos);
  EXPECT_NE(script.find("y, m north"), std::string::npos);
  EXPECT_NE(script.find("type 3 return"), std::string::npos);
  // Through calc plan --figure, with the default stem (the scenario file's).
  const CmdRun run = plan(PlanArgs{scenario("far_target_type1"), "", dir, ""});
  EXPECT_EQ(run.rc, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/far_target_type1.png"));
  // No plan, nothing to draw.
  EXPECT_FALSE(write_plan_figure_from_file(dir, scenario("no_admissible"), "x").ok());
  std::filesystem::remove_all(dir);
}

// ------------------------------------------------------------------------- registration

int run_cli(std::vector<std::string> args, std::string* out = nullptr) {
  CLI::App app{"test"};
  auto* calc = app.add_subcommand("calc");
  Action action;
  add_calc_turn_command(*calc, action);
  add_calc_relative_command(*calc, action);
  add_calc_plan_command(*calc, action);
  std::vector<const char*> argv{"shipauto"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError&) {
    return 2;
  }
  if (!action) return 2;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc = action();
  const std::string o = testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  if (out) *out = o;
  return rc;
}

TEST(CalcCommands, RegisteredOnTheCalcParent) {
  std::string out;
  EXPECT_EQ(run_cli({"calc", "turn", "--t1", "20", "--t2", "2", "--k-omega", "0.05", "--rudder-deg", "10",
                     "--course-change-deg", "-30", "--speed-mps", "7.5", "--json"},
                    &out),
            0);
  EXPECT_NEAR(json::parse(out).at("dx_m").get<double>(), -155.0903842503, 1e-3);
  EXPECT_EQ(run_cli({"calc", "turn", "--t1", "abc", "--t2", "2", "--k-omega", "0.05", "--rudder-deg", "10",
                     "--course-change-deg", "30", "--speed-mps", "7.5"}),
            2);
  EXPECT_EQ(run_cli({"calc", "turn", "--t1", "20"}), 2);  // required options missing
  EXPECT_EQ(run_cli({"calc", "relative", "--own", "0,0,10,0", "--target", "5000,5000,8,270", "--json"}, &out), 0);
  EXPECT_NEAR(json::parse(out).at("tcpa_s").get<double>(), 548.7804878049, 1e-6);
  EXPECT_EQ(run_cli({"calc", "relative", "--own", "0,0,10", "--target", "5000,5000,8,270"}), 2);
  EXPECT_EQ(run_cli({"calc", "plan", "--scenario", scenario("far_target_type1"), "--json"}, &out), 0);
  EXPECT_EQ(json::parse(out).at("trajectory_type").get<int>(), 1);
  EXPECT_EQ(run_cli({"calc", "plan", "--scenario", scenario("no_admissible")}), 1);
  EXPECT_EQ(run_cli({"calc", "plan", "--scenario", scenario("bad_several_errors")}), 2);
}

}  // namespace
}  // namespace shipauto::cli
