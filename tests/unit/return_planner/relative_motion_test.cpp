// Unit tests of relative motion, its derivatives (seed 001, eqs. 2, 4, 5) and CPA/TCPA.
#include "services/return_planner/core/relative_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/core/angles.hpp"
#include "tests/support/csv_table.hpp"

namespace shipauto::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

using test::num;
using test::read_csv;

TEST(RelativeMotion, EveryReferenceRow) {
  const auto rows = read_csv(std::string(SHIPAUTO_TEST_DATA_DIR) + "/reference/relative_motion.csv");
  ASSERT_GE(rows.size(), 6u);
  for (const auto& r : rows) {
    SCOPED_TRACE(r.at("Xv_m") + " " + r.at("Kv_deg") + " / " + r.at("Xc_m") + " " + r.at("Kc_deg"));
    const ShipState own{num(r.at("Xv_m")), num(r.at("Yv_m")), deg(num(r.at("Kv_deg"))), num(r.at("Vv_mps"))};
    const ShipState tgt{num(r.at("Xc_m")), num(r.at("Yc_m")), deg(num(r.at("Kc_deg"))), num(r.at("Vc_mps"))};
    const RelativeMotion m = relative_motion(own, tgt);
    const double tcpa = num(r.at("TCPA_s"));
    if (std::isnan(tcpa)) {
      EXPECT_FALSE(m.defined);
      EXPECT_TRUE(std::isnan(m.tcpa_s));
      continue;
    }
    ASSERT_TRUE(m.defined);
    EXPECT_NEAR(m.relative_speed_mps, num(r.at("Vot_mps")), 1e-9);
    EXPECT_NEAR(m.relative_course_rad * 180.0 / kPi, num(r.at("Kot_deg")), 1e-9);
    EXPECT_GE(m.relative_course_rad, 0.0);
    EXPECT_LT(m.relative_course_rad, 2 * kPi);
    EXPECT_NEAR(m.dkot_dkv, num(r.at("dKot_dKv")), 1e-11);
    EXPECT_NEAR(m.d2kot_dkv_dkc, num(r.at("d2Kot_dKv_dKc")), 1e-11);
    EXPECT_NEAR(m.dcpa_m, num(r.at("DCPA_m")), 1e-6);
    EXPECT_NEAR(m.tcpa_s, tcpa, 1e-6);
  }
}

