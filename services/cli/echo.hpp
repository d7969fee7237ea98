#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "services/cli/command.hpp"

namespace shipauto::cli {

struct EchoOptions {
  std::string topic;
  std::string from_file;  // the recording (FILE TOPIC or --from FILE); empty: live on `domain_id`
  int domain_id = 0;
  bool json = false;
  std::int64_t count = 0;   // stop after N samples (0: all / until a signal)
  double duration_s = 0.0;  // live only: stop after S seconds (0: until a signal or --count)
};

// Echo's positionals into `options`: one is a live TOPIC (or, with `from` = --from FILE, the
// recording's topic), two are FILE TOPIC (the recording first, as record-info/export/replay
// take it). Returns the problem in words (empty when the arguments are fine).
std::string resolve_echo_arguments(const std::vector<std::string>& positionals, const std::string& from,
                                   EchoOptions& options);

// `shipauto echo TOPIC [--domain N] [--json] [--count N]` and `shipauto echo FILE TOPIC`
// (older form: `shipauto echo --from FILE TOPIC`): one line per sample, JSON (every field,
// enums as names, sequences as arrays, "_topic") or text. Exit 0, 2 (bad arguments, bad
// file, unknown topic or type), 1 (runtime failure).
int echo_command(const EchoOptions& options, std::ostream& out, std::ostream& err);
void add_echo_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
