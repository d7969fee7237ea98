#include "services/return_planner/core/exposure.hpp"

#include <algorithm>
#include <utility>

namespace shipauto::planner::detail {

TargetPositions::TargetPositions(const std::vector<ShipState>& targets, double horizon, double dt) : targets_(targets) {
  double t = 0.0;
  times_.push_back(t);
  while (t < horizon) {
    t = t + std::min(dt, horizon - t);
    times_.push_back(t);
  }
  const std::size_t n = targets.size();
  slot_.assign(n, kStraight);
  vx_.resize(n);
  vy_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ShipState& tg = targets[i];
    vx_[i] = tg.speed_mps * std::sin(tg.course_rad);
    vy_[i] = tg.speed_mps * std::cos(tg.course_rad);
    if (tg.rate_of_turn_radps != 0.0) slot_[i] = kNotTabulated;
  }
}

Exposure min_distance_over_horizon(const YawDynamics& dyn, const Schedule& sch, const ShipState& own, double horizon,
                                   double dt, TargetPositions& tp, std::vector<double>& own_xy, OwnShipSink* sink) {
  const std::vector<double>& times = tp.times();
  const std::size_t nk = times.size();
  own_xy.resize(2 * nk);
  OwnSim sim(dyn, sch, own.x_m, own.y_m, 0.0, own.speed_mps, dt);
  own_xy[0] = sim.x();
  own_xy[1] = sim.y();
  if (sink) sink->sample(sim);
  for (std::size_t k = 1; k < nk; ++k) {
    sim.advance(std::min(dt, horizon - sim.t()));  // reaches times[k] exactly (same sums)
    own_xy[2 * k] = sim.x();
    own_xy[2 * k + 1] = sim.y();
    if (sink) sink->sample(sim);
  }
  // Targets by present range, nearest first, so the bound prunes as early as possible.
  const std::size_t nt = tp.size();
  std::vector<std::pair<double, std::size_t>> order(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    double x = 0.0, y = 0.0;
    tp.at(i, 0, x, y);
    order[i] = {std::hypot(x - own_xy[0], y - own_xy[1]), i};
  }
  std::sort(order.begin(), order.end());

  Exposure ex;
  double min_d2 = std::numeric_limits<double>::infinity();
  for (const auto& [range0, i] : order) {
    const double reach = (own.speed_mps + tp.target(i).speed_mps) * horizon;
    if (range0 - reach >= std::sqrt(min_d2)) continue;
    tp.prepare(i);
    double px = 0.0, py = 0.0;
    tp.at(i, 0, px, py);
    px -= own_xy[0];
    py -= own_xy[1];
    {
      const double d2 = px * px + py * py;
      if (d2 < min_d2) {
        min_d2 = d2;
        ex.min_time = 0.0;
      }
    }
    for (std::size_t k = 1; k < nk; ++k) {
      double rx = 0.0, ry = 0.0;
      tp.at(i, k, rx, ry);
      rx -= own_xy[2 * k];
      ry -= own_xy[2 * k + 1];
      double s = 0.0;
      const double d2 = segment_closest_d2(px, py, rx, ry, s);
      if (d2 < min_d2) {
        min_d2 = d2;
        ex.min_time = times[k - 1] + s * (times[k] - times[k - 1]);
      }
      px = rx;
      py = ry;
    }
  }
  ex.min_distance = std::sqrt(min_d2);
  return ex;
}

}  // namespace shipauto::planner::detail
