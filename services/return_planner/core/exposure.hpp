#pragma once
// Exposure of a manoeuvre: min L, the minimum distance between own ship (simulated through
// its rudder schedule, own_ship_sim.hpp) and every target over [0, horizon], with the
// relative position linear between the samples of a fixed time grid (planner.hpp).
//
// One distance loop, min_distance_over_horizon, serves both the planner's trials and
// trace_plan: the trace is an optional sink that sees own ship at every sample of the same
// simulation. The loop is the planner's hot loop; its arithmetic (order included) is what
// every plan's min L and its time are, bit for bit, so keep it as it is.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "services/return_planner/core/own_ship_sim.hpp"
#include "services/return_planner/core/relative_motion.hpp"
#include "services/return_planner/core/rudder_schedule.hpp"
#include "services/return_planner/core/turn_model.hpp"

namespace shipauto::planner::detail {

struct Exposure {
  double min_distance = std::numeric_limits<double>::infinity();  // min L
  double min_time = std::numeric_limits<double>::quiet_NaN();     // when (NaN: no targets)
};

// Relative positions p (previous sample) and r (this one), linear in between: the squared
// distance of the closest point of the segment p → r to the origin, and its fraction s.
inline double segment_closest_d2(double px, double py, double rx, double ry, double& s) {
  const double dx = rx - px;
  const double dy = ry - py;
  const double len2 = dx * dx + dy * dy;
  s = std::clamp(len2 > 0.0 ? -(px * dx + py * dy) / len2 : 0.0, 0.0, 1.0);
  const double cx = px + s * dx;
  const double cy = py + s * dy;
  return cx * cx + cy * cy;
}

// The targets do not react to own ship, so what the trials need of them is the same in every
// trial of a plan and prepared once: the time grid t_0 = 0, t_k = t_{k−1} + min(dt,
// horizon − t_{k−1}) (the times OwnSim reaches), the positions of the turning targets on it
// ([target][step]); straight targets (rate of turn 0) are x0 + vx·t, computed on the fly.
// `targets` must outlive it.
class TargetPositions {
 public:
  TargetPositions(const std::vector<ShipState>& targets, double horizon, double dt);

  // A turning target's positions are tabulated on its first use (a target the speed bound
  // always rules out is never tabulated).
  void prepare(std::size_t i) {
    if (slot_[i] != kNotTabulated) return;
    slot_[i] = xy_.size() / (2 * times_.size());
    for (double tk : times_) {
      const ShipState at = advance_ship(targets_[i], tk);
      xy_.push_back(at.x_m);
      xy_.push_back(at.y_m);
    }
  }
  const std::vector<double>& times() const { return times_; }
  std::size_t size() const { return targets_.size(); }
  const ShipState& target(std::size_t i) const { return targets_[i]; }
  // Position of target i at step k (k = 0 always; k > 0 after prepare(i)).
  void at(std::size_t i, std::size_t k, double& x, double& y) const {
    if (slot_[i] == kStraight || k == 0) {
      x = targets_[i].x_m + vx_[i] * times_[k];  // times_[0] = 0: the present position
      y = targets_[i].y_m + vy_[i] * times_[k];
    } else {
      const double* p = &xy_[2 * (slot_[i] * times_.size() + k)];
      x = p[0];
      y = p[1];
    }
  }

 private:
  static constexpr std::size_t kStraight = static_cast<std::size_t>(-1);
  static constexpr std::size_t kNotTabulated = static_cast<std::size_t>(-2);
  const std::vector<ShipState>& targets_;
  std::vector<double> times_;
  std::vector<std::size_t> slot_;  // row in xy_ of a turning target, kNotTabulated, or kStraight
  std::vector<double> vx_, vy_;
  std::vector<double> xy_;
};

// Sees own ship at every sample of the grid, t_0 = 0 first, as the distance loop simulates it.
class OwnShipSink {
 public:
  virtual ~OwnShipSink() = default;
  virtual void sample(const OwnSim& sim) = 0;  // sim.t() is the sample's time
};

// Minimum distance over [0, horizon] between own ship (schedule from t = 0, from `own`) and
// every target of tp. Own ship is simulated once into own_xy (scratch, reused by the trials),
// showing every sample to `sink` if given; then each target, nearest first, is swept over it
// — unless it cannot come closer than the minimum found so far: its distance is at least
// |r(0)| − (V_own + V_target)·horizon at every time (both speeds are constant), so a target
// for which that bound is not below the current minimum cannot change min L or its time, and
// is skipped. The result is exactly the unpruned minimum, and the same with or without sink.
[[nodiscard]] Exposure min_distance_over_horizon(const YawDynamics& dyn, const Schedule& sch, const ShipState& own,
                                                 double horizon, double dt, TargetPositions& tp,
                                                 std::vector<double>& own_xy, OwnShipSink* sink = nullptr);

}  // namespace shipauto::planner::detail
