#include "common/runtime/service_main.hpp"
#include "services/stability_monitor/config.hpp"
#include "services/stability_monitor/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<stability_monitor::StabilityMonitorConfig, stability_monitor::StabilityMonitorNode>(
      argc, argv,
      {"shipauto-stability-monitor", "Roll restoring moment of the hull on the estimated regular wave, with alarms"},
      stability_monitor::load_stability_monitor_config);
}
