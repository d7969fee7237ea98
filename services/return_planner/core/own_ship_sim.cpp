#include "services/return_planner/core/own_ship_sim.hpp"

#include <algorithm>

namespace shipauto::planner::detail {

void run_own(const YawDynamics& dyn, const Schedule& sch, double x, double y, double t0, double t1, double speed,
             double dt, double& xe, double& ye) {
  OwnSim sim(dyn, sch, x, y, t0, speed, dt);
  while (sim.t() < t1) sim.advance(std::min(dt, t1 - sim.t()));
  xe = sim.x();
  ye = sim.y();
}

}  // namespace shipauto::planner::detail
