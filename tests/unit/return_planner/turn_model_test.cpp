// Unit tests of the third-order turn model (seed 001; docs/MODELS.md section 2).
#include "services/return_planner/core/turn_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/csv_table.hpp"

namespace shipauto::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

using test::read_csv;

// RK4 oracle: T1T2K''' + (T1+T2)K'' + K' = kω·β·u(t), plus x' = V sin K, y' = V cos K, for
// the two-phase rudder (u = +s on [0, τ1), −s on [τ1, τ1+τ2), 0 after). Steps never cross a
// rudder switch. Independent of the closed forms under test.
struct Rk4State {
  double k = 0, r = 0, a = 0, x = 0, y = 0;
};

Rk4State rk4_turn(const TurnParams& p, double tau1, double tau2, double side, double speed, double t_end,
                  double h_max = 0.002) {
  const double aw = p.k_omega_per_s * p.rudder_rad;
  auto deriv = [&](const Rk4State& s, double u) {
    Rk4State d;
    d.k = s.r;
    d.r = s.a;
    d.a = (aw * u - s.r - (p.t1_s + p.t2_s) * s.a) / (p.t1_s * p.t2_s);
    d.x = speed * std::sin(s.k);
    d.y = speed * std::cos(s.k);
    return d;
  };
  auto axpy = [](const Rk4State& s, const Rk4State& d, double h) {
    return Rk4State{s.k + h * d.k, s.r + h * d.r, s.a + h * d.a, s.x + h * d.x, s.y + h * d.y};
  };
  const double switches[3] = {tau1, tau1 + tau2, 1e300};
  const double u_of[3] = {side, -side, 0.0};
  Rk4State s;
  double t = 0.0;
  for (int phase = 0; phase < 3 && t < t_end; ++phase) {
    const double stop = std::min(t_end, switches[phase]);
    const double u = u_of[phase];
    const int n = std::max(1, static_cast<int>(std::ceil((stop - t) / h_max)));
    const double h = (stop - t) / n;
    for (int i = 0; i < n; ++i) {
      const Rk4State k1 = deriv(s, u);
      const Rk4State k2 = deriv(axpy(s, k1, h / 2), u);
      const Rk4State k3 = deriv(axpy(s, k2, h / 2), u);
      const Rk4State k4 = deriv(axpy(s, k3, h), u);
      s.k += h / 6 * (k1.k + 2 * k2.k + 2 * k3.k + k4.k);
      s.r += h / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r);
      s.a += h / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a);
      s.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
      s.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    }
    t = stop;
  }
  return s;
}

TurnParams params_of(const std::map<std::string, std::string>& row) {
  return TurnParams{std::stod(row.at("T1")), std::stod(row.at("T2")), std::stod(row.at("k_omega")),
                    deg(std::stod(row.at("beta_deg")))};
}

