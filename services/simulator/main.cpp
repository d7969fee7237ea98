#include "common/runtime/service_main.hpp"
#include "services/simulator/config.hpp"
#include "services/simulator/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<simulator::SimulatorConfig, simulator::SimulatorNode>(
      argc, argv,
      {"shipauto-simulator", "Simulates own ship, targets and a regular wave at the hull's sensors, over DDS"},
      simulator::load_simulator_config);
}
