// libFuzzer target: the return planner's YAML file (load_return_planner_config).
#include "services/return_planner/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "return_planner.yaml", shipauto::return_planner::load_return_planner_config);
  return 0;
}