TEST(TurnModel, EveryReferenceRow) {
  const auto rows = read_csv(std::string(SHIPAUTO_TEST_DATA_DIR) + "/reference/turn.csv");
  ASSERT_EQ(rows.size(), 48u);
  double max_dxy = 0.0;
  for (const auto& row : rows) {
    SCOPED_TRACE(row.at("T1") + "," + row.at("T2") + "," + row.at("k_omega") + "," + row.at("beta_deg") + "," +
                 row.at("dK_deg"));
    ASSERT_EQ(row.at("status"), "ok");
    const TurnParams p = params_of(row);
    const double dk = deg(std::stod(row.at("dK_deg")));
    const double v = std::stod(row.at("V"));
    const TurnSolution s = solve_turn(p, dk, v);
    ASSERT_TRUE(s.ok) << s.reason;
    EXPECT_TRUE(s.reason.empty());
    // The paper's simple iteration converges on every reference row.
    EXPECT_FALSE(s.used_newton);
    EXPECT_GT(s.iterations, 0);
    EXPECT_NEAR(s.tau1_s, std::stod(row.at("tau1_s")), 1e-6);
    EXPECT_NEAR(s.tau2_s, std::stod(row.at("tau2_s")), 1e-6);
    EXPECT_NEAR(s.dx_m, std::stod(row.at("dX_m")), 1e-3);
    EXPECT_NEAR(s.dy_m, std::stod(row.at("dY_m")), 1e-3);
    max_dxy = std::max(
        {max_dxy, std::fabs(s.dx_m - std::stod(row.at("dX_m"))), std::fabs(s.dy_m - std::stod(row.at("dY_m")))});
    // K'' at the end and the drift once the rudder is amidships.
    const double t_end = s.tau1_s + s.tau2_s;
    const HeadingState end = turn_heading(p, s.tau1_s, s.tau2_s, 1.0, t_end);
    EXPECT_NEAR(end.heading_rad, dk, 1e-9);
    EXPECT_NEAR(end.yaw_rate_radps, 0.0, 1e-11);
    EXPECT_NEAR(end.yaw_accel_radps2, std::stod(row.at("Kdd_end_rad_s2")), 1e-12);
    const HeadingState settled = turn_heading(p, s.tau1_s, s.tau2_s, 1.0, t_end + 2000.0);
    EXPECT_NEAR((settled.heading_rad - dk) * 180.0 / kPi, std::stod(row.at("dK_drift_after_rudder_zero_deg")), 1e-7);
    // Port turn: mirror image.
    const TurnSolution m = solve_turn(p, -dk, v);
    ASSERT_TRUE(m.ok);
    EXPECT_DOUBLE_EQ(m.tau1_s, s.tau1_s);
    EXPECT_DOUBLE_EQ(m.tau2_s, s.tau2_s);
    EXPECT_NEAR(m.dx_m, -s.dx_m, 1e-12);
    EXPECT_NEAR(m.dy_m, s.dy_m, 1e-12);
  }
  // Simpson meets the reference far below the test tolerance (docs/MODELS.md: 1e-6 m).
  EXPECT_LT(max_dxy, 1e-6);
}

TEST(TurnModel, Rk4OracleMatchesClosedForms) {
  const TurnParams params[] = {{20, 2, 0.05, deg(10)},
                               {20, 5, 0.1, deg(35)},
                               {60, 10, 0.03, deg(20)},
                               {5, 20, 0.1, deg(15)},
                               {20, 20, 0.05, deg(20)}};  // T1 = T2: critically damped
  for (const TurnParams& p : params) {
    for (double dk_deg : {3.0, 45.0, 170.0, -90.0}) {
      SCOPED_TRACE(std::to_string(p.t1_s) + " " + std::to_string(p.t2_s) + " dk " + std::to_string(dk_deg));
      const double v = 6.0;
      const TurnSolution s = solve_turn(p, deg(dk_deg), v);
      ASSERT_TRUE(s.ok) << s.reason;
      const double side = dk_deg > 0 ? 1.0 : -1.0;
      const double t_end = s.tau1_s + s.tau2_s;
      const Rk4State o = rk4_turn(p, s.tau1_s, s.tau2_s, side, v, t_end);
      EXPECT_NEAR(o.k, deg(dk_deg), 1e-9);
      EXPECT_NEAR(o.r, 0.0, 1e-11);
      EXPECT_NEAR(o.x, s.dx_m, 1e-6);
      EXPECT_NEAR(o.y, s.dy_m, 1e-6);
      // Closed-form heading and exact propagation at times in both phases and after.
      const YawDynamics dyn(p);
      YawState st;
      double t = 0.0;
      for (double tq : {0.3 * s.tau1_s, s.tau1_s + 0.5 * s.tau2_s, t_end + 7.0, t_end + 60.0}) {
        const Rk4State oq = rk4_turn(p, s.tau1_s, s.tau2_s, side, v, tq);
        const HeadingState hq = turn_heading(p, s.tau1_s, s.tau2_s, side, tq);
        EXPECT_NEAR(hq.heading_rad, oq.k, 1e-9);
        EXPECT_NEAR(hq.yaw_rate_radps, oq.r, 1e-11);
        EXPECT_NEAR(hq.yaw_accel_radps2, oq.a, 1e-12);
        // Propagate through the rudder switches to tq.
        const double sw[3] = {s.tau1_s, t_end, 1e300};
        const double u[3] = {side, -side, 0.0};
        for (int ph = 0; ph < 3 && t < tq; ++ph) {
          const double stop = std::min(tq, sw[ph]);
          if (stop > t) {
            st = dyn.propagate(st, u[ph], stop - t);
            t = stop;
          }
        }
        EXPECT_NEAR(st.heading_rad, oq.k, 1e-9);
        EXPECT_NEAR(st.yaw_rate_radps, oq.r, 1e-11);
        EXPECT_NEAR(st.yaw_accel_radps2, oq.a, 1e-12);
      }
    }
  }
}

