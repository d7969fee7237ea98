#include "services/stability_monitor/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/core/angles.hpp"
#include "common/core/finite.hpp"

namespace shipauto::stability_monitor {

namespace {

shipauto::StabilityLevel to_idl(stability::Level level) {
  switch (level) {
    case stability::Level::kNormal: return shipauto::STABILITY_NORMAL;
    case stability::Level::kCaution: return shipauto::STABILITY_CAUTION;
    case stability::Level::kWarning: return shipauto::STABILITY_WARNING;
    case stability::Level::kAlarm: return shipauto::STABILITY_ALARM;
  }
  return shipauto::STABILITY_ALARM;
}

const char* level_name(shipauto::StabilityLevel level) {
  switch (level) {
    case shipauto::STABILITY_NORMAL: return "NORMAL";
    case shipauto::STABILITY_CAUTION: return "CAUTION";
    case shipauto::STABILITY_WARNING: return "WARNING";
    case shipauto::STABILITY_ALARM: return "ALARM";
  }
  return "?";
}

bool usable(const shipauto::WaveEstimate& w) {
  return w.status() == shipauto::WAVE_TRACKING;
}

}  // namespace

StabilityMonitorNode::StabilityMonitorNode(const StabilityMonitorConfig& config, runtime::RunLoop& loop)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      wave_reader_(participant_, config.wave_topic, [&loop] { loop.wake(); }),
      own_reader_(participant_, config.own_ship_topic, [&loop] { loop.wake(); }),
      status_writer_(participant_, config.status_topic) {
  spdlog::info("monitoring '{}': hull L={} B={} H={} m; reading {} ({}), {} ({}); publishing {} ({}) at {} Hz",
               config.vessel_id, config.hull.length_m, config.hull.beam_m, config.hull.depth_m,
               config.wave_topic.name, dds::describe(config.wave_topic), config.own_ship_topic.name,
               dds::describe(config.own_ship_topic), config.status_topic.name, dds::describe(config.status_topic),
               config.publish_rate_hz);
}

std::chrono::nanoseconds StabilityMonitorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config_.publish_rate_hz));
}

void StabilityMonitorNode::drop(const std::string& what) {
  if (dropped_.count()) {
    spdlog::warn("dropped sample: {} ({} dropped in all, {} not logged since the last line)", what,
                 dropped_.total(), dropped_.suppressed());
  }
}

void StabilityMonitorNode::on_wake() {
  wave_reader_.take([this](const shipauto::WaveEstimate& s, const auto&) { on_wave(s); });
  own_reader_.take([this](const shipauto::OwnShipState& s, const auto&) { on_own_ship(s); });
}

void StabilityMonitorNode::on_wave(const shipauto::WaveEstimate& s) {
  if (s.vessel_id() != config_.vessel_id) return;
  if (!all_finite({s.amplitude_m(), s.wavelength_m(), s.phase_rad(), s.encounter_period_s(),
                   s.encounter_frequency_radps(), s.relative_heading_deg(), s.quality()})) {
    return drop("WaveEstimate with a non-finite field");
  }
  if (s.status() > shipauto::WAVE_LOST) return drop(fmt::format("WaveEstimate with unknown status {}", int(s.status())));
  if (usable(s)) {
    if (s.wavelength_m() <= 0) return drop(fmt::format("WaveEstimate with wavelength {} m", s.wavelength_m()));
    if (s.amplitude_m() < 0 || s.amplitude_m() > 50) {
      return drop(fmt::format("WaveEstimate with amplitude {} m", s.amplitude_m()));
    }
    if (s.encounter_period_s() < 0) {
      return drop(fmt::format("WaveEstimate with encounter period {} s", s.encounter_period_s()));
    }
  }
  wave_ = s;
  wave_fresh_.received = true;
  wave_fresh_.deadline_missed_seen = wave_reader_.counters().deadline_missed.load();
}

void StabilityMonitorNode::on_own_ship(const shipauto::OwnShipState& s) {
  if (s.vessel_id() != config_.vessel_id) return;
  if (!all_finite({s.heel_deg(), s.draft_m(), s.speed_mps()})) return drop("OwnShipState with a non-finite field");
  if (std::abs(s.heel_deg()) >= 90) return drop(fmt::format("OwnShipState with heel {} deg", s.heel_deg()));
  if (s.draft_m() <= 0 || s.draft_m() >= config_.hull.depth_m) {
    return drop(fmt::format("OwnShipState with draft {} m (hull depth {} m)", s.draft_m(), config_.hull.depth_m));
  }
  own_ = s;
  own_fresh_.received = true;
  own_fresh_.deadline_missed_seen = own_reader_.counters().deadline_missed.load();
}

