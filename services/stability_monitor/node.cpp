#include "services/stability_monitor/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <utility>

#include "common/core/angles.hpp"
#include "common/core/finite.hpp"
#include "services/stability_monitor/core/level_decision.hpp"
#include "services/stability_monitor/level_idl.hpp"
#include "services/stability_monitor/validation.hpp"

namespace shipauto::stability_monitor {

namespace {

bool usable(const shipauto::WaveEstimate& w) { return w.status() == shipauto::WAVE_TRACKING; }

}  // namespace

StabilityMonitorNode::StabilityMonitorNode(const StabilityMonitorConfig& config, runtime::RunLoop& loop)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      wave_reader_(participant_, config.wave_topic, runtime::reader_callback(loop, config.publish_on_input)),
      own_reader_(participant_, config.own_ship_topic, runtime::reader_callback(loop, config.publish_on_input)),
      status_writer_(participant_, config.status_topic) {
  spdlog::info("monitoring '{}': hull L={} B={} H={} m; reading {} ({}), {} ({}); publishing {} ({}) at {} Hz",
               config.vessel_id, config.hull.length_m, config.hull.beam_m, config.hull.depth_m, config.wave_topic.name,
               dds::describe(config.wave_topic), config.own_ship_topic.name, dds::describe(config.own_ship_topic),
               config.status_topic.name, dds::describe(config.status_topic), config.publish_rate_hz);
  input_gate_ = runtime::InputGate(config.min_input_interval_ms);
  if (config.publish_on_input) {
    spdlog::info(
        "mode: input-driven (monitor.publish_on_input): an assessment and StabilityStatus for every accepted "
        "{} ({}), in addition to the periodic one at {} Hz",
        config.wave_topic.name, input_gate_.describe(), config.publish_rate_hz);
  } else {
    spdlog::info("mode: periodic: assess and publish at {} Hz (monitor.publish_on_input: false)",
                 config.publish_rate_hz);
  }
}

std::chrono::nanoseconds StabilityMonitorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config_.publish_rate_hz));
}

void StabilityMonitorNode::drop(stability::InputFreshness& input, const check::Rejection& why) {
  input.reject(why.reason);
  if (dropped_.count(why.reason)) {
    spdlog::warn("dropped sample: {} ({} dropped in all, {} not logged since the last line)", why.text(),
                 dropped_.total(), dropped_.suppressed());
  }
}

void StabilityMonitorNode::on_wake() {
  const auto take_wave = [this] {
    wave_reader_.take(
        [this](const shipauto::WaveEstimate& s, const auto& info) { on_wave(s, dds::reception_ns(info)); });
  };
  const auto take_own = [this] {
    own_reader_.take([this](const shipauto::OwnShipState& s, const auto&) { on_own_ship(s); });
  };
  // Input-driven: OwnShipState first, so that the assessment of a WaveEstimate uses the newest
  // heel. Periodic: the order of old (it decides which rejection the rate-limited log names first).
  if (config_.publish_on_input) {
    take_own();
    take_wave();
  } else {
    take_wave();
    take_own();
  }
}

void StabilityMonitorNode::on_wave(const shipauto::WaveEstimate& s, StampNs received_ns) {
  // A well-formed vessel_id of another ship is ignored without counting.
  if (!check::id("WaveEstimate", "vessel_id", s.vessel_id(), true) && s.vessel_id() != config_.vessel_id) return;
  if (auto why = validate(s, utc_now_ns())) return drop(wave_fresh_, *why);
  wave_ = s;
  wave_fresh_.accept(wave_reader_.counters().deadline_missed.load(), std::chrono::steady_clock::now());
  if (config_.publish_on_input) on_input(received_ns);
}

void StabilityMonitorNode::on_input(StampNs received_ns) {
  // A skipped one: the periodic status (or the next input after the interval) uses this sample.
  if (!input_gate_.pass(std::chrono::steady_clock::now())) return;
  assess_and_publish();
  processing_.record(utc_now_ns() - received_ns);
}

void StabilityMonitorNode::on_own_ship(const shipauto::OwnShipState& s) {
  if (!check::id("OwnShipState", "vessel_id", s.vessel_id(), true) && s.vessel_id() != config_.vessel_id) return;
  if (auto why = validate(s, utc_now_ns(), config_.hull.depth_m)) return drop(own_fresh_, *why);
  own_ = s;
  own_fresh_.accept(own_reader_.counters().deadline_missed.load(), std::chrono::steady_clock::now());
}

void StabilityMonitorNode::on_tick() { assess_and_publish(); }

