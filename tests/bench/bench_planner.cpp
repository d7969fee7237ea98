// Benchmark of the collision-return planner (seed 001 operational method; planner.hpp):
// time for one full plan with all trajectory types tried — type 1 and type 2 pass too close,
// type 3 is lengthened until admissible (tests/data/scenarios/type3_head_on.yaml: 6
// iterations, 8 simulated trials) — at Δt = 1 s over a 30 min horizon, with 1, 10 and 100
// targets, in two series whose extra targets never change the plan (every run makes the same
// trials):
//   near: 15-20 km away all round, moving with own ship (course 0, 7.5 m/s) or slowly
//         turning: they stay > 10 km off, but the planner's speed bound cannot rule them
//         out, so every target is swept over every trial: the per-target cost;
//   far:  80-120 km away on assorted courses: the bound |r(0)| − (V_own + V_target)·horizon
//         rules them out, as it does for most AIS targets in practice.
//
// Goal (issue): ≤ 1 ms for one target and linear growth. Prints, per target count, the
// median time per plan over several batches, the time per simulated trial, the ratio to the
// 1-target time measured in the same run, and the linear model t(N) = a + b·N fitted through
// N = 1 and N = 100 with its prediction for N = 10. Plain program; exit code 1 only if a
// plan is not the expected one (timings are reported, not enforced).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "services/return_planner/core/planner.hpp"

namespace {

using namespace shipauto::planner;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

volatile double g_sink = 0;  // keeps the optimiser from dropping the plans

std::vector<ShipState> targets(int n, bool near) {
  std::vector<ShipState> t{{0, 8000, deg(180), 7.5}};  // the head-on target forcing type 3
  for (int i = 1; i < n; ++i) {
    const double bearing = deg(360.0 * i / n + 7.0);
    if (near) {
      const double range = 15000 + 5000.0 * ((i * 37) % 100) / 100.0;
      t.push_back(
          {2500 + range * std::sin(bearing), range * std::cos(bearing), 0.0, 7.5, (i % 5 == 0) ? deg(0.002) : 0.0});
    } else {
      const double range = 80000 + 40000.0 * ((i * 37) % 100) / 100.0;
      t.push_back({range * std::sin(bearing), range * std::cos(bearing), deg((i * 53) % 360), 3.0 + (i % 8),
                   (i % 5 == 0) ? deg(0.2) : 0.0});
    }
  }
  return t;
}

struct Timing {
  double ms_per_plan;
  Plan plan;
};

Timing time_plan(const ShipState& own, const Track& track, const std::vector<ShipState>& tg,
                 const PlannerSettings& st) {
  Plan plan = plan_return(own, track, tg, st);  // warm-up
  // Calibrate a batch to ~50 ms, then take the median of 7 batches.
  int reps = 1;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) g_sink = g_sink + plan_return(own, track, tg, st).t_kk_s;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms > 50.0 || reps > (1 << 20)) break;
    reps *= 2;
  }
  std::vector<double> batch;
  for (int b = 0; b < 7; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) g_sink = g_sink + plan_return(own, track, tg, st).t_kk_s;
    batch.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps);
  }
  std::sort(batch.begin(), batch.end());
  return {batch[batch.size() / 2], plan};
}

// Machine-speed baseline, measured in the same run: one trial simulated the straightforward
// way — per 1 s step the exact yaw propagation twice (mid and end of the step), libm sin and
// cos at both for Simpson's rule, the target advanced and the distance by std::hypot — over
// the horizon, with the chosen plan's rudder (switched at step boundaries: a cost baseline,
// not an accuracy one). A full plan's time in these units does not depend on the machine's
// speed or load as much as milliseconds do.
double naive_trial(const PlannerSettings& st, const ShipState& own, const ShipState& target, const Plan& plan) {
  const YawDynamics dyn(st.turn);
  const YawDynamics::Step half = dyn.step(0.5 * st.dt_s);
  YawState s{own.course_rad, 0.0, 0.0};
  double x = own.x_m, y = own.y_m, min_d = std::hypot(target.x_m - x, target.y_m - y);
  auto rudder = [&](double t) {
    for (const TurnCommand* c : {&plan.first_turn, &plan.final_turn}) {
      const double side = c->dk_rad > 0 ? 1.0 : (c->dk_rad < 0 ? -1.0 : 0.0);
      if (t >= c->start_s && t < c->start_s + c->tau1_s) return side;
      if (t >= c->start_s + c->tau1_s && t < c->start_s + c->tau1_s + c->tau2_s) return -side;
    }
    return 0.0;
  };
  for (double t = 0; t < st.horizon_s; t += st.dt_s) {
    const double u = rudder(t);
    const YawState mid = dyn.propagate(s, u, half);
    const YawState end = dyn.propagate(mid, u, half);
    x += own.speed_mps * st.dt_s / 6.0 *
         (std::sin(s.heading_rad) + 4.0 * std::sin(mid.heading_rad) + std::sin(end.heading_rad));
    y += own.speed_mps * st.dt_s / 6.0 *
         (std::cos(s.heading_rad) + 4.0 * std::cos(mid.heading_rad) + std::cos(end.heading_rad));
    s = end;
    const ShipState tg = advance_ship(target, t + st.dt_s);
    min_d = std::min(min_d, std::hypot(tg.x_m - x, tg.y_m - y));
  }
  return min_d;
}

