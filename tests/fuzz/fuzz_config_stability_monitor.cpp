// libFuzzer target: the stability monitor's YAML file (load_stability_monitor_config).
#include "services/stability_monitor/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "stability_monitor.yaml",
                            shipauto::stability_monitor::load_stability_monitor_config);
  return 0;
}
