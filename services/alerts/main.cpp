#include "common/runtime/service_main.hpp"
#include "services/alerts/config.hpp"
#include "services/alerts/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<alerts::AlertsConfig, alerts::AlertsNode>(
      argc, argv,
      {"shipauto-alerts", "Stability alerts to the bridge as IEC 61162-1 ALR / ALF sentences over UDP, with ACK / ACN"},
      alerts::load_alerts_config);
}
