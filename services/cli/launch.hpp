#pragma once

// `shipauto launch FILE.yaml`: starts the processes of a launch file, streams their output
// prefixed with their name, stops them (SIGTERM in reverse start order, SIGKILL after
// stop_timeout_s) on SIGINT/SIGTERM or after a duration, and reports how each one ended.
//
// Launch file:
//   launch:
//     name: demo
//     stop_timeout_s: 5          # SIGTERM, then SIGKILL after this
//     output_dir: ../demo-output # optional, created before start, relative to this file
//     processes:
//       - name: recorder                 # log prefix, unique
//         executable: shipauto-recorder  # bare name: search_dirs, the directory of the running
//                                        # binary, then PATH; with '/': relative to this file
//         config: recorder.yaml          # optional, relative to this file: `--config <abs path>`
//         args: []                       # optional extra arguments
//         start_delay_s: 0               # optional wait after the previous process started
//         required: true                 # optional: a failure of it makes the launch fail
// Every child runs in the launch file's directory, in the launcher's process group, with
// the launcher's environment.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "services/cli/command.hpp"

namespace shipauto::cli {

struct LaunchOptions {
  std::string file;
  double duration_s = 0;                 // 0: until SIGINT/SIGTERM; otherwise stop everything after this
  std::vector<std::string> search_dirs;  // extra dirs to find bare executables in (searched first)
  bool validate_only = false;            // check the file (and that every executable and config exists), exit
};

// One process of a launch file, with every path resolved to an absolute one.
struct LaunchProcess {
  std::string name;
  std::string executable;  // absolute path of the program
  std::string config;      // absolute path, or empty: no --config argument
  std::vector<std::string> args;
  double start_delay_s = 0;
  bool required = true;

  // The full argument vector: executable [--config config] args...
  std::vector<std::string> argv() const;
};

struct LaunchFile {
  std::string file;         // as given
  std::string directory;    // absolute directory of the file: working directory of the children
  std::string name;         // launch.name (default: the file's stem)
  double stop_timeout_s = 5;
  std::string output_dir;   // absolute, or empty
  std::vector<LaunchProcess> processes;
};

// Reads and checks a launch file (keys, names, executables, config files). Throws
// config::ConfigError listing every problem as "file:line:col: key: message".
LaunchFile load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs = {});

// The problems of a launch file, one "file:line:col: key: message" per entry; empty if OK.
std::vector<std::string> check_launch_file(const std::string& file, const std::vector<std::string>& search_dirs = {});

// Runs a launch and returns the exit code: 0 if every required process ended with exit
// code 0, 1 if one failed (non-zero exit, killed by a signal, could not be executed),
// 2 for a bad launch file (every problem written to stderr; nothing started).
// The launcher's own messages go through spdlog's default logger; the children's lines go
// to stdout as "[name] line". SIGINT, SIGTERM and SIGCHLD are blocked in the calling
// thread while it runs (and the previous mask restored afterwards): call it from the main
// thread of a process whose other threads block them too.
int run_launch(const LaunchOptions& options);

// `shipauto launch FILE [--duration S] [--validate]`
void add_launch_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
