#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/config/common_sections.hpp"

namespace shipauto::recorder {

// One allow or block rule: fnmatch patterns (`*`, `?`, `[...]`) on the topic name and on
// the type name. An explicit `topics:` entry becomes an exact rule (no pattern characters
// interpreted) with optional QoS caps.
struct TopicRule {
  std::string topic = "*";
  std::string type = "*";
  bool exact = false;  // compare literally (entries of `topics:`)
  // Caps for entries of `topics:`; "auto" (empty) follows the writer.
  std::string reliability;  // "", "reliable", "best_effort"
  std::string durability;   // "", "volatile", "transient_local"
  int depth = 0;            // 0: recorder.depth
  bool matches(const std::string& topic_name, const std::string& type_name) const;
};

struct RecorderConfig {
  config::CommonSettings common;
  std::string file;  // resolved relative to the config file
  int flush_interval_ms = 200;
  std::size_t batch_size = 5000;
  double max_buffer_mb = 64;
  double rotate_mb = 0;          // 0: no rotation by size
  double rotate_s = 0;           // 0: no rotation by duration
  int depth = 1000;              // reader KEEP_LAST depth per instance
  std::vector<TopicRule> allow;  // `recorder.allow` followed by the `topics:` entries
  std::vector<TopicRule> block;

  // The allow rule a discovered (topic, type) falls under; nullptr when not recorded
  // (no allow rule matches, or a block rule does).
  const TopicRule* rule_for(const std::string& topic_name, const std::string& type_name) const;
};

// Reads and validates a recorder file; throws config::ConfigError with every problem.
RecorderConfig load_recorder_config(const std::string& path);

}  // namespace shipauto::recorder
