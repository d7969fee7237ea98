#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "services/cli/command.hpp"

namespace shipauto::cli {

struct WatchOptions {
  int domain_id = 0;
  double period_s = 1.0;     // one summary line per period
  double duration_s = 0.0;   // 0: until SIGINT/SIGTERM
  std::string summary_file;  // written at the end when set
};

// `shipauto watch`: a live one-line summary of StabilityStatus, WaveEstimate and
// ReturnPlan on a domain, and a short text summary at the end.
int watch_command(const WatchOptions& options);
void add_watch_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
