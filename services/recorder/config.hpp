#pragma once

#include <string>
#include <vector>

#include "common/config/common_sections.hpp"

namespace shipauto::recorder {

struct RecordedTopic {
  config::TopicSettings settings;  // name, reliability, durability, depth (reader history)
  std::string type_name;
  bool keyed = true;
};

struct RecorderConfig {
  config::CommonSettings common;
  std::string file;                 // resolved relative to the config file
  int flush_interval_ms = 200;
  std::size_t batch_size = 5000;
  double max_buffer_mb = 64;
  std::vector<RecordedTopic> topics;
};

// Reads and validates a recorder file; throws config::ConfigError with every problem.
RecorderConfig load_recorder_config(const std::string& path);

}  // namespace shipauto::recorder
