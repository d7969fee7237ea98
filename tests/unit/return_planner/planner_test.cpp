// Unit tests of the collision-return planner (seed 001 operational method; docs/MODELS.md
// section 2). Every chosen plan is re-simulated here independently (RK4 on the turn ODE and
// on the positions of own ship and targets, 0.05 s steps).
#include "services/return_planner/core/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "common/core/angles.hpp"
#include "services/return_planner/core/exposure.hpp"
#include "services/return_planner/core/own_ship_sim.hpp"
#include "services/return_planner/core/root_finder.hpp"
#include "services/return_planner/core/rudder_schedule.hpp"

namespace shipauto::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

struct Resim {
  double min_distance = std::numeric_limits<double>::infinity();
  double final_offset = 0;  // after everything has settled
  double final_course = 0;  // settled heading (unwrapped)
  double heading_at_tbk = 0;
  double heading_at_tkk = 0;
  double offset_at_tkk = 0;
};

// Independent simulation of a plan: own ship (K, K', K'', x, y) by RK4 through the rudder
// schedule of plan.first_turn / plan.final_turn; targets (K, x, y) by RK4 with K' = rate
// of turn; distances at every step over [0, horizon].
Resim resimulate(const ShipState& own, const Track& track, const std::vector<ShipState>& targets,
                 const PlannerSettings& st, const Plan& plan, double h = 0.05) {
  const TurnParams& p = st.turn;
  const double aw = p.k_omega_per_s * p.rudder_rad;
  std::vector<std::pair<double, double>> events;  // (time, rudder u)
  for (const TurnCommand& c : {plan.first_turn, plan.final_turn}) {
    if (c.dk_rad == 0) continue;
    const double s = c.dk_rad > 0 ? 1.0 : -1.0;
    events.push_back({c.start_s, s});
    events.push_back({c.start_s + c.tau1_s, -s});
    events.push_back({c.start_s + c.tau1_s + c.tau2_s, 0.0});
  }
  std::vector<double> stops;  // times to land on exactly
  for (auto& e : events) stops.push_back(e.first);
  stops.push_back(plan.t_bk_s);
  stops.push_back(plan.t_kk_s);
  const double t_end = std::max(st.horizon_s, plan.final_turn.start_s + 20.0 * p.t1_s + 400.0);
  stops.push_back(st.horizon_s);
  stops.push_back(t_end);
  std::sort(stops.begin(), stops.end());

  struct S5 {
    double k, r, a, x, y;
  };
  auto own_d = [&](const S5& s, double u) {
    return S5{s.r, s.a, (aw * u - s.r - (p.t1_s + p.t2_s) * s.a) / (p.t1_s * p.t2_s), own.speed_mps * std::sin(s.k),
              own.speed_mps * std::cos(s.k)};
  };
  auto add = [](const S5& s, const S5& d, double f) {
    return S5{s.k + f * d.k, s.r + f * d.r, s.a + f * d.a, s.x + f * d.x, s.y + f * d.y};
  };
  S5 o{own.course_rad, 0, 0, own.x_m, own.y_m};
  std::vector<S5> tg;  // k, r(=rot), unused, x, y
  for (const ShipState& t : targets) tg.push_back({t.course_rad, t.rate_of_turn_radps, 0, t.x_m, t.y_m});
  auto tgt_d = [](const S5& s, double v) { return S5{s.r, 0, 0, v * std::sin(s.k), v * std::cos(s.k)}; };

  Resim out;
  auto measure = [&](double t) {
    if (t > st.horizon_s + 1e-9) return;
    for (const S5& s : tg) out.min_distance = std::min(out.min_distance, std::hypot(s.x - o.x, s.y - o.y));
  };
  double t = 0;
  double u = 0;
  std::size_t next_event = 0;
  std::size_t next_stop = 0;
  measure(0);
  while (t < t_end) {
    while (next_event < events.size() && events[next_event].first <= t + 1e-12) u = events[next_event++].second;
    while (next_stop < stops.size() && stops[next_stop] <= t + 1e-12) ++next_stop;
    double step = std::min(h, t_end - t);
    if (next_stop < stops.size()) step = std::min(step, stops[next_stop] - t);
    const S5 k1 = own_d(o, u), k2 = own_d(add(o, k1, step / 2), u), k3 = own_d(add(o, k2, step / 2), u),
             k4 = own_d(add(o, k3, step), u);
    o = S5{o.k + step / 6 * (k1.k + 2 * k2.k + 2 * k3.k + k4.k), o.r + step / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r),
           o.a + step / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a), o.x + step / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
           o.y + step / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y)};
    for (std::size_t i = 0; i < tg.size(); ++i) {
      const double v = targets[i].speed_mps;
      S5& s = tg[i];
      const S5 a1 = tgt_d(s, v), a2 = tgt_d(add(s, a1, step / 2), v), a3 = tgt_d(add(s, a2, step / 2), v),
               a4 = tgt_d(add(s, a3, step), v);
      s.k += step / 6 * (a1.k + 2 * a2.k + 2 * a3.k + a4.k);
      s.x += step / 6 * (a1.x + 2 * a2.x + 2 * a3.x + a4.x);
      s.y += step / 6 * (a1.y + 2 * a2.y + 2 * a3.y + a4.y);
    }
    t += step;
    if (std::fabs(t - plan.t_bk_s) < 1e-9) out.heading_at_tbk = o.k;
    if (std::fabs(t - plan.t_kk_s) < 1e-9) {
      out.heading_at_tkk = o.k;
      out.offset_at_tkk = cross_track_offset(track, o.x, o.y);
    }
    measure(t);
  }
  out.final_offset = cross_track_offset(track, o.x, o.y);
  out.final_course = o.k;
  return out;
}

