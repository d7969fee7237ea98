#include "services/wave_estimator/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/core/angles.hpp"
#include "common/core/finite.hpp"
#include "services/wave_estimator/core/phase_advance.hpp"
#include "services/wave_estimator/status_idl.hpp"
#include "services/wave_estimator/validation.hpp"

namespace shipauto::wave_estimator {

namespace {
double or_zero(double v) { return std::isfinite(v) ? v : 0.0; }
}  // namespace

WaveEstimatorNode::WaveEstimatorNode(const WaveEstimatorConfig& config, runtime::RunLoop& loop)
    : config_(config),
      estimator_(config.estimator, config.sensors),
      participant_(config.common.dds, config.common.service.name),
      elevation_reader_(participant_, config.elevation_topic, runtime::reader_callback(loop, config.publish_on_sample)),
      own_reader_(participant_, config.own_ship_topic, runtime::reader_callback(loop, config.publish_on_sample)),
      estimate_writer_(participant_, config.estimate_topic),
      fit_worker_([&loop] { loop.wake(); }) {
  for (std::size_t i = 0; i < config.sensors.size(); ++i) sensor_index_[config.sensors[i].id] = i;
  last_stamp_ns_.assign(config.sensors.size(), 0);
  spdlog::info(
      "estimating the wave of '{}' from {} sensor(s), window {:.0f} s; reading {} ({}), {} ({}); "
      "publishing {} ({}) at {:.1f} Hz",
      config.vessel_id, config.sensors.size(), config.estimator.window_s, config.elevation_topic.name,
      dds::describe(config.elevation_topic), config.own_ship_topic.name, dds::describe(config.own_ship_topic),
      config.estimate_topic.name, dds::describe(config.estimate_topic), config.publish_rate_hz);
  if (config.publish_on_sample) {
    spdlog::info(
        "mode: input-driven (estimator.publish_on_sample): a WaveEstimate for every accepted WaveElevation "
        "sample, from the latest fit with the phase carried to the sample's stamp (no refit; nothing extra "
        "until a fit is TRACKING), in addition to the fit and publish at {:.1f} Hz",
        config.publish_rate_hz);
  } else {
    spdlog::info("mode: periodic: fit and publish at {:.1f} Hz (estimator.publish_on_sample: false)",
                 config.publish_rate_hz);
  }
}

std::chrono::nanoseconds WaveEstimatorNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config_.publish_rate_hz));
}

void WaveEstimatorNode::drop(const check::Rejection& why) {
  if (dropped_.count(why.reason)) {
    spdlog::warn("dropped sample: {} ({} dropped in all, {} not logged since the last line)", why.text(),
                 dropped_.total(), dropped_.suppressed());
  }
}

void WaveEstimatorNode::on_wake() {
  // A finished fit first, so that the samples taken below are carried from it.
  if (auto fit = fit_worker_.take_result()) {
    if (!fit->speed_known) fit->estimate.reason += "; no OwnShipState yet: speed 0 m/s assumed";
    publish_fit(std::move(fit->estimate), fit->now_ns);
  }
  elevation_reader_.take(
      [this](const shipauto::WaveElevation& s, const auto& info) { on_elevation(s, dds::reception_ns(info)); });
  own_reader_.take([this](const shipauto::OwnShipState& s, const auto&) { on_own_ship(s); });
}

void WaveEstimatorNode::on_elevation(const shipauto::WaveElevation& s, StampNs received_ns) {
  const auto rejected = [this](const check::Rejection& why) {
    ++elevation_rejected_since_accepted_;
    last_elevation_rejection_ = why.reason;
    drop(why);
  };
  // A well-formed vessel_id of another ship: its sensor, ignored without counting.
  if (!check::id("WaveElevation", "vessel_id", s.vessel_id(), false) && !s.vessel_id().empty() &&
      s.vessel_id() != config_.vessel_id) {
    return;
  }
  if (auto why = validate(s, utc_now_ns())) return rejected(*why);
  auto it = sensor_index_.find(s.sensor_id());
  if (it == sensor_index_.end()) {
    return rejected({"WaveElevation.sensor_id unknown", "'" + s.sensor_id() + "' is not in sensors:"});
  }
  // Time order per sensor and at most one sample per kMinSampleIntervalNs (bounded work).
  const StampNs last = last_stamp_ns_[it->second];
  if (last != 0 && s.stamp_ns() < last) {
    return rejected({"WaveElevation.stamp_ns before the sensor's previous sample",
                     fmt::format("'{}' {} ns, previous {} ns", s.sensor_id(), s.stamp_ns(), last)});
  }
  if (last != 0 && s.stamp_ns() - last < kMinSampleIntervalNs) {
    return rejected(
        {"WaveElevation.stamp_ns too close to the sensor's previous sample",
         fmt::format("'{}' {} ns after the previous one (at least {} ms apart, at most {} samples/s)", s.sensor_id(),
                     s.stamp_ns() - last, kMinSampleIntervalNs / 1'000'000, kNsPerSecond / kMinSampleIntervalNs)});
  }
  if (!have_epoch_) {
    epoch_ns_ = s.stamp_ns();
    have_epoch_ = true;
  }
  if (!estimator_.add_sample(it->second, to_model_time(s.stamp_ns()), s.elevation_m())) {
    return rejected(
        {"WaveElevation rejected by the estimator", fmt::format("'{}' at {} ns", s.sensor_id(), s.stamp_ns())});
  }
  last_stamp_ns_[it->second] = s.stamp_ns();
  newest_sample_ns_ = std::max(newest_sample_ns_, s.stamp_ns());
  elevation_rejected_since_accepted_ = 0;
  ++accepted_;
  if (config_.publish_on_sample) publish_on_sample(s.stamp_ns(), received_ns);
}

