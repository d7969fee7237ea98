#include "services/return_planner/core/rudder_schedule.hpp"

#include "services/return_planner/core/root_finder.hpp"

namespace shipauto::planner::detail {

Schedule two_turn_schedule(double course0, const TurnCommand& first, const TurnCommand& final) {
  Schedule sch;
  sch.course0 = course0;
  sch.add_turn(first);
  sch.add_turn(final);
  return sch;
}

double first_heading_crossing(const YawDynamics& dyn, const Schedule& sch, double course, double side, double t_from,
                              double t_to, double dt) {
  return first_root([&](double t) { return side * (sch.heading(dyn, t) - course); }, t_from, t_to, dt);
}

}  // namespace shipauto::planner::detail