// Checks every chosen plan must pass.
void check_plan(const ShipState& own, const Track& track, const std::vector<ShipState>& targets,
                const PlannerSettings& st, const Plan& plan) {
  ASSERT_TRUE(plan.ok) << plan.reason;
  EXPECT_EQ(plan.outcome, PlanOutcome::kPlanned);
  EXPECT_TRUE(plan.reason.empty());
  EXPECT_TRUE(plan.admissible);
  EXPECT_GE(plan.min_distance_m, st.safe_distance_m);
  EXPECT_DOUBLE_EQ(plan.safe_distance_m, st.safe_distance_m);
  EXPECT_TRUE(plan.situation.empty());
  EXPECT_TRUE(plan.paired_maneuver.empty());
  ASSERT_FALSE(plan.trials.empty());
  EXPECT_TRUE(plan.trials.back().admissible);
  EXPECT_EQ(plan.trials.back().trajectory_type, plan.trajectory_type);
  for (std::size_t i = 0; i + 1 < plan.trials.size(); ++i) EXPECT_FALSE(plan.trials[i].admissible);
  // q = −sign(offset), K_b = K0 + q·α.
  EXPECT_NEAR(plan.cross_track_m, cross_track_offset(track, own.x_m, own.y_m), 1e-9);
  EXPECT_NEAR(wrap_pi(plan.return_course_rad - (track.course_rad + plan.turn_side * st.intercept_angle_rad)), 0.0,
              1e-12);
  // Times in order.
  EXPECT_LE(plan.t_bn_s, plan.t_bk_s);
  EXPECT_LE(plan.t_bk_s, plan.t_kn_s);
  EXPECT_LT(plan.t_kn_s, plan.t_kk_s);
  EXPECT_LE(plan.t_kk_s, st.horizon_s);
  EXPECT_DOUBLE_EQ(plan.first_turn.start_s, plan.t_bn_s);
  EXPECT_DOUBLE_EQ(plan.final_turn.start_s, plan.t_kn_s);
  EXPECT_GE(plan.t_kn_s, plan.t_bn_s + plan.first_turn.tau1_s + plan.first_turn.tau2_s);
  EXPECT_NEAR(std::fabs(plan.final_turn.dk_rad), st.intercept_angle_rad, 1e-12);
  if (plan.trajectory_type == 2) {
    EXPECT_GT(std::fabs(plan.first_turn.dk_rad), kPi);
  } else {
    EXPECT_LE(std::fabs(plan.first_turn.dk_rad), kPi);
  }
  if (plan.trajectory_type == 3) {
    EXPECT_GE(plan.iterations, 1);
    EXPECT_NEAR(plan.t_bn_s, plan.iterations * st.type3_step_s, 1e-9);
  } else {
    EXPECT_EQ(plan.iterations, 0);
    EXPECT_EQ(plan.t_bn_s, 0.0);
  }
  EXPECT_LT(std::fabs(plan.final_cross_track_m), 1e-2);

  const Resim r = resimulate(own, track, targets, st, plan);
  if (!targets.empty()) {
    EXPECT_GE(r.min_distance, st.safe_distance_m - 0.1);
    EXPECT_NEAR(r.min_distance, plan.min_distance_m, 0.1);
  }
  const double kb_unwrapped = own.course_rad + plan.first_turn.dk_rad;
  EXPECT_NEAR(r.heading_at_tbk, kb_unwrapped, 1e-6);
  EXPECT_NEAR(r.heading_at_tkk, kb_unwrapped + plan.final_turn.dk_rad, 1e-6);
  EXPECT_NEAR(wrap_pi(r.final_course - track.course_rad), 0.0, 1e-7);
  EXPECT_NEAR(r.final_offset, 0.0, 0.05);
  // At t_kk the heading first reaches K0; the overshoot after it keeps the ship close.
  EXPECT_LT(std::fabs(r.offset_at_tkk), 50.0);
}