void WaveEstimatorNode::publish_on_sample(StampNs sample_stamp_ns, StampNs received_ns) {
  // Before the first fit, or while the latest one is not TRACKING, the phase is unknown: the
  // periodic estimate alone reports the status and why.
  if (last_fit_ns_ == 0) return;
  const auto e = wave::advance_estimate(last_, ns_to_s(sample_stamp_ns - last_fit_ns_));
  if (!e) return;
  write_estimate(*e, sample_stamp_ns, sample_stamp_ns);
  ++on_sample_written_;
  processing_.record(utc_now_ns() - received_ns);
}

void WaveEstimatorNode::on_own_ship(const shipauto::OwnShipState& s) {
  // A well-formed vessel_id of another ship is ignored without counting.
  if (!check::id("OwnShipState", "vessel_id", s.vessel_id(), true) && s.vessel_id() != config_.vessel_id) return;
  if (auto why = validate(s, utc_now_ns())) return drop(*why);
  speed_mps_ = s.speed_mps();
}

void WaveEstimatorNode::on_tick() {
  const StampNs now = utc_now_ns();
  if (!have_epoch_) {
    wave::Estimate e;
    e.status = wave::Status::kLost;
    e.reason = "no WaveElevation sample yet";
    return publish_fit(std::move(e), now);
  }
  // The fit (a few ms) runs on the worker, on the samples as they are now; its result is
  // published by the on_wake it triggers. A fit still running at the next tick: skipped.
  if (!fit_worker_.submit({estimator_, to_model_time(now), speed_mps_.value_or(0.0), speed_mps_.has_value(), now}))
    ++fits_skipped_;
}

void WaveEstimatorNode::publish_fit(wave::Estimate e, StampNs now) {
  if (elevation_rejected_since_accepted_ > 0 && e.status != wave::Status::kTracking) {
    e.reason += fmt::format("; {} WaveElevation sample(s) rejected since the last accepted one (last: {})",
                            elevation_rejected_since_accepted_, last_elevation_rejection_);
  }
  if (e.status != last_status_) {
    spdlog::info("wave estimate {} -> {}: {}", wave::to_string(last_status_), wave::to_string(e.status), e.reason);
    if (e.status == wave::Status::kAmbiguous) {
      spdlog::warn("ambiguous wavelength, candidates: {} m", fmt::join(e.candidate_wavelengths_m, ", "));
    }
    last_status_ = e.status;
  }
  last_ = e;
  last_fit_ns_ = now;
  write_estimate(e, now, newest_sample_ns_);
}

void WaveEstimatorNode::write_estimate(const wave::Estimate& e, StampNs stamp_ns, StampNs source_stamp_ns) {
  shipauto::WaveEstimate out;
  out.vessel_id(config_.vessel_id);
  out.stamp_ns(stamp_ns);
  out.source_stamp_ns(source_stamp_ns);
  out.amplitude_m(or_zero(e.amplitude_m));
  out.wavelength_m(or_zero(e.wavelength_m));
  out.wave_period_s(or_zero(e.wave_period_s));
  out.encounter_period_s(or_zero(e.encounter_period_s));
  out.encounter_frequency_radps(or_zero(e.encounter_frequency_radps));
  out.celerity_mps(or_zero(e.celerity_mps));
  out.relative_heading_deg(wrap_360(rad_to_deg(or_zero(e.relative_heading_rad))));
  out.phase_rad(or_zero(e.phase_rad));
  out.quality(or_zero(e.quality));
  out.status(to_idl(e.status));
  out.reason(e.reason);
  estimate_writer_.write(out);
}

void WaveEstimatorNode::on_stop() {
  if (dropped_.total() > 0) spdlog::info("samples dropped by reason: {}", dropped_.breakdown());
  if (fits_skipped_ > 0) {
    spdlog::warn(
        "{} periodic fit(s) skipped: the previous one was still running (lower estimator.publish_rate_hz "
        "or estimator.window_s)",
        fits_skipped_);
  }
  if (config_.publish_on_sample) {
    spdlog::info("input-driven estimates: {} written; WaveElevation received -> estimate written: {}",
                 on_sample_written_, processing_.describe());
  }
}

std::string WaveEstimatorNode::status() const {
  return fmt::format(
      "{}: A={:.2f} m lambda={:.1f} m Te={:.2f} s q={:.1f} deg quality {:.2f}; samples {} "
      "accepted, {}; {} estimates written{}",
      wave::to_string(last_.status), or_zero(last_.amplitude_m), or_zero(last_.wavelength_m),
      or_zero(last_.encounter_period_s), rad_to_deg(or_zero(last_.relative_heading_rad)), or_zero(last_.quality),
      accepted_,
      dropped_.summary() + runtime::rejected_by_readers(elevation_reader_.counters().samples_rejected +
                                                        own_reader_.counters().samples_rejected),
      estimate_writer_.written(),
      config_.publish_on_sample
          ? fmt::format(" ({} of them on samples; WaveElevation received -> estimate written: {})", on_sample_written_,
                        processing_.describe())
          : "");
}

}  // namespace shipauto::wave_estimator
