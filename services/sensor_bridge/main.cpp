#include "common/runtime/service_main.hpp"
#include "services/sensor_bridge/config.hpp"
#include "services/sensor_bridge/node.hpp"

int main(int argc, char** argv) {
  using namespace shipauto;
  return runtime::service_main<sensor_bridge::SensorBridgeConfig, sensor_bridge::SensorBridgeNode>(
      argc, argv,
      {"shipauto-sensor-bridge",
       "gpsd and NMEA 0183 / IEC 61162-450 over UDP -> OwnShipState and TargetTrack over DDS"},
      sensor_bridge::load_sensor_bridge_config);
}
