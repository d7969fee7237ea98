// libFuzzer target: the wave estimator's YAML file (load_wave_estimator_config).
#include "services/wave_estimator/config.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "wave_estimator.yaml", shipauto::wave_estimator::load_wave_estimator_config);
  return 0;
}
