// libFuzzer target: a `shipauto launch` file (load_launch_file: keys, names, and the
// existence checks of executables and config files, relative to the scratch directory).
#include "services/cli/launch.hpp"
#include "tests/fuzz/fuzz_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  shipauto::fuzz::load_yaml(data, size, "launch.yaml",
                            [](const std::string& path) { return shipauto::cli::load_launch_file(path); });
  return 0;
}