const Track kTrackNorth{0, 0, 0};

TEST(Planner, FarTargetGivesType1) {
  const ShipState own{2000, 0, deg(20), 7.5};
  const std::vector<ShipState> targets{{50000, 50000, deg(200), 6}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_EQ(plan.trajectory_type, 1);
  EXPECT_EQ(plan.trials.size(), 1u);
  EXPECT_EQ(plan.turn_side, -1);  // starboard of the track → turn to port
  EXPECT_NEAR(plan.return_course_rad, deg(330), 1e-12);
  EXPECT_LT(plan.first_turn.dk_rad, 0.0);
  EXPECT_GT(plan.final_turn.dk_rad, 0.0);
}

TEST(Planner, NoTargetsGivesType1WithInfiniteDistance) {
  const ShipState own{-1500, 300, deg(-15), 6};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, {}, st);
  check_plan(own, kTrackNorth, {}, st, plan);
  EXPECT_EQ(plan.trajectory_type, 1);
  EXPECT_EQ(plan.turn_side, 1);
  EXPECT_TRUE(std::isinf(plan.min_distance_m));
}

TEST(Planner, PortOffsetMirrorsStarboard) {
  const PlannerSettings st;
  const Plan a = plan_return({2000, 0, deg(20), 7.5}, kTrackNorth, {}, st);
  const Plan b = plan_return({-2000, 0, deg(-20), 7.5}, kTrackNorth, {}, st);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(b.turn_side, 1);
  EXPECT_NEAR(b.return_course_rad, deg(30), 1e-12);
  EXPECT_NEAR(a.t_bk_s, b.t_bk_s, 1e-9);
  EXPECT_NEAR(a.t_kn_s, b.t_kn_s, 1e-6);
  EXPECT_NEAR(a.t_kk_s, b.t_kk_s, 1e-6);
  EXPECT_NEAR(a.first_turn.dk_rad, -b.first_turn.dk_rad, 1e-12);
}