// YawDynamics::rest_heading (used by the planner's simulation to take the sines of the
// free motion about the heading it settles on) against the RK4 oracle run out to rest.
TEST(TurnModel, RestHeadingIsWhereTheFreeMotionSettles) {
  const TurnParams params[] = {{20, 2, 0.05, deg(10)},
                               {60, 10, 0.03, deg(20)},
                               {5, 20, 0.1, deg(15)},
                               {20, 20, 0.05, deg(20)}};  // T1 = T2: critically damped
  for (const TurnParams& p : params) {
    for (double dk_deg : {3.0, 45.0, -90.0}) {
      SCOPED_TRACE(std::to_string(p.t1_s) + " " + std::to_string(p.t2_s) + " dk " + std::to_string(dk_deg));
      const TurnSolution s = solve_turn(p, deg(dk_deg), 6.0);
      ASSERT_TRUE(s.ok) << s.reason;
      const double side = dk_deg > 0 ? 1.0 : -1.0;
      const double t_end = s.tau1_s + s.tau2_s;
      const YawDynamics dyn(p);
      // At the end of the rudder schedule, and part-way through the free motion.
      for (double t0 : {t_end, t_end + 15.0}) {
        const HeadingState h = turn_heading(p, s.tau1_s, s.tau2_s, side, t0);
        const YawState st{h.heading_rad, h.yaw_rate_radps, h.yaw_accel_radps2};
        const double slow = std::max(p.t1_s, p.t2_s);
        const Rk4State far = rk4_turn(p, s.tau1_s, s.tau2_s, side, 6.0, t0 + 60.0 * slow, 0.01);
        EXPECT_NEAR(dyn.rest_heading(st), far.k, 1e-9);
        // Constant along the free motion.
        EXPECT_NEAR(dyn.rest_heading(dyn.propagate(st, 0.0, 7.3)), dyn.rest_heading(st), 1e-12);
      }
    }
  }
}

TEST(TurnModel, ConvergesOverWideRangeWithNewtonFallback) {
  int newton_used = 0;
  int total = 0;
  for (double t1 : {5.0, 20.0, 100.0}) {
    for (double t2 : {0.5, 2.0, 19.9, 20.0}) {
      for (double k : {0.02, 0.1, 0.3}) {
        for (double b : {5.0, 35.0}) {
          for (double dk : {0.001, 0.1, 1.0, 10.0, 90.0, 180.0, 359.0, 720.0}) {
            const TurnParams p{t1, t2, k, deg(b)};
            const TurnSolution s = solve_turn(p, deg(dk), 5.0);
            SCOPED_TRACE(std::to_string(t1) + " " + std::to_string(t2) + " " + std::to_string(k) + " " +
                         std::to_string(b) + " " + std::to_string(dk));
            ASSERT_TRUE(s.ok) << s.reason;
            ++total;
            newton_used += s.used_newton ? 1 : 0;
            const HeadingState e = turn_heading(p, s.tau1_s, s.tau2_s, 1.0, s.tau1_s + s.tau2_s);
            EXPECT_NEAR(e.heading_rad, deg(dk), 1e-9);
            EXPECT_NEAR(e.yaw_rate_radps / (k * deg(b)), 0.0, 1e-9);
            EXPECT_GT(s.tau1_s, 0.0);
            EXPECT_GT(s.tau2_s, 0.0);
          }
        }
      }
    }
  }
  // Small turns and T1 ≈ T2 make the simple iteration slow; Newton takes over there.
  EXPECT_GT(newton_used, 0);
  EXPECT_LT(newton_used, total);
}

