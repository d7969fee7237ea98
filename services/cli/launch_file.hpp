#pragma once

// The launch file of `shipauto launch`: read, checked and every path resolved.
//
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

#include <string>
#include <vector>

namespace shipauto::cli {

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
  std::string file;       // as given
  std::string directory;  // absolute directory of the file: working directory of the children
  std::string name;       // launch.name (default: the file's stem)
  double stop_timeout_s = 5;
  std::string output_dir;  // absolute, or empty
  std::vector<LaunchProcess> processes;
};

// Reads and checks a launch file (keys, names, executables, config files). Throws
// config::ConfigError listing every problem as "file:line:col: key: message".
[[nodiscard]] LaunchFile load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs = {});

// The problems of a launch file, one "file:line:col: key: message" per entry; empty if OK.
[[nodiscard]] std::vector<std::string> check_launch_file(const std::string& file,
                                                         const std::vector<std::string>& search_dirs = {});

}  // namespace shipauto::cli