TEST(Planner, HeadOnOnTrackGivesType2WhenType1PassesTooClose) {
  const ShipState own{3600, 0, 0, 7.5};
  const std::vector<ShipState> targets{{0, 8000, deg(180), 7.5}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_EQ(plan.trajectory_type, 2);
  ASSERT_EQ(plan.trials.size(), 2u);
  EXPECT_LT(plan.trials[0].min_distance_m, st.safe_distance_m);
}

TEST(Planner, HeadOnOnTrackForcesType3WithIterations) {
  const ShipState own{2500, 0, 0, 7.5};
  const std::vector<ShipState> targets{{0, 8000, deg(180), 7.5}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_EQ(plan.trajectory_type, 3);
  EXPECT_GT(plan.iterations, 1);
  ASSERT_EQ(plan.trials.size(), 2u + plan.iterations);
  EXPECT_EQ(plan.trials[0].trajectory_type, 1);
  EXPECT_EQ(plan.trials[1].trajectory_type, 2);
  EXPECT_LT(plan.trials[0].min_distance_m, st.safe_distance_m);
  EXPECT_LT(plan.trials[1].min_distance_m, st.safe_distance_m);
  // Lengthening the evasion leg opens the distance (seed 001).
  for (int i = 3; i < static_cast<int>(plan.trials.size()); ++i) {
    EXPECT_GT(plan.trials[i].min_distance_m, plan.trials[i - 1].min_distance_m - 1e-6);
  }
}

// The planner skips a target that cannot come within the minimum found so far (|r(0)| minus
// both speeds times the horizon): the result must be exactly that of the target alone, for
// every trial, whatever the order of the targets; and a near target is never skipped.
TEST(Planner, TargetsRuledOutBySpeedBoundDoNotChangeAnyTrial) {
  const ShipState own{2500, 0, 0, 7.5};
  const ShipState head_on{0, 8000, deg(180), 7.5};
  const PlannerSettings st;
  const Plan alone = plan_return(own, kTrackNorth, {head_on}, st);
  std::vector<ShipState> many;
  for (int i = 0; i < 20; ++i) {
    const double b = deg(18.0 * i + 3.0);
    many.push_back({90000 * std::sin(b), 90000 * std::cos(b), deg(37.0 * i), 4.0 + i % 5, i % 3 ? 0.0 : deg(0.1)});
  }
  many.insert(many.begin() + 7, head_on);
  const Plan mixed = plan_return(own, kTrackNorth, many, st);
  ASSERT_EQ(alone.trials.size(), mixed.trials.size());
  for (std::size_t i = 0; i < alone.trials.size(); ++i) {
    EXPECT_EQ(alone.trials[i].min_distance_m, mixed.trials[i].min_distance_m) << i;
  }
  EXPECT_EQ(alone.min_distance_time_s, mixed.min_distance_time_s);
  EXPECT_EQ(alone.t_kk_s, mixed.t_kk_s);
  // A second head-on target slightly further out is not ruled out and shortens nothing it
  // should not: min L is the smaller of the two targets' own results.
  const ShipState second{150, 9000, deg(180), 7.5};
  const Plan two = plan_return(own, kTrackNorth, {second, head_on}, st);
  for (std::size_t i = 0; i < std::min(two.trials.size(), alone.trials.size()); ++i) {
    if (two.trials[i].trajectory_type != alone.trials[i].trajectory_type ||
        two.trials[i].hold_s != alone.trials[i].hold_s)
      break;
    EXPECT_LE(two.trials[i].min_distance_m, alone.trials[i].min_distance_m) << i;
  }
  check_plan(own, kTrackNorth, {second, head_on}, st, two);
}

TEST(Planner, NoAdmissibleReturnWithinTheHorizon) {
  // 1000 m off the track: even holding the course the head-on target passes inside L_d.
  const ShipState own{1000, 0, 0, 7.5};
  const std::vector<ShipState> targets{{0, 8000, deg(180), 7.5}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  EXPECT_FALSE(plan.ok);
  EXPECT_EQ(plan.outcome, PlanOutcome::kNoAdmissibleReturn);
  EXPECT_EQ(plan.reason, "no admissible return within the horizon");
  EXPECT_EQ(plan.reason, to_string(plan.outcome));
  EXPECT_FALSE(plan.admissible);
  EXPECT_LT(plan.min_distance_m, st.safe_distance_m);
  EXPECT_GT(plan.trials.size(), 2u);
  EXPECT_LE(plan.trials.size(), 2u + st.max_type3_iterations);
  for (const TypeTrial& t : plan.trials) EXPECT_FALSE(t.admissible);
  EXPECT_TRUE(trace_plan(own, kTrackNorth, targets, st, plan).empty());
}

TEST(Planner, CrossingFromStarboard) {
  const ShipState own{2000, 0, deg(10), 7.5};
  const std::vector<ShipState> targets{{9000, 5000, deg(270), 6}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
}

TEST(Planner, CrossingFromPort) {
  const ShipState own{-2000, 0, deg(-10), 7.5};
  const std::vector<ShipState> targets{{-8000, 3500, deg(90), 6}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
}

TEST(Planner, CrossingTargetThatType1WouldMeet) {
  // A target crossing the track from port where type 1 would bring own ship.
  const ShipState own{2000, 0, deg(0), 7.5};
  const std::vector<ShipState> targets{{-4000, 4400, deg(90), 6}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_FALSE(plan.trials[0].admissible);
  EXPECT_GT(plan.trajectory_type, 1);
}

TEST(Planner, OvertakingASlowerTargetOnAParallelLine) {
  const ShipState own{2000, 0, 0, 7.5};
  const std::vector<ShipState> targets{{-2500, 1000, 0, 4}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_EQ(plan.trajectory_type, 1);
}

TEST(Planner, BeingOvertakenAlongTheTrack) {
  // A faster target coming up the track from astern: returning at once puts own ship in
  // its way; the round turn of type 2 delays the return enough for it to pass first.
  const ShipState own{2000, 0, 0, 6};
  const std::vector<ShipState> targets{{0, -3000, 0, 12}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_FALSE(plan.trials[0].admissible);
  EXPECT_EQ(plan.trajectory_type, 2);
}

TEST(Planner, SeveralTargetsIncludingATurningOne) {
  const ShipState own{2500, -500, deg(15), 7.5};
  const std::vector<ShipState> targets{
      {12000, 6000, deg(260), 6}, {0, -6000, 0, 5}, {-9000, 2000, deg(30), 4, deg(0.3)}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  // min L is over all targets: the minimum of the per-target minima of the same manoeuvre.
  double min_each = std::numeric_limits<double>::infinity();
  for (const ShipState& t : targets) {
    min_each = std::min(min_each, resimulate(own, kTrackNorth, {t}, st, plan).min_distance);
  }
  EXPECT_NEAR(plan.min_distance_m, min_each, 0.1);
}

TEST(Planner, TurningTargetThatCirclesNearTheTrack) {
  const ShipState own{3000, 0, deg(5), 7.5};
  // Circles with radius 5/0.005 ≈ 1 km around (~-1000, 6000).
  const std::vector<ShipState> targets{{0, 6000, deg(180), 5, 0.005}};
  PlannerSettings st;
  st.safe_distance_m = 1000;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  check_plan(own, kTrackNorth, targets, st, plan);
  EXPECT_EQ(plan.trajectory_type, 3);
}

TEST(Planner, SkewedTrackAndSteepApproach) {
  // Track on 75° through (1000, −500); own ship 4 m to starboard, heading steeply across
  // it: type 1/2 returns cross the track inside the first turn, the planner must still end
  // on the track on K0.
  const Track track{1000, -500, deg(75)};
  const double d = 4.0;
  const ShipState own{1000 + d * std::cos(deg(75)), -500 - d * std::sin(deg(75)), deg(75 - 80), 7.5};
  const PlannerSettings st;
  const Plan plan = plan_return(own, track, {}, st);
  check_plan(own, track, {}, st, plan);
  EXPECT_EQ(plan.trajectory_type, 3);
  EXPECT_NE(plan.trials[0].note.find("too close"), std::string::npos);
  EXPECT_TRUE(std::isnan(plan.trials[0].min_distance_m));
  EXPECT_EQ(plan.turn_side, 1);  // after holding, the ship has crossed to port of the track
}

TEST(Planner, OnTrackButOffCourse) {
  const ShipState own{0, 100, deg(40), 7.5};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, {}, st);
  check_plan(own, kTrackNorth, {}, st, plan);
  EXPECT_EQ(plan.turn_side, -1);  // drifting to starboard → the track is to port
}

TEST(Planner, AlreadyOnTrackAndCourse) {
  const Plan plan = plan_return({0, 100, 0, 7.5}, kTrackNorth, {}, PlannerSettings{});
  EXPECT_FALSE(plan.ok);
  EXPECT_EQ(plan.outcome, PlanOutcome::kAlreadyOnTrack);
  EXPECT_EQ(plan.reason, "own ship is already on the programmed track and course");
  EXPECT_EQ(plan.reason, to_string(plan.outcome));
  EXPECT_TRUE(plan.trials.empty());
}

TEST(Planner, InvalidInputsGiveReasons) {
  const double nan = std::nan("");
  const ShipState own{2000, 0, 0, 7.5};
  const std::vector<ShipState> tg{{0, 8000, deg(180), 7.5}};
  const PlannerSettings ok;
  auto expect_bad = [&](const ShipState& o, const Track& tr, const std::vector<ShipState>& t,
                        const PlannerSettings& s) {
    const Plan p = plan_return(o, tr, t, s);
    EXPECT_FALSE(p.ok);
    EXPECT_EQ(p.outcome, PlanOutcome::kInvalidInput);
    EXPECT_FALSE(p.reason.empty());
    EXPECT_TRUE(p.trials.empty());
  };
  expect_bad({2000, 0, 0, 0}, kTrackNorth, tg, ok);  // zero own speed
  expect_bad({2000, 0, 0, -3}, kTrackNorth, tg, ok);
  expect_bad({nan, 0, 0, 7.5}, kTrackNorth, tg, ok);
  expect_bad({2000, 0, nan, 7.5}, kTrackNorth, tg, ok);
  expect_bad(own, Track{0, nan, 0}, tg, ok);
  expect_bad(own, kTrackNorth, {{0, 8000, nan, 7.5}}, ok);
  expect_bad(own, kTrackNorth, {{0, 8000, 0, -1}}, ok);
  expect_bad(own, kTrackNorth, {{0, 8000, 0, 5, nan}}, ok);
  PlannerSettings s = ok;
  s.dt_s = 0;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.horizon_s = nan;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.intercept_angle_rad = 0;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.intercept_angle_rad = deg(100);
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.safe_distance_m = -1;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.turn.t1_s = 0;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.turn.rudder_rad = nan;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.max_type3_iterations = -1;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.type3_step_s = 0;
  expect_bad(own, kTrackNorth, tg, s);
  s = ok;
  s.dt_s = 1e-6;  // 1.8e9 steps
  expect_bad(own, kTrackNorth, tg, s);
  EXPECT_TRUE(validate_settings(ok).empty());
}

TEST(Planner, TraceFollowsThePlan) {
  const ShipState own{2000, 0, deg(10), 7.5};
  const std::vector<ShipState> targets{{9000, 5000, deg(270), 6}};
  const PlannerSettings st;
  const Plan plan = plan_return(own, kTrackNorth, targets, st);
  ASSERT_TRUE(plan.ok);
  const std::vector<TraceSample> tr = trace_plan(own, kTrackNorth, targets, st, plan);
  ASSERT_EQ(tr.size(), 1801u);
  EXPECT_EQ(tr.front().t_s, 0.0);
  EXPECT_DOUBLE_EQ(tr.front().x_m, own.x_m);
  EXPECT_NEAR(tr.back().t_s, st.horizon_s, 1e-9);
  double min_d = std::numeric_limits<double>::infinity();
  for (const TraceSample& s : tr) {
    ASSERT_EQ(s.targets.size(), 1u);
    min_d = std::min(min_d, s.min_target_distance_m);
  }
  EXPECT_GE(min_d, plan.min_distance_m - 1e-9);
  EXPECT_NEAR(min_d, plan.min_distance_m, 1.0);
  EXPECT_NEAR(tr.back().cross_track_m, 0.0, 1e-2);
  EXPECT_NEAR(wrap_pi(tr.back().course_rad), 0.0, 1e-7);
}

// ------------------------------------------------------------------ the pieces of the planner

TEST(PlanOutcomeNames, OneNamePerOutcome) {
  EXPECT_STREQ(to_string(PlanOutcome::kPlanned), "planned");
  EXPECT_STREQ(to_string(PlanOutcome::kAlreadyOnTrack), "own ship is already on the programmed track and course");
  EXPECT_STREQ(to_string(PlanOutcome::kNoAdmissibleReturn), "no admissible return within the horizon");
  EXPECT_STREQ(to_string(PlanOutcome::kInvalidInput), "invalid input");
}

TEST(RootFinder, FirstCrossingAtTheResolutionOfT) {
  const double root = std::sqrt(2.0);
  auto f = [&](double t) { return t - root; };
  const double b = detail::first_root(f, 0.0, 5.0, 1.0);
  EXPECT_GE(f(b), 0.0);  // the target has been reached
  EXPECT_NEAR(b, root, 1e-14);
  EXPECT_EQ(detail::first_root(f, 2.0, 5.0, 1.0), 2.0);            // reached at the start
  EXPECT_TRUE(std::isnan(detail::first_root(f, 0.0, 1.0, 0.25)));  // never within the interval
  // The first of several crossings, found by the scan, not any root.
  auto g = [](double t) { return -std::sin(t); };  // ≥ 0 on [π, 2π], [3π, 4π], ...
  EXPECT_NEAR(detail::first_root(g, 0.5, 20.0, 0.5), kPi, 1e-12);
}

TEST(RudderSchedule, HeadingCrossingOfOneTurnMatchesTheClosedFormTurn) {
  const PlannerSettings st;
  const YawDynamics dyn(st.turn);
  const TurnSolution s = solve_settled_turn(st.turn, deg(40), 7.5, false);
  ASSERT_TRUE(s.ok) << s.reason;
  const detail::Schedule sch =
      detail::two_turn_schedule(deg(10), TurnCommand{5.0, deg(40), s.tau1_s, s.tau2_s}, TurnCommand{});
  EXPECT_EQ(sch.n, 3);
  for (double t : {0.0, 5.0, 20.0, 60.0, 200.0}) {
    const HeadingState h = turn_heading(st.turn, s.tau1_s, s.tau2_s, 1.0, t - 5.0);
    EXPECT_NEAR(sch.heading(dyn, t), deg(10) + h.heading_rad, 1e-10) << t;
  }
  const double t_reach = detail::first_heading_crossing(dyn, sch, deg(50), 1.0, 0.0, 1000.0, 1.0);
  ASSERT_TRUE(std::isfinite(t_reach));
  EXPECT_GE(sch.heading(dyn, t_reach), deg(50));
  EXPECT_LT(sch.heading(dyn, t_reach - 1e-6), deg(50));
  EXPECT_TRUE(std::isnan(detail::first_heading_crossing(dyn, sch, deg(100), 1.0, 0.0, 1000.0, 1.0)));
}

// Records what the distance loop shows its sink.
struct OwnSamples final : detail::OwnShipSink {
  std::vector<double> t, x, y;
  void sample(const detail::OwnSim& sim) override {
    t.push_back(sim.t());
    x.push_back(sim.x());
    y.push_back(sim.y());
  }
};

TEST(Exposure, OneLoopWithAndWithoutTheSinkGivesTheSameMinimumAsTheUnprunedOne) {
  PlannerSettings st;
  st.horizon_s = 900.5;  // a last step shorter than dt
  const YawDynamics dyn(st.turn);
  const ShipState own{2000, 0, deg(10), 7.5};
  // A crossing target, a turning one, a far one the speed bound rules out, one behind.
  const std::vector<ShipState> targets{{9000, 5000, deg(270), 6},
                                       {-3000, 6000, deg(90), 5, deg(0.3)},
                                       {90000, 90000, deg(200), 8},
                                       {1500, -4000, deg(15), 9}};
  const TurnSolution s1 = solve_settled_turn(st.turn, deg(-40), own.speed_mps, false);
  const TurnSolution s2 = solve_settled_turn(st.turn, deg(30), own.speed_mps, false);
  ASSERT_TRUE(s1.ok && s2.ok);
  const detail::Schedule sch = detail::two_turn_schedule(own.course_rad, TurnCommand{0, deg(-40), s1.tau1_s, s1.tau2_s},
                                                         TurnCommand{300, deg(30), s2.tau1_s, s2.tau2_s});
  detail::TargetPositions tp(targets, st.horizon_s, st.dt_s);
  std::vector<double> own_xy;
  const detail::Exposure plain = detail::min_distance_over_horizon(dyn, sch, own, st.horizon_s, st.dt_s, tp, own_xy);
  OwnSamples seen;
  std::vector<double> own_xy2;
  const detail::Exposure traced =
      detail::min_distance_over_horizon(dyn, sch, own, st.horizon_s, st.dt_s, tp, own_xy2, &seen);
  // Bit for bit: the sink only watches.
  EXPECT_EQ(plain.min_distance, traced.min_distance);
  EXPECT_EQ(plain.min_time, traced.min_time);
  EXPECT_EQ(own_xy, own_xy2);
  // The sink saw own ship at every sample of the grid, in order, as the loop used it.
  const std::vector<double>& times = tp.times();
  ASSERT_EQ(seen.t.size(), times.size());
  EXPECT_EQ(seen.t, times);
  EXPECT_DOUBLE_EQ(times.back(), st.horizon_s);
  for (std::size_t k = 0; k < times.size(); ++k) {
    ASSERT_EQ(seen.x[k], own_xy[2 * k]);
    ASSERT_EQ(seen.y[k], own_xy[2 * k + 1]);
  }
  // The pruned minimum is exactly the minimum over every target and segment.
  double min_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    tp.prepare(i);
    double px = 0, py = 0;
    tp.at(i, 0, px, py);
    px -= own_xy[0];
    py -= own_xy[1];
    min_d2 = std::min(min_d2, px * px + py * py);
    for (std::size_t k = 1; k < times.size(); ++k) {
      double rx = 0, ry = 0, frac = 0;
      tp.at(i, k, rx, ry);
      rx -= own_xy[2 * k];
      ry -= own_xy[2 * k + 1];
      min_d2 = std::min(min_d2, detail::segment_closest_d2(px, py, rx, ry, frac));
      px = rx;
      py = ry;
    }
  }
  EXPECT_EQ(plain.min_distance, std::sqrt(min_d2));
  EXPECT_GE(plain.min_time, 0.0);
  EXPECT_LE(plain.min_time, st.horizon_s);
  // Own ship alone (run_own) ends where the loop's last sample is.
  double xe = 0, ye = 0;
  detail::run_own(dyn, sch, own.x_m, own.y_m, 0.0, st.horizon_s, own.speed_mps, st.dt_s, xe, ye);
  EXPECT_EQ(xe, own_xy[own_xy.size() - 2]);
  EXPECT_EQ(ye, own_xy.back());
}

TEST(Exposure, NoTargetsGiveAnInfiniteMinimumAndNoTime) {
  const PlannerSettings st;
  const YawDynamics dyn(st.turn);
  const std::vector<ShipState> none;
  detail::TargetPositions tp(none, st.horizon_s, st.dt_s);
  detail::Schedule sch;
  std::vector<double> own_xy;
  const detail::Exposure ex =
      detail::min_distance_over_horizon(dyn, sch, {0, 0, 0, 7.5}, st.horizon_s, st.dt_s, tp, own_xy);
  EXPECT_TRUE(std::isinf(ex.min_distance));
  EXPECT_TRUE(std::isnan(ex.min_time));
  EXPECT_NEAR(own_xy.back(), 7.5 * st.horizon_s, 1e-6);
}

}  // namespace
}  // namespace shipauto::planner