void StabilityMonitorNode::assess_and_publish() {
  const StampNs now = utc_now_ns();
  const auto steady_now = std::chrono::steady_clock::now();
  const auto max_age = [](const config::TopicSettings& t) {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(t.deadline_ms * 1e6));
  };
  const stability::InputState wave_input = wave_fresh_.state(
      config_.wave_topic.name, wave_reader_.counters().deadline_missed.load(), steady_now, max_age(config_.wave_topic));
  const stability::InputState own_input =
      own_fresh_.state(config_.own_ship_topic.name, own_reader_.counters().deadline_missed.load(), steady_now,
                       max_age(config_.own_ship_topic));

  stability::Hull hull = config_.hull;
  double heel_rad = 0.0;
  if (own_) {
    hull.draft_m = own_->draft_m();
    heel_rad = deg_to_rad(own_->heel_deg());
  }
  // Without a usable estimate the assessment is made in calm water; decide_level() says so.
  const bool wave_usable = wave_ && usable(*wave_);
  stability::WaveState wave = stability::kCalmWater;
  double since_stamp_s = 0.0;
  if (wave_usable) {
    // The estimator's measured ω_e; without one, deep-water dispersion at own ship's speed.
    const double q = deg_to_rad(wave_->relative_heading_deg());
    const double omega_e = wave_->encounter_frequency_radps() != 0.0
                               ? wave_->encounter_frequency_radps()
                               : stability::encounter_frequency(wave_->wavelength_m(), own_ ? own_->speed_mps() : 0.0,
                                                                q, config_.water.gravity_mps2);
    wave = stability::WaveState{wave_->amplitude_m(), wave_->wavelength_m(), q, wave_->phase_rad(), omega_e};
    since_stamp_s = ns_to_s(now - wave_->stamp_ns());
  }
  stability::Assessment a =
      stability::assess(hull, heel_rad, wave, since_stamp_s, config_.assessment, config_.water, &assess_cache_);

  stability::LevelInputs in;
  in.assessed_level = a.level;
  in.assessed_reason = std::move(a.reason);
  in.wave = !wave_        ? stability::WaveUse::kNoneYet
            : wave_usable ? stability::WaveUse::kUsable
                          : stability::WaveUse::kNotUsable;
  if (in.wave == stability::WaveUse::kNotUsable) in.wave_not_usable_reason = wave_->reason();
  in.wave_input = wave_input;
  in.own_ship_input = own_input;
  const stability::LevelDecision d = stability::decide_level(in);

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
  if (d.inputs_fresh != last_fresh_) {
    d.inputs_fresh ? spdlog::info("inputs fresh again") : spdlog::warn("inputs not fresh: {}", d.stale);
    last_fresh_ = d.inputs_fresh;
  }
  const shipauto::StabilityLevel level = to_idl(d.level);
  if (level != last_.level()) {
    spdlog::info("level {} -> {}: {}", level_name(last_.level()), level_name(level), d.reason);
  }
  out.level(level);
  out.inputs_fresh(d.inputs_fresh);
  out.reason(d.reason);
  status_writer_.write(out);
  last_ = out;
}

void StabilityMonitorNode::on_stop() {
  if (dropped_.total() > 0) spdlog::info("samples dropped by reason: {}", dropped_.breakdown());
  if (config_.publish_on_input) {
    spdlog::info(
        "input-driven statuses: {} written, {} skipped (monitor.min_input_interval_ms {} ms); WaveEstimate "
        "received -> status written: {}; sweeps over phase: {} computed, {} reused",
        input_gate_.passed(), input_gate_.skipped(), config_.min_input_interval_ms, processing_.describe(),
        assess_cache_.misses(), assess_cache_.hits());
  }
}

std::string StabilityMonitorNode::status() const {
  if (status_writer_.written() == 0) return "starting: no status published yet";
  return fmt::format(
      "{} heel {:.1f} deg: M_x {:.4g} N·m, min {:.4g}, calm {:.4g} ({:.1f} % reduction), inputs {}; "
      "{} statuses written{}, {}",
      level_name(last_.level()), last_.heel_deg(), last_.restoring_moment_Nm(), last_.restoring_moment_min_Nm(),
      last_.restoring_moment_calm_Nm(), last_.reduction_pct(), last_.inputs_fresh() ? "fresh" : "STALE",
      status_writer_.written(),
      config_.publish_on_input
          ? fmt::format(" ({} on input, {} skipped by min_input_interval_ms; WaveEstimate received "
                        "-> status written: {})",
                        input_gate_.passed(), input_gate_.skipped(), processing_.describe())
          : std::string(),
      dropped_.summary() + runtime::rejected_by_readers(wave_reader_.counters().samples_rejected +
                                                        own_reader_.counters().samples_rejected));
}

}  // namespace shipauto::stability_monitor
