// libFuzzer target: a `shipauto calc plan --scenario` file (load_scenario); the planner itself is not run.
#include "services/cli/calc_plan.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "scenario.yaml", shipauto::cli::load_scenario);
  return 0;
}
