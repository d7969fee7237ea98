#pragma once

#include <string>

#include "common/config/common_sections.hpp"
#include "services/stability_monitor/core/assessment.hpp"
#include "services/stability_monitor/core/restoring_moment.hpp"

namespace shipauto::stability_monitor {

struct StabilityMonitorConfig {
  config::CommonSettings common;
  config::TopicSettings wave_topic, own_ship_topic, status_topic;
  std::string vessel_id = "own";
  double publish_rate_hz = 10;
  // Input-driven mode: every accepted WaveEstimate also triggers an assessment and a
  // StabilityStatus at once, at most one per min_input_interval_ms (0: no limit).
  bool publish_on_input = false;
  double min_input_interval_ms = 0;
  stability::Hull hull{100, 13, 10, 4};  // draft_m: used until OwnShipState brings one
  stability::Water water;
  stability::AssessmentSettings assessment;
};

// Reads and validates a monitor file; throws config::ConfigError with every problem.
StabilityMonitorConfig load_stability_monitor_config(const std::string& path);

}  // namespace shipauto::stability_monitor
