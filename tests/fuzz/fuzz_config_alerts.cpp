// libFuzzer target: the alerts service's YAML file (load_alerts_config).
#include "services/alerts/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "alerts.yaml", shipauto::alerts::load_alerts_config);
  return 0;
}
