#include "services/simulator/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/core/angles.hpp"

namespace shipauto::simulator {

SimulatorNode::SimulatorNode(const SimulatorConfig& config, runtime::RunLoop&)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      own_writer_(participant_, config.own_ship_topic),
      wave_writer_(participant_, config.wave_topic),
      target_writer_(participant_, config.target_topic),
      track_writer_(participant_, config.track_topic),
      rng_(config.seed),
      noise_(0.0, config.noise_std_m > 0 ? config.noise_std_m : 1.0),
      start_stamp_ns_(utc_now_ns()),
      start_(std::chrono::steady_clock::now()) {
  wave_ = sim::RegularWave{config.wave_amplitude_m, config.wavelength_m, deg_to_rad(config.wave_from_deg),
                           deg_to_rad(config.wave_phase_deg)};
  roll_ =
      sim::RollMotion{deg_to_rad(config.heel_mean_deg), deg_to_rad(config.heel_amplitude_deg), config.roll_period_s};
  own_ = sim::ShipMotion{config.x_m, config.y_m, deg_to_rad(config.course_deg), config.speed_mps,
                         deg_to_rad(config.rate_of_turn_dps)};
  for (const auto& t : config.targets) {
    targets_.push_back(
        sim::ShipMotion{t.x_m, t.y_m, deg_to_rad(t.course_deg), t.speed_mps, deg_to_rad(t.rate_of_turn_dps)});
  }
  spdlog::info(
      "simulating own ship '{}' at {:.1f} m/s on {:.1f} deg, {} target(s), {} wave sensor(s); "
      "wave A={:.2f} m, lambda={:.1f} m from {:.1f} deg, noise {:.3f} m",
      config.vessel_id, config.speed_mps, config.course_deg, targets_.size(), config.sensors.size(),
      config.wave_amplitude_m, config.wavelength_m, config.wave_from_deg, config.noise_std_m);
  spdlog::info("publishing {} ({}), {} ({}), {} ({}), {} ({})", config.own_ship_topic.name,
               dds::describe(config.own_ship_topic), config.wave_topic.name, dds::describe(config.wave_topic),
               config.target_topic.name, dds::describe(config.target_topic), config.track_topic.name,
               dds::describe(config.track_topic));
}

std::chrono::nanoseconds SimulatorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(config_.time_step_s * 1e9));
}

void SimulatorNode::on_tick() {
  // Real time: run every step that is due by the clock (at most a second's worth after a
  // stall, so a paused process does not burst).
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::int64_t due = static_cast<std::int64_t>(elapsed_s / config_.time_step_s) + 1;
  const std::int64_t max_burst = static_cast<std::int64_t>(1.0 / config_.time_step_s) + 1;
  if (due - steps_ > max_burst) steps_ = due - max_burst;
  while (steps_ < due) step();
}

void SimulatorNode::step() {
  const double t_s = static_cast<double>(steps_) * config_.time_step_s;
  const StampNs stamp = start_stamp_ns_ + s_to_ns(t_s);
  publish_waves(stamp);
  if (t_s + 1e-9 >= next_own_s_) {
    publish_own_ship(stamp);
    next_own_s_ += 1.0 / config_.own_ship_rate_hz;
  }
  if (t_s + 1e-9 >= next_target_s_) {
    publish_targets(stamp);
    next_target_s_ += 1.0 / config_.target_rate_hz;
  }
  if (t_s + 1e-9 >= next_track_s_) {
    publish_track(stamp);
    next_track_s_ += 1.0 / config_.track_rate_hz;
  }
  own_ = sim::advance(own_, config_.time_step_s);
  for (auto& t : targets_) t = sim::advance(t, config_.time_step_s);
  ++steps_;
}

void SimulatorNode::publish_own_ship(StampNs stamp) {
  const double t_s = static_cast<double>(steps_) * config_.time_step_s;
  shipauto::OwnShipState s;
  s.vessel_id(config_.vessel_id);
  s.stamp_ns(stamp);
  s.x_m(own_.east_m);
  s.y_m(own_.north_m);
  s.course_deg(rad_to_deg(own_.course_rad));
  s.heading_deg(rad_to_deg(own_.course_rad));
  s.speed_mps(own_.speed_mps);
  s.rate_of_turn_dps(rad_to_deg(own_.rate_of_turn_radps));
  s.heel_deg(rad_to_deg(sim::heel_at(roll_, t_s)));
  s.draft_m(config_.draft_m);
  own_writer_.write(s);
}

void SimulatorNode::publish_waves(StampNs stamp) {
  const double t_s = static_cast<double>(steps_) * config_.time_step_s;
  const sim::Pose pose = sim::pose_of(own_);
  for (const auto& sensor : config_.sensors) {
    double zeta = sim::elevation_at_hull_point(wave_, pose, sim::HullPoint{sensor.x_m, sensor.y_m}, t_s);
    if (config_.noise_std_m > 0) zeta += noise_(rng_);
    shipauto::WaveElevation w;
    w.sensor_id(sensor.id);
    w.vessel_id(config_.vessel_id);
    w.stamp_ns(stamp);
    w.elevation_m(zeta);
    w.sensor_x_m(sensor.x_m);
    w.sensor_y_m(sensor.y_m);
    wave_writer_.write(w);
  }
}

void SimulatorNode::publish_targets(StampNs stamp) {
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    const auto& t = targets_[i];
    shipauto::TargetTrack s;
    s.target_id(config_.targets[i].id);
    s.stamp_ns(stamp);
    s.x_m(t.east_m);
    s.y_m(t.north_m);
    s.course_deg(rad_to_deg(t.course_rad));
    s.speed_mps(t.speed_mps);
    s.rate_of_turn_dps(rad_to_deg(t.rate_of_turn_radps));
    target_writer_.write(s);
  }
}

void SimulatorNode::publish_track(StampNs stamp) {
  const auto write = [&](const std::string& vessel_id, double x_m, double y_m, double course_deg) {
    shipauto::ProgrammedTrack s;
    s.vessel_id(vessel_id);
    s.stamp_ns(stamp);
    s.x_m(x_m);
    s.y_m(y_m);
    s.course_deg(course_deg);
    track_writer_.write(s);
  };
  write(config_.vessel_id, config_.track_x_m, config_.track_y_m, config_.track_course_deg);
  // The targets' own programmed tracks, where the scenario gives them (vessel_id = target id).
  for (const auto& t : config_.targets) {
    if (t.has_track) write(t.id, t.track_x_m, t.track_y_m, t.track_course_deg);
  }
}

std::string SimulatorNode::status() const {
  const double t_s = static_cast<double>(steps_) * config_.time_step_s;
  return fmt::format(
      "t={:.1f} s own=({:.0f}, {:.0f}) m course {:.1f} deg; written: {} own, {} wave, {} target, "
      "{} track; readers: {} own, {} wave",
      t_s, own_.east_m, own_.north_m, rad_to_deg(own_.course_rad), own_writer_.written(), wave_writer_.written(),
      target_writer_.written(), track_writer_.written(), own_writer_.counters().matched_readers.load(),
      wave_writer_.counters().matched_readers.load());
}

}  // namespace shipauto::simulator