TEST(TurnModel, SimpleIterationAndNewtonAgree) {
  // T1 = 20, T2 = 19.9: the simple iteration stalls (contraction ≈ 1) → Newton.
  const TurnParams slow{20, 19.9, 0.05, deg(20)};
  const TurnSolution s = solve_turn(slow, deg(30), 7.5);
  ASSERT_TRUE(s.ok);
  EXPECT_TRUE(s.used_newton);
  const Rk4State o = rk4_turn(slow, s.tau1_s, s.tau2_s, 1.0, 7.5, s.tau1_s + s.tau2_s);
  EXPECT_NEAR(o.k, deg(30), 1e-9);
  EXPECT_NEAR(o.r, 0.0, 1e-11);
  // Critically damped limit is continuous with a nearby distinct pair.
  const TurnSolution c = solve_turn({20, 20, 0.05, deg(20)}, deg(30), 7.5);
  const TurnSolution n = solve_turn({20, 20 * (1 - 2e-5), 0.05, deg(20)}, deg(30), 7.5);
  ASSERT_TRUE(c.ok && n.ok);
  EXPECT_NEAR(c.tau1_s, n.tau1_s, 1e-3);
  EXPECT_NEAR(c.tau2_s, n.tau2_s, 1e-3);
}

TEST(TurnModel, SettledTurnEndsOnTheWantedCourse) {
  for (const TurnParams& p :
       {TurnParams{20, 2, 0.05, deg(10)}, TurnParams{20, 5, 0.1, deg(35)}, TurnParams{20, 20, 0.05, deg(20)}}) {
    for (double dk_deg : {0.5, 30.0, -60.0, 330.0}) {
      const TurnSolution s = solve_settled_turn(p, deg(dk_deg), 7.5);
      ASSERT_TRUE(s.ok) << s.reason;
      const double side = dk_deg > 0 ? 1.0 : -1.0;
      const double t_end = s.tau1_s + s.tau2_s;
      EXPECT_NEAR(p.k_omega_per_s * p.rudder_rad * (s.tau1_s - s.tau2_s), deg(std::fabs(dk_deg)), 1e-12);
      const Rk4State at_end = rk4_turn(p, s.tau1_s, s.tau2_s, side, 7.5, t_end);
      EXPECT_NEAR(at_end.r, 0.0, 1e-11);
      EXPECT_NEAR(at_end.x, s.dx_m, 1e-6);
      EXPECT_NEAR(at_end.y, s.dy_m, 1e-6);
      const Rk4State later = rk4_turn(p, s.tau1_s, s.tau2_s, side, 7.5, t_end + 800.0, 0.01);
      EXPECT_NEAR(later.k, deg(dk_deg), 1e-9);
      // It overshoots: the heading at the end of the rudder phases is beyond dk.
      EXPECT_GT(side * (at_end.k - deg(dk_deg)), 0.0);
    }
  }
}

TEST(TurnModel, ZeroTurnAndInvalidInput) {
  const TurnParams p{20, 2, 0.05, deg(10)};
  const TurnSolution z = solve_turn(p, 0.0, 7.5);
  EXPECT_TRUE(z.ok);
  EXPECT_EQ(z.tau1_s, 0.0);
  EXPECT_EQ(z.dx_m, 0.0);
  const double nan = std::nan("");
  const TurnParams bad[] = {{0, 2, 0.05, 0.1},
                            {20, -1, 0.05, 0.1},
                            {20, 2, 0, 0.1},
                            {20, 2, 0.05, 0},
                            {20, 2, 0.05, 2.0},
                            {nan, 2, 0.05, 0.1},
                            {20, 2, std::numeric_limits<double>::infinity(), 0.1}};
  for (const TurnParams& b : bad) {
    const TurnSolution s = solve_turn(b, 0.5, 7.5);
    EXPECT_FALSE(s.ok);
    EXPECT_FALSE(s.reason.empty());
    EXPECT_FALSE(solve_settled_turn(b, 0.5, 7.5).ok);
    EXPECT_FALSE(validate_turn_params(b).empty());
    EXPECT_TRUE(std::isnan(turn_heading(b, 10, 5, 1, 3).heading_rad));
  }
  for (double dk : {nan, 13.0, -13.0}) {
    const TurnSolution s = solve_turn(p, dk, 7.5);
    EXPECT_FALSE(s.ok);
    EXPECT_FALSE(s.reason.empty());
  }
  EXPECT_FALSE(solve_turn(p, 0.5, -1.0).ok);
  EXPECT_FALSE(solve_turn(p, 0.5, nan).ok);
  EXPECT_TRUE(validate_turn_params(p).empty());
  // Before the turn everything is zero.
  const HeadingState h = turn_heading(p, 10, 5, 1, -1);
  EXPECT_EQ(h.heading_rad, 0.0);
  EXPECT_EQ(h.yaw_rate_radps, 0.0);
}

}  // namespace
}  // namespace shipauto::planner
