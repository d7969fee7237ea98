#pragma once

#include <functional>

namespace shipauto::cli {

// What a chosen subcommand runs; returns the process's exit code (0 ok, 2 bad arguments
// or input, 1 runtime failure). Each command file registers its subcommand and options on
// a CLI::App and, when that subcommand is parsed, stores its action here.
using Action = std::function<int()>;

}  // namespace shipauto::cli
