// libFuzzer target: the sensor bridge's YAML file (load_sensor_bridge_config).
#include "services/sensor_bridge/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "sensor_bridge.yaml", shipauto::sensor_bridge::load_sensor_bridge_config);
  return 0;
}
