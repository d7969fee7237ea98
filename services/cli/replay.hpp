#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "services/cli/command.hpp"

namespace shipauto::cli {

struct ReplayOptions {
  std::string file;
  std::string rate = "1";   // speed factor: 2 twice as fast; 0 or "max": as fast as possible
  std::string topics;       // comma-separated topic names; empty: every topic
  bool loop = false;        // start again at the end, until SIGINT/SIGTERM
  int domain_id = -1;       // -1: the recording's meta domain_id (0 if it has none)
  double wait_s = 2.0;      // longest wait for every writer to match a reader before the first sample
  double progress_s = 2.0;  // seconds between progress lines
};

// The speed factor of --rate: a number >= 0 or "max"; 0 means as fast as possible.
std::optional<double> parse_rate(const std::string& text);
// "A, B" -> {"A", "B"} (blanks trimmed, empty entries dropped).
std::vector<std::string> split_topic_list(const std::string& text);

// `shipauto replay FILE [--rate X] [--topics A,B] [--loop] [--domain N] [--wait S]`:
// republishes the recorded payloads byte-exact with the recorded timing. Exit 0 at the
// end or on SIGINT/SIGTERM, 2 on a bad file or arguments, 1 on a DDS failure.
int replay_command(const ReplayOptions& options, std::ostream& out, std::ostream& err);
void add_replay_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
