#include "services/stability_monitor/config.hpp"

#include "common/core/angles.hpp"

namespace shipauto::stability_monitor {

using config::Range;

StabilityMonitorConfig load_stability_monitor_config(const std::string& path) {
  auto doc = config::Document::load(path);
  auto root = doc.root();
  StabilityMonitorConfig c;
  c.common = config::parse_common(root, "stability-monitor");

  auto topics = root.section("topics");
  config::TopicSettings t;
  t.name = "WaveEstimate";
  t.durability = config::Durability::kTransientLocal;
  t.deadline_ms = 1000;
  c.wave_topic = config::parse_topic(topics, "wave_estimate", t);
  t = {};
  t.name = "OwnShipState";
  t.depth = 5;
  t.deadline_ms = 500;
  c.own_ship_topic = config::parse_topic(topics, "own_ship_state", t);
  t = {};
  t.name = "StabilityStatus";
  t.durability = config::Durability::kTransientLocal;
  t.deadline_ms = 1000;
  t.liveliness_lease_ms = 2000;
  c.status_topic = config::parse_topic(topics, "stability_status", t);

  auto m = root.section("monitor");
  c.vessel_id = m.string("vessel_id", "own");
  if (c.vessel_id.empty()) m.error("vessel_id", "must not be empty");
  c.publish_rate_hz = m.number("publish_rate_hz", 10, Range::closed(0.1, 1000), "Hz");
  if (c.status_topic.deadline_ms > 0 && 1000.0 / c.publish_rate_hz > c.status_topic.deadline_ms) {
    m.error("publish_rate_hz", "publishing slower than the offered deadline topics.stability_status.deadline_ms");
  }
  c.publish_on_input = m.boolean("publish_on_input", false);
  c.min_input_interval_ms = m.number("min_input_interval_ms", 0, Range::closed(0, 10000), "ms");
  auto& a = c.assessment;
  std::vector<double> heels_deg = m.numbers("reference_heels_deg", {10, 20, 30}, Range{0, 90, true, true}, "deg");
  a.reference_heels_rad.clear();
  for (double h : heels_deg) a.reference_heels_rad.push_back(deg_to_rad(h));
  a.caution_reduction_pct = m.number("caution_reduction_pct", a.caution_reduction_pct, Range::closed(0, 100), "%");
  a.warning_reduction_pct = m.number("warning_reduction_pct", a.warning_reduction_pct, Range::closed(0, 100), "%");
  a.alarm_reduction_pct = m.number("alarm_reduction_pct", a.alarm_reduction_pct, Range::closed(0, 100), "%");
  if (!(a.caution_reduction_pct <= a.warning_reduction_pct && a.warning_reduction_pct <= a.alarm_reduction_pct)) {
    m.error("warning_reduction_pct", "thresholds must satisfy caution <= warning <= alarm");
  }
  a.alarm_min_moment_Nm = m.number("alarm_min_moment_Nm", a.alarm_min_moment_Nm, Range::any(), "N·m");
  a.min_abs_cos_heading = m.number("min_abs_cos_heading", a.min_abs_cos_heading, Range{0, 1, true, false}, "");

  auto ship = root.section("ship");
  c.hull.length_m = ship.number("length_m", 100, Range::positive(), "m");
  c.hull.beam_m = ship.number("beam_m", 13, Range::positive(), "m");
  c.hull.depth_m = ship.number("depth_m", 10, Range::positive(), "m");
  c.hull.draft_m = ship.number("draft_m", 4, Range::positive(), "m");
  if (c.hull.draft_m >= c.hull.depth_m) ship.error("draft_m", "must be less than ship.depth_m");

  auto water = root.section("water");
  c.water.density_kgpm3 = water.number("density_kgpm3", 1025, Range::closed(900, 1100), "kg/m^3");
  c.water.gravity_mps2 = water.number("gravity_mps2", 9.81, Range::closed(9.7, 9.9), "m/s^2");
  doc.finish();
  return c;
}

}  // namespace shipauto::stability_monitor
