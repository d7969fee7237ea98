#include "common/runtime/service_main.hpp"
#include "services/return_planner/config.hpp"
#include "services/return_planner/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<return_planner::ReturnPlannerConfig, return_planner::ReturnPlannerNode>(
      argc, argv,
      {"shipauto-return-planner", "Plans a safe return to the programmed track after a collision-avoidance manoeuvre"},
      return_planner::load_return_planner_config);
}
