#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <iosfwd>
#include <string>

#include "services/cli/command.hpp"
#include "services/cli/echo.hpp"

namespace shipauto::cli {

// `shipauto topic list [--domain N] [--wait S] [--settle S] [--json]`: every topic of the
// domain's other participants with its type and its numbers of writers and readers, from
// Fast DDS's discovery. It waits until nothing was discovered, changed or removed for
// `settle_s` or until `wait_s` passed, whichever comes first, then prints.
struct TopicListOptions {
  int domain_id = EchoOptions{}.domain_id;  // the same default as echo and watch
  double wait_s = 5.0;
  double settle_s = 1.0;
  bool json = false;
};

// `shipauto topic hz TOPIC [--domain N] [--window N] [--duration S] [--json]`: the receive
// rate of any topic (a raw reader of the type its first discovered writer announces), once
// a second.
struct TopicHzOptions {
  std::string topic;
  int domain_id = EchoOptions{}.domain_id;
  std::size_t window = 10000;  // periods in the statistics
  double duration_s = 0.0;     // 0: until SIGINT/SIGTERM
  bool json = false;
};

// Exit 0 (also when stopped by SIGINT/SIGTERM), 2 bad arguments, 1 runtime failure (the DDS
// participant or reader cannot be created).
int topic_list_command(const TopicListOptions& options, std::ostream& out, std::ostream& err);
int topic_hz_command(const TopicHzOptions& options, std::ostream& out, std::ostream& err);
void add_topic_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
