// libFuzzer target: the simulator's YAML file (load_simulator_config).
#include "services/simulator/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "simulator.yaml", shipauto::simulator::load_simulator_config);
  return 0;
}
