#pragma once

#include <string>
#include <vector>

#include "common/config/common_sections.hpp"
#include "services/wave_estimator/core/wave_estimator.hpp"

namespace shipauto::wave_estimator {

struct WaveEstimatorConfig {
  config::CommonSettings common;
  config::TopicSettings elevation_topic, own_ship_topic, estimate_topic;
  std::string vessel_id = "own";
  double publish_rate_hz = 2;
  // Input-driven mode: every accepted WaveElevation sample also gives a WaveEstimate at once,
  // from the latest fit with its phase carried to the sample's stamp (no refit).
  bool publish_on_sample = false;
  wave::EstimatorSettings estimator;
  std::vector<wave::SensorGeometry> sensors;
};

// Reads and validates an estimator file; throws config::ConfigError with every problem.
WaveEstimatorConfig load_wave_estimator_config(const std::string& path);

}  // namespace shipauto::wave_estimator
