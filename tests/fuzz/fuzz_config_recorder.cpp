// libFuzzer target: the recorder's YAML file (load_recorder_config).
#include "services/recorder/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "recorder.yaml", shipauto::recorder::load_recorder_config);
  return 0;
}
