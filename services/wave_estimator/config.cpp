#include "services/wave_estimator/config.hpp"

#include <set>

#include "common/core/angles.hpp"

namespace shipauto::wave_estimator {

using config::Range;

WaveEstimatorConfig load_wave_estimator_config(const std::string& path) {
  auto doc = config::Document::load(path);
  auto root = doc.root();
  WaveEstimatorConfig c;
  c.common = config::parse_common(root, "wave-estimator");

  auto topics = root.section("topics");
  config::TopicSettings t;
  t.name = "WaveElevation";
  t.depth = 20;
  c.elevation_topic = config::parse_topic(topics, "wave_elevation", t);
  t.name = "OwnShipState";
  t.depth = 5;
  c.own_ship_topic = config::parse_topic(topics, "own_ship_state", t);
  t.name = "WaveEstimate";
  t.depth = 1;
  t.durability = config::Durability::kTransientLocal;
  t.deadline_ms = 1000;
  t.liveliness_lease_ms = 2000;
  c.estimate_topic = config::parse_topic(topics, "wave_estimate", t);

  auto e = root.section("estimator");
  c.vessel_id = e.string("vessel_id", "own");
  if (c.vessel_id.empty()) e.error("vessel_id", "must not be empty");
  c.publish_rate_hz = e.number("publish_rate_hz", 2, Range::closed(0.1, 100), "Hz");
  c.publish_on_sample = e.boolean("publish_on_sample", false);
  auto& s = c.estimator;
  s.window_s = e.number("window_s", s.window_s, Range::closed(5, 3600), "s");
  s.min_cycles = e.number("min_cycles", s.min_cycles, Range::closed(1, 1000), "encounter cycles");
  s.min_period_s = e.number("min_period_s", s.min_period_s, Range::positive(), "s");
  s.max_period_s = e.number("max_period_s", s.max_period_s, Range::positive(), "s");
  if (s.max_period_s <= s.min_period_s) e.error("max_period_s", "must be greater than estimator.min_period_s");
  s.stale_after_s = e.number("stale_after_s", s.stale_after_s, Range::positive(), "s");
  s.gravity_mps2 = e.number("gravity_mps2", s.gravity_mps2, Range::closed(9.7, 9.9), "m/s^2");
  s.aft_end_forward_m = e.number("aft_end_forward_m", s.aft_end_forward_m, Range::any(), "m");
  s.assumed_relative_heading_rad =
      deg_to_rad(e.number("assumed_relative_heading_deg", 0, Range::closed(0, 360), "deg"));
  s.min_wavelength_m = e.number("min_wavelength_m", s.min_wavelength_m, Range::positive(), "m");
  s.max_wavelength_m = e.number("max_wavelength_m", s.max_wavelength_m, Range::positive(), "m");
  if (s.max_wavelength_m <= s.min_wavelength_m) e.error("max_wavelength_m", "must be greater than min_wavelength_m");
  s.dispersion_tolerance = e.number("dispersion_tolerance", s.dispersion_tolerance, Range::closed(0.01, 10), "");
  if (1.0 / c.publish_rate_hz * 1000.0 > c.estimate_topic.deadline_ms && c.estimate_topic.deadline_ms > 0) {
    e.error("publish_rate_hz", "publishing slower than the offered deadline topics.wave_estimate.deadline_ms");
  }

  std::set<std::string> ids;
  for (auto sensor : root.sections("sensors")) {
    wave::SensorGeometry g{sensor.required_string("id"), sensor.number("x_m", 0, Range::any(), "m"),
                           sensor.number("y_m", 0, Range::any(), "m")};
    if (!g.id.empty() && !ids.insert(g.id).second) sensor.error("id", "duplicate sensor id '" + g.id + "'");
    c.sensors.push_back(g);
  }
  if (c.sensors.empty()) {
    root.error("sensors", "at least one wave sensor is required");
  } else if (auto problem = wave::check_configuration(c.estimator, c.sensors)) {
    root.error("sensors", *problem);
  }
  doc.finish();
  return c;
}

}  // namespace shipauto::wave_estimator