// The paper's ρ-forms of eqs. 2 and 4 (for Vv > 0) agree with the velocity forms, and
// all three derivatives agree with central finite differences of Kot.
TEST(RelativeMotion, DerivativesMatchPaperFormsAndFiniteDifferences) {
  const double h = 1e-5;
  auto kot = [](ShipState o, ShipState t) { return relative_motion(o, t).relative_course_rad; };
  auto diff = [](double a, double b) { return wrap_pi(a - b); };
  int checked = 0;
  for (double vv : {10.0, 6.0}) {
    for (double vc : {0.0, 3.0, 8.0, 14.0}) {
      for (double kv_deg : {0.0, 37.0, 130.0, 251.0}) {
        for (double kc_deg : {5.0, 90.0, 200.0, 300.0}) {
          const ShipState o{0, 0, deg(kv_deg), vv};
          const ShipState t{1000, 2000, deg(kc_deg), vc};
          const RelativeMotion m = relative_motion(o, t);
          if (!m.defined || m.relative_speed_mps < 0.5) continue;
          ++checked;
          const double rho = vc / vv;
          const double dk = o.course_rad - t.course_rad;
          const double dd = 1 + rho * rho - 2 * rho * std::cos(dk);
          EXPECT_NEAR(m.dkot_dkv, (1 - rho * std::cos(dk)) / dd, 1e-12);                            // eq. 2
          const double eq4 = rho * std::sin(dk) * (2 * (1 - rho * std::cos(dk)) - dd) / (dd * dd);  // eq. 4 as printed
          EXPECT_NEAR(m.d2kot_dkv_dkc, eq4, 1e-12);
          EXPECT_NEAR(m.dkot_dkc, rho * (rho - std::cos(dk)) / dd, 1e-12);
          auto with = [](ShipState s, double dkr) {
            s.course_rad += dkr;
            return s;
          };
          const double fd_v = diff(kot(with(o, h), t), kot(with(o, -h), t)) / (2 * h);
          const double fd_c = diff(kot(o, with(t, h)), kot(o, with(t, -h))) / (2 * h);
          const double fd_vc = (diff(kot(with(o, h), with(t, h)), kot(with(o, -h), with(t, h))) -
                                diff(kot(with(o, h), with(t, -h)), kot(with(o, -h), with(t, -h)))) /
                               (4 * h * h);
          EXPECT_NEAR(m.dkot_dkv, fd_v, 1e-6);
          EXPECT_NEAR(m.dkot_dkc, fd_c, 1e-6);
          EXPECT_NEAR(m.d2kot_dkv_dkc, fd_vc, 1e-4 * (1 + std::fabs(fd_vc)));
        }
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(RelativeMotion, RelativeAngularVelocityEq5) {
  int checked = 0;
  for (double kv_deg : {10.0, 80.0, 160.0, 300.0}) {
    for (double kc_deg : {0.0, 120.0, 250.0}) {
      ShipState o{0, 0, deg(kv_deg), 9.0, deg(0.8)};
      ShipState t{500, 800, deg(kc_deg), 5.0, deg(-0.3)};
      const double w = relative_angular_velocity(o, t);
      // Finite difference in time of Kot with both ships turning.
      const double h = 1e-4;
      auto at = [&](double dt) {
        ShipState a = o;
        ShipState b = t;
        a.course_rad += o.rate_of_turn_radps * dt;
        b.course_rad += t.rate_of_turn_radps * dt;
        return relative_motion(a, b).relative_course_rad;
      };
      EXPECT_NEAR(w, wrap_pi(at(h) - at(-h)) / (2 * h), 1e-9);
      // Paper's eq. 5 with the denominator read as Vy = Vv cosKv − Vc cosKc.
      const double vv = o.speed_mps, vc = t.speed_mps;
      const double kv = o.course_rad, kc = t.course_rad;
      const double vy = vv * std::cos(kv) - vc * std::cos(kc);
      const double vx = vv * std::sin(kv) - vc * std::sin(kc);
      if (std::fabs(vy) < 0.5) continue;
      ++checked;
      const double vot2 = vx * vx + vy * vy;
      const double dw = o.rate_of_turn_radps - t.rate_of_turn_radps;
      const double eq5 = (vv * std::cos(kv) * o.rate_of_turn_radps - vc * std::cos(kc) * t.rate_of_turn_radps) / vy -
                         vx * vv * vc * std::sin(kv - kc) * dw / (vy * vot2);
      EXPECT_NEAR(w, eq5, 1e-12);
      // And it is ∂Kot/∂Kv·ωv + ∂Kot/∂Kc·ωc.
      const RelativeMotion m = relative_motion(o, t);
      EXPECT_NEAR(w, m.dkot_dkv * o.rate_of_turn_radps + m.dkot_dkc * t.rate_of_turn_radps, 1e-14);
    }
  }
  EXPECT_GT(checked, 5);
  // No relative motion: undefined.
  EXPECT_TRUE(std::isnan(relative_angular_velocity({0, 0, 1, 5, 0.01}, {10, 10, 1, 5, 0.0})));
}

TEST(RelativeMotion, EqualVelocitiesZeroSpeedAndBadInput) {
  const RelativeMotion same = relative_motion({0, 0, deg(45), 7}, {300, 400, deg(45), 7});
  EXPECT_FALSE(same.defined);
  EXPECT_TRUE(std::isnan(same.tcpa_s));
  EXPECT_TRUE(std::isnan(same.relative_course_rad));
  EXPECT_DOUBLE_EQ(same.dcpa_m, 500.0);
  EXPECT_NEAR(same.relative_speed_mps, 0.0, 1e-9);
  const RelativeMotion stopped = relative_motion({0, 0, 0, 0}, {-30, 40, 2, 0});
  EXPECT_FALSE(stopped.defined);
  EXPECT_DOUBLE_EQ(stopped.dcpa_m, 50.0);
  // Own ship stopped, target moving: defined, own course irrelevant.
  const RelativeMotion own_stopped = relative_motion({0, 0, 1.0, 0}, {0, 1000, deg(180), 5});
  EXPECT_TRUE(own_stopped.defined);
  EXPECT_DOUBLE_EQ(own_stopped.dkot_dkv, 0.0);
  EXPECT_NEAR(own_stopped.tcpa_s, 200.0, 1e-9);
  EXPECT_NEAR(own_stopped.dcpa_m, 0.0, 1e-9);
  const RelativeMotion bad = relative_motion({std::nan(""), 0, 0, 5}, {0, 0, 0, 5});
  EXPECT_FALSE(bad.defined);
  EXPECT_TRUE(std::isnan(bad.dcpa_m));
}

TEST(RelativeMotion, AdvanceShipStraightAndTurning) {
  const ShipState s{100, -50, deg(30), 6.0};
  const ShipState a = advance_ship(s, 100);
  EXPECT_NEAR(a.x_m, 100 + 600 * std::sin(deg(30)), 1e-9);
  EXPECT_NEAR(a.y_m, -50 + 600 * std::cos(deg(30)), 1e-9);
  // Turning: compare with fine midpoint integration, and a full circle returns home.
  const ShipState t{0, 0, deg(350), 5.0, deg(1.5)};
  double x = 0, y = 0;
  const int n = 200000;
  const double h = 200.0 / n;
  for (int i = 0; i < n; ++i) {
    const double k = t.course_rad + t.rate_of_turn_radps * (i + 0.5) * h;
    x += t.speed_mps * std::sin(k) * h;
    y += t.speed_mps * std::cos(k) * h;
  }
  const ShipState b = advance_ship(t, 200);
  EXPECT_NEAR(b.x_m, x, 1e-5);
  EXPECT_NEAR(b.y_m, y, 1e-5);
  EXPECT_NEAR(b.course_rad, wrap_two_pi(deg(350) + deg(300)), 1e-12);
  const ShipState c = advance_ship(t, 240);
  EXPECT_NEAR(c.x_m, 0.0, 1e-9);
  EXPECT_NEAR(c.y_m, 0.0, 1e-9);
}

}  // namespace
}  // namespace shipauto::planner
