#include "services/simulator/config.hpp"

#include <cmath>
#include <set>

namespace shipauto::simulator {

using config::Range;

SimulatorConfig load_simulator_config(const std::string& path) {
  auto doc = config::Document::load(path);
  auto root = doc.root();
  SimulatorConfig c;
  c.common = config::parse_common(root, "simulator");

  auto topics = root.section("topics");
  config::TopicSettings sensor;
  sensor.reliability = config::Reliability::kReliable;
  sensor.depth = 5;
  c.own_ship_topic = sensor;
  c.own_ship_topic.name = "OwnShipState";
  c.own_ship_topic.deadline_ms = 200;  // offered; the stability monitor requests 500 ms
  c.own_ship_topic = config::parse_topic(topics, "own_ship_state", c.own_ship_topic);
  c.wave_topic = sensor;
  c.wave_topic.name = "WaveElevation";
  c.wave_topic.depth = 20;
  c.wave_topic = config::parse_topic(topics, "wave_elevation", c.wave_topic);
  c.target_topic = sensor;
  c.target_topic.name = "TargetTrack";
  c.target_topic = config::parse_topic(topics, "target_track", c.target_topic);
  c.track_topic.name = "ProgrammedTrack";
  c.track_topic.durability = config::Durability::kTransientLocal;
  c.track_topic = config::parse_topic(topics, "programmed_track", c.track_topic);

  auto sim = root.section("simulation");
  c.time_step_s = sim.number("time_step_s", 0.1, Range::closed(0.001, 10), "s");
  c.own_ship_rate_hz = sim.number("own_ship_rate_hz", 10, Range::closed(0.01, 1000), "Hz");
  c.target_rate_hz = sim.number("target_rate_hz", 1, Range::closed(0.01, 1000), "Hz");
  c.track_rate_hz = sim.number("track_rate_hz", 0.5, Range::closed(0.001, 100), "Hz");
  c.seed = static_cast<unsigned>(sim.integer("seed", 1, 0, 4294967295LL));
  if (c.own_ship_topic.deadline_ms > 0 && 1000.0 / c.own_ship_rate_hz > c.own_ship_topic.deadline_ms) {
    sim.error("own_ship_rate_hz", "publishing slower than the offered deadline topics.own_ship_state.deadline_ms");
  }

  auto own = root.section("own_ship");
  c.vessel_id = own.string("vessel_id", "own");
  if (c.vessel_id.empty()) own.error("vessel_id", "must not be empty");
  c.x_m = own.number("x_m", 0, Range::any(), "m");
  c.y_m = own.number("y_m", 0, Range::any(), "m");
  c.course_deg = own.number("course_deg", 0, Range::closed(0, 360), "deg");
  c.speed_mps = own.number("speed_mps", 7.5, Range::closed(0, 30), "m/s");
  c.rate_of_turn_dps = own.number("rate_of_turn_dps", 0, Range::closed(-10, 10), "deg/s");
  c.draft_m = own.number("draft_m", 4, Range::positive(), "m");
  auto roll = own.section("roll");
  c.heel_mean_deg = roll.number("mean_deg", 0, Range::closed(-60, 60), "deg");
  c.heel_amplitude_deg = roll.number("amplitude_deg", 0, Range::closed(0, 45), "deg");
  c.roll_period_s = roll.number("period_s", 12, Range::positive(), "s");
  if (std::abs(c.heel_mean_deg) + c.heel_amplitude_deg >= 90) {
    roll.error("amplitude_deg", "|mean_deg| + amplitude_deg must stay below 90 deg");
  }

  auto wave = root.section("wave");
  c.wave_amplitude_m = wave.number("amplitude_m", 0, Range::closed(0, 30), "m");
  c.wavelength_m = wave.number("wavelength_m", 100, Range::closed(1, 2000), "m");
  c.wave_from_deg = wave.number("from_direction_deg", 0, Range::closed(0, 360), "deg");
  c.wave_phase_deg = wave.number("phase_deg", 0, Range::closed(-360, 360), "deg");
  c.noise_std_m = wave.number("noise_std_m", 0, Range::closed(0, 10), "m");

  std::set<std::string> ids;
  for (auto s : root.sections("sensors")) {
    SensorConfig sc{s.required_string("id"), s.number("x_m", 0, Range::any(), "m"),
                    s.number("y_m", 0, Range::any(), "m")};
    if (!sc.id.empty() && !ids.insert(sc.id).second) s.error("id", "duplicate sensor id '" + sc.id + "'");
    c.sensors.push_back(sc);
  }
  if (c.sensors.empty()) root.error("sensors", "at least one wave sensor is required");

  ids.clear();
  for (auto t : root.sections("targets")) {
    TargetConfig tc;
    tc.id = t.required_string("id");
    tc.x_m = t.required_number("x_m", Range::any(), "m");
    tc.y_m = t.required_number("y_m", Range::any(), "m");
    tc.course_deg = t.number("course_deg", 0, Range::closed(0, 360), "deg");
    tc.speed_mps = t.number("speed_mps", 0, Range::closed(0, 40), "m/s");
    tc.rate_of_turn_dps = t.number("rate_of_turn_dps", 0, Range::closed(-10, 10), "deg/s");
    if (t.has("programmed_track")) {
      auto tt = t.section("programmed_track");
      tc.has_track = true;
      tc.track_x_m = tt.required_number("x_m", Range::any(), "m");
      tc.track_y_m = tt.required_number("y_m", Range::any(), "m");
      tc.track_course_deg = tt.required_number("course_deg", Range::closed(0, 360), "deg");
    }
    if (!tc.id.empty() && !ids.insert(tc.id).second) t.error("id", "duplicate target id '" + tc.id + "'");
    c.targets.push_back(tc);
  }

  auto track = root.section("programmed_track");
  c.track_x_m = track.number("x_m", 0, Range::any(), "m");
  c.track_y_m = track.number("y_m", 0, Range::any(), "m");
  c.track_course_deg = track.number("course_deg", 0, Range::closed(0, 360), "deg");

  doc.finish();
  return c;
}

}  // namespace shipauto::simulator