double time_naive_trial_ms(const PlannerSettings& st, const ShipState& own, const ShipState& target, const Plan& plan) {
  int reps = 1;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) g_sink = g_sink + naive_trial(st, own, target, plan);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (ms > 50.0 || reps > (1 << 20)) break;
    reps *= 2;
  }
  std::vector<double> batch;
  for (int b = 0; b < 7; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) g_sink = g_sink + naive_trial(st, own, target, plan);
    batch.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps);
  }
  std::sort(batch.begin(), batch.end());
  return batch[batch.size() / 2];
}

}  // namespace

int main() {
  const ShipState own{2500, 0, 0, 7.5};
  const Track track{0, 0, 0};
  PlannerSettings st;  // Δt = 1 s, horizon 1800 s, L_d 1852 m, type-3 step 60 s
  std::printf("bench_planner: full plan (types 1, 2, 3 tried), dt %.0f s, horizon %.0f s, L_d %.0f m\n", st.dt_s,
              st.horizon_s, st.safe_distance_m);

  bool sane = true;
  const int counts[] = {1, 10, 100};
  double naive = 0.0;
  double t1 = 0.0;
  for (const bool near : {true, false}) {
    std::vector<Timing> res;
    for (int n : counts) {
      res.push_back(time_plan(own, track, targets(n, near), st));
      const Plan& p = res.back().plan;
      if (!p.ok || p.trajectory_type != 3 || p.iterations != res.front().plan.iterations ||
          std::fabs(p.min_distance_m - res.front().plan.min_distance_m) > 1e-9) {
        std::printf("unexpected plan for %d targets: ok %d type %d iterations %d min L %.3f (%s)\n", n, p.ok,
                    p.trajectory_type, p.iterations, p.min_distance_m, p.reason.c_str());
        sane = false;
      }
    }
    if (near) {
      t1 = res[0].ms_per_plan;
      naive = time_naive_trial_ms(st, own, targets(1, true)[0], res[0].plan);
      std::printf("baseline: one naive 1800-step trial, 1 target (libm trig and hypot every step): %.4f ms\n", naive);
    }
    std::printf("%s extra targets (%s):\n", near ? "near" : "far",
                near ? "15-20 km, not ruled out: every target simulated in every trial"
                     : "80-120 km, ruled out by the speed bound");
    std::printf("%8s %8s %8s %14s %14s %12s %16s\n", "targets", "type", "trials", "ms/plan", "ms/trial", "ratio vs 1",
                "naive trials");
    for (std::size_t i = 0; i < res.size(); ++i) {
      const Plan& p = res[i].plan;
      std::printf("%8d %8d %8zu %14.4f %14.4f %12.2f %16.2f\n", counts[i], p.trajectory_type, p.trials.size(),
                  res[i].ms_per_plan, res[i].ms_per_plan / static_cast<double>(p.trials.size()),
                  res[i].ms_per_plan / t1, res[i].ms_per_plan / naive);
    }
    if (near) {
      // Linear model through N = 1 and N = 100.
      const double b = (res[2].ms_per_plan - t1) / 99.0;
      const double a = t1 - b;
      const double pred10 = a + 10 * b;
      std::printf("linear model t(N) = %.4f ms + %.5f ms * N; predicted t(10) = %.4f ms, measured %.4f ms (%+.1f %%)\n",
                  a, b, pred10, res[1].ms_per_plan, 100.0 * (res[1].ms_per_plan - pred10) / pred10);
    }
  }
  std::printf("goal <= 1 ms for one target: %s (%.4f ms = %.2f naive trials)\n", t1 <= 1.0 ? "met" : "NOT met", t1,
              t1 / naive);

  // For reference: a type-1 plan (one simulated trial) with one target.
  const Timing one = time_plan({2000, 0, deg(10), 7.5}, track, {{9000, 5000, deg(270), 6}}, st);
  std::printf("reference: type-%d plan, 1 trial, 1 target: %.4f ms\n", one.plan.trajectory_type, one.ms_per_plan);
  return sane ? 0 : 1;
}
