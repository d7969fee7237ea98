#pragma once

// `shipauto launch FILE.yaml`: starts the processes of a launch file (launch_file.hpp),
// streams their output prefixed with their name, stops them (SIGTERM in reverse start
// order, SIGKILL after stop_timeout_s) on SIGINT/SIGTERM or after a duration, and reports
// how each one ended (supervisor.hpp).
// Every child runs in the launch file's directory, in the launcher's process group, with
// the launcher's environment.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "services/cli/command.hpp"
#include "services/cli/launch_file.hpp"

namespace shipauto::cli {

struct LaunchOptions {
  std::string file;
  double duration_s = 0;                 // 0: until SIGINT/SIGTERM; otherwise stop everything after this
  std::vector<std::string> search_dirs;  // extra dirs to find bare executables in (searched first)
  bool validate_only = false;            // check the file (and that every executable and config exists), exit
};

// Runs a launch and returns the exit code: 0 if every required process ended with exit
// code 0, 1 if one failed (non-zero exit, killed by a signal, could not be executed),
// 2 for a bad launch file (every problem written to stderr; nothing started).
// The launcher's own messages go through spdlog's default logger; the children's lines go
// to stdout as "[name] line". SIGINT, SIGTERM and SIGCHLD are blocked in the calling
// thread while it runs (and the previous mask restored afterwards): call it from the main
// thread of a process whose other threads block them too.
[[nodiscard]] int run_launch(const LaunchOptions& options);

// `shipauto launch FILE [--duration S] [--validate]`
void add_launch_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