void StabilityMonitorNode::on_tick() {
  const StampNs now = utc_now_ns();
  const bool wave_fresh = wave_fresh_.fresh(wave_reader_.counters().deadline_missed.load());
  const bool own_fresh = own_fresh_.fresh(own_reader_.counters().deadline_missed.load());

  stability::Hull hull = config_.hull;
  double heel_rad = 0.0;
  if (own_) {
    hull.draft_m = own_->draft_m();
    heel_rad = deg_to_rad(own_->heel_deg());
  }
  stability::WaveState wave{0.0, 100.0, 0.0, 0.0, 0.0};
  double since_stamp_s = 0.0;
  std::string wave_note;
  if (wave_ && usable(*wave_)) {
    // The estimator's measured ω_e; without one, deep-water dispersion at own ship's speed.
    const double q = deg_to_rad(wave_->relative_heading_deg());
    const double omega_e = wave_->encounter_frequency_radps() != 0.0
                               ? wave_->encounter_frequency_radps()
                               : stability::encounter_frequency(wave_->wavelength_m(), own_ ? own_->speed_mps() : 0.0, q,
                                                                config_.water.gravity_mps2);
    wave = stability::WaveState{wave_->amplitude_m(), wave_->wavelength_m(), q, wave_->phase_rad(), omega_e};
    since_stamp_s = ns_to_s(now - wave_->stamp_ns());
  } else {
    wave_note = wave_ ? fmt::format("no usable wave estimate ({}): assessed in calm water",
                                    wave_->reason().empty() ? "estimator not tracking" : wave_->reason())
                      : "no wave estimate yet: assessed in calm water";
  }
  const stability::Assessment a = stability::assess(hull, heel_rad, wave, since_stamp_s, config_.assessment, config_.water);

  shipauto::StabilityStatus out;
  out.vessel_id(config_.vessel_id);
  out.stamp_ns(now);
  out.source_stamp_ns(wave_ ? wave_->source_stamp_ns() : 0);
  out.heel_deg(rad_to_deg(heel_rad));
  out.restoring_moment_Nm(a.moment_now_Nm);
  out.restoring_moment_min_Nm(a.moment_min_Nm);
  out.restoring_moment_calm_Nm(a.moment_calm_Nm);
  out.reduction_pct(std::isfinite(a.reduction_pct) ? a.reduction_pct : 0.0);
  for (const auto& r : a.reference) {
    out.reference_heel_deg().push_back(rad_to_deg(r.heel_rad));
    out.reference_moment_min_Nm().push_back(r.moment_min_Nm);
    out.reference_reduction_pct().push_back(std::isfinite(r.reduction_pct) ? r.reduction_pct : 0.0);
  }
  shipauto::StabilityLevel level = to_idl(a.level);
  std::string reason = a.reason;
  if (!wave_note.empty()) {
    reason = wave_note + "; " + reason;
    level = std::max(level, shipauto::STABILITY_CAUTION);
  }
  std::string stale;
  if (!wave_fresh) stale += config_.wave_topic.name + (wave_fresh_.received ? "" : " (never received)");
  if (!own_fresh) {
    stale += (stale.empty() ? "" : " and ") + config_.own_ship_topic.name + (own_fresh_.received ? "" : " (never received)");
  }
  if (!stale.empty()) {
    reason = "stale input: " + stale + "; " + reason;
    level = std::max(level, shipauto::STABILITY_CAUTION);
  }
  const bool fresh = stale.empty();
  if (fresh != last_fresh_) {
    fresh ? spdlog::info("inputs fresh again") : spdlog::warn("inputs not fresh: {}", stale);
    last_fresh_ = fresh;
  }
  if (level != last_.level()) spdlog::info("level {} -> {}: {}", level_name(last_.level()), level_name(level), reason);
  out.level(level);
  out.inputs_fresh(fresh);
  out.reason(reason);
  status_writer_.write(out);
  last_ = out;
}

std::string StabilityMonitorNode::status() const {
  if (status_writer_.written() == 0) return "starting: no status published yet";
  return fmt::format("{} heel {:.1f} deg: M_x {:.4g} N·m, min {:.4g}, calm {:.4g} ({:.1f} % reduction), inputs {}; "
                     "{} statuses written, {} samples dropped",
                     level_name(last_.level()), last_.heel_deg(), last_.restoring_moment_Nm(),
                     last_.restoring_moment_min_Nm(), last_.restoring_moment_calm_Nm(), last_.reduction_pct(),
                     last_.inputs_fresh() ? "fresh" : "STALE", status_writer_.written(), dropped_.total());
}

}  // namespace shipauto::stability_monitor
