#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "services/cli/command.hpp"

namespace shipauto::cli {

struct TopicInfo {
  std::string name;
  std::string type;
  std::int64_t count = 0;
  std::int64_t first_ns = 0;  // reception time of the first and last sample
  std::int64_t last_ns = 0;
  std::int64_t writers = 0;
  std::int64_t gaps = -1;  // samples missing by sequence number (-1: not recorded yet, the recorder still runs)
  double rate_hz() const;
};

struct RecordingInfo {
  std::string file;
  std::vector<TopicInfo> topics;
};

// Reads a recording's topics and per-topic statistics (read-only).
Result<RecordingInfo> read_recording_info(const std::string& file);

// `shipauto record-info FILE [--json]`
int record_info_command(const std::string& file, bool json);
void add_record_info_command(CLI::App& app, Action& action);

}  // namespace shipauto::cli
