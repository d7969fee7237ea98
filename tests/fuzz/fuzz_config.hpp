#pragma once
// One fuzz input as a YAML file for a loader with the contract of every configuration
// reader: it returns a config or throws config::ConfigError carrying at least one issue,
// each with a message (anything else escaping, a crash or a sanitizer report is a bug).

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config/document.hpp"
#include "tests/fuzz/fuzz_target.hpp"

namespace shipauto::fuzz {

template <typename Load>
void load_yaml(const std::uint8_t* data, std::size_t size, const std::string& file_name, Load load) {
  const std::string path = write_input(data, size, file_name);
  try {
    (void)load(path);
  } catch (const config::ConfigError& e) {
    if (e.issues().empty()) __builtin_trap();
    for (const auto& issue : e.issues()) {
      if (issue.message.empty() || issue.file != path) __builtin_trap();
    }
  }
}

}  // namespace shipauto::fuzz
