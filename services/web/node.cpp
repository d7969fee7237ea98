#include "services/web/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/core/angles.hpp"
#include "services/stability_monitor/core/guidance.hpp"
#include "services/stability_monitor/level_idl.hpp"
#include "services/wave_estimator/status_idl.hpp"

namespace shipauto::web {

using nlohmann::json;

namespace {

SteadyNs steady_now() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// True when every number in `j` is finite (a NaN or inf is never shown, nor put in JSON).
bool all_finite(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_structured()) {
    for (const auto& v : j)
      if (!all_finite(v)) return false;
  }
  return true;
}

// True when no number in `j` is infinite. For the types whose writers mark a value that is
// not available as NaN (OwnShipState, OwnShipStateQuality, TargetInfo: the sensor bridge's
// "missing values are never defaulted"), a NaN goes out as JSON null (nlohmann::json dumps
// every non-finite number as null); an infinity is no such mark, and drops the sample.
bool no_infinity(const json& j) {
  if (j.is_number_float()) return !std::isinf(j.get<double>());
  if (j.is_structured()) {
    for (const auto& v : j)
      if (!no_infinity(v)) return false;
  }
  return true;
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json to_json(const shipauto::StabilityStatus& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"heel_deg", s.heel_deg()},
          {"restoring_moment_Nm", s.restoring_moment_Nm()},
          {"restoring_moment_min_Nm", s.restoring_moment_min_Nm()},
          {"restoring_moment_calm_Nm", s.restoring_moment_calm_Nm()},
          {"reduction_pct", s.reduction_pct()},
          {"reference_heel_deg", s.reference_heel_deg()},
          {"reference_moment_min_Nm", s.reference_moment_min_Nm()},
          {"reference_reduction_pct", s.reference_reduction_pct()},
          {"level", stability_monitor::level_name(s.level())},
          {"inputs_fresh", s.inputs_fresh()},
          {"reason", s.reason()}};
}

json to_json(const shipauto::WaveEstimate& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"amplitude_m", s.amplitude_m()},
          {"wavelength_m", s.wavelength_m()},
          {"wave_period_s", s.wave_period_s()},
          {"encounter_period_s", s.encounter_period_s()},
          {"celerity_mps", s.celerity_mps()},
          {"relative_heading_deg", s.relative_heading_deg()},
          {"quality", s.quality()},
          {"status", wave_estimator::status_name(s.status())},
          {"reason", s.reason()}};
}

json to_json(const shipauto::ReturnPlan& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"trajectory_type", s.trajectory_type()},
          {"return_course_deg", s.return_course_deg()},
          {"t_bn_s", s.t_bn_s()},
          {"t_bk_s", s.t_bk_s()},
          {"t_kn_s", s.t_kn_s()},
          {"t_kk_s", s.t_kk_s()},
          {"min_distance_m", s.min_distance_m()},
          {"safe_distance_m", s.safe_distance_m()},
          {"admissible", s.admissible()},
          {"iterations", s.iterations()},
          {"cross_track_m", s.cross_track_m()},
          {"situation", s.situation()},
          {"paired_maneuver", s.paired_maneuver()},
          {"reason", s.reason()}};
}

json to_json(const shipauto::OwnShipState& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"x_m", s.x_m()},
          {"y_m", s.y_m()},
          {"course_deg", s.course_deg()},
          {"heading_deg", s.heading_deg()},
          {"speed_mps", s.speed_mps()},
          {"rate_of_turn_dps", s.rate_of_turn_dps()},
          {"heel_deg", s.heel_deg()},
          {"draft_m", s.draft_m()}};
}

const char* value_status_name(shipauto::ValueStatus s) {
  switch (s) {
    case shipauto::VALUE_VALID: return "VALID";
    case shipauto::VALUE_STALE: return "STALE";
    case shipauto::VALUE_MISSING: return "MISSING";
    case shipauto::VALUE_NOT_USED: return "NOT_USED";
  }
  return "UNKNOWN";
}

json to_json(const shipauto::ValueQuality& q) {
  return {{"status", value_status_name(q.status())}, {"source", q.source()}, {"age_s", q.age_s()}};
}

json to_json(const shipauto::OwnShipStateQuality& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"state_published", s.state_published()},
          {"position", to_json(s.position())},
          {"course", to_json(s.course())},
          {"speed", to_json(s.speed())},
          {"heading", to_json(s.heading())},
          {"rate_of_turn", to_json(s.rate_of_turn())},
          {"heel", to_json(s.heel())},
          {"pitch", to_json(s.pitch())},
          {"pitch_deg", s.pitch_deg()},
          {"stale", s.stale()}};
}

json to_json(const shipauto::TargetInfo& s) {
  return {{"target_id", s.target_id()},
          {"stamp_ns", s.stamp_ns()},
          {"mmsi", s.mmsi()},
          {"ais_class", s.ais_class()},
          {"message_type", s.message_type()},
          {"nav_status", s.nav_status()},
          {"heading_deg", s.heading_deg()},
          {"rate_of_turn_dps", s.rate_of_turn_dps()},
          {"position_age_s", s.position_age_s()},
          {"static_age_s", s.static_age_s()},
          {"track_published", s.track_published()},
          {"missing", s.missing()},
          {"name", s.name()},
          {"call_sign", s.call_sign()},
          {"destination", s.destination()},
          {"ship_type", s.ship_type()},
          {"to_bow_m", s.to_bow_m()},
          {"to_stern_m", s.to_stern_m()},
          {"to_port_m", s.to_port_m()},
          {"to_starboard_m", s.to_starboard_m()},
          {"length_m", s.length_m()},
          {"beam_m", s.beam_m()},
          {"draught_m", s.draught_m()}};
}

json to_json(const shipauto::TargetTrack& s) {
  return {{"target_id", s.target_id()},   {"stamp_ns", s.stamp_ns()},  {"x_m", s.x_m()}, {"y_m", s.y_m()},
          {"course_deg", s.course_deg()}, {"speed_mps", s.speed_mps()}};
}

json to_json(const shipauto::ProgrammedTrack& s) {
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"x_m", s.x_m()},
          {"y_m", s.y_m()},
          {"course_deg", s.course_deg()}};
}

json to_json(const shipauto::StabilityCriteria& s) {
  json criteria = json::array();
  const std::size_t n = std::min({s.criterion_name().size(), s.criterion_value().size(), s.criterion_required().size(),
                                  s.criterion_pass().size()});
  for (std::size_t i = 0; i < n; ++i) {
    criteria.push_back({{"name", s.criterion_name()[i]},
                        {"value", s.criterion_value()[i]},
                        {"required", s.criterion_required()[i]},
                        {"pass", static_cast<bool>(s.criterion_pass()[i])}});
  }
  return {{"vessel_id", s.vessel_id()},
          {"stamp_ns", s.stamp_ns()},
          {"draft_m", s.draft_m()},
          {"kg_m", s.kg_m()},
          {"displacement_t", s.displacement_t()},
          {"gm_m", s.gm_m()},
          {"gz_max_m", s.gz_max_m()},
          {"angle_gz_max_deg", s.angle_gz_max_deg()},
          {"vanishing_angle_deg", s.vanishing_angle_deg()},
          {"loll_angle_deg", s.loll_angle_deg()},
          {"curve_heel_deg", s.curve_heel_deg()},
          {"curve_gz_m", s.curve_gz_m()},
          {"wave_gz_m", s.wave_gz_m()},
          {"wave_area_0_30_mrad", s.wave_area_0_30_mrad()},
          {"criteria", criteria},
          {"criteria_pass", s.criteria_pass()},
          {"guidance_valid", s.guidance_valid()},
          {"encounter_period_s", s.encounter_period_s()},
          {"roll_period_s", s.roll_period_s()},
          {"surf_riding", s.surf_riding()},
          {"successive_high_waves", s.successive_high_waves()},
          {"synchronous_roll", s.synchronous_roll()},
          {"parametric_roll", s.parametric_roll()},
          {"advice", s.advice()},
          {"notes", s.notes()}};
}

}  // namespace

WebNode::WebNode(const WebConfig& config, runtime::RunLoop& loop)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      store_(config.store),
      stability_reader_(participant_, config.stability_topic, [&loop] { loop.wake(); }),
      wave_reader_(participant_, config.wave_topic, [&loop] { loop.wake(); }),
      plan_reader_(participant_, config.plan_topic, [&loop] { loop.wake(); }),
      own_reader_(participant_, config.own_ship_topic, [&loop] { loop.wake(); }),
      target_reader_(participant_, config.target_topic, [&loop] { loop.wake(); }),
      track_reader_(participant_, config.track_topic, [&loop] { loop.wake(); }),
      criteria_reader_(participant_, config.criteria_topic, [&loop] { loop.wake(); }),
      quality_reader_(participant_, config.own_ship_quality_topic, [&loop] { loop.wake(); }),
      info_reader_(participant_, config.target_info_topic, [&loop] { loop.wake(); }) {
  spdlog::info("reading {}, {}, {}, {}, {}, {}, {}, {}, {} for vessel '{}'", config.stability_topic.name,
               config.wave_topic.name, config.plan_topic.name, config.own_ship_topic.name, config.target_topic.name,
               config.track_topic.name, config.criteria_topic.name, config.own_ship_quality_topic.name,
               config.target_info_topic.name, config.display.vessel_id);
  http_ = std::make_unique<HttpServer>(config.http, config.display, store_);
  spdlog::info("bridge display on {} (GET only; at most {} /events clients)", http_->url(),
               config.http.max_event_clients);
}

WebNode::~WebNode() {
  if (http_) http_->stop();
}

bool WebNode::accept(const std::string& topic, const std::string& json_text, const std::string& reason) {
  if (json_text.empty()) {
    if (dropped_.count(topic + " " + reason)) {
      spdlog::warn("dropped a {} sample {} ({} dropped in all)", topic, reason, dropped_.total());
    }
    return false;
  }
  return true;
}

void WebNode::on_wake() {
  const SteadyNs now = steady_now();
  const std::string& vessel = config_.display.vessel_id;
  // Serialises `j`, or "" when a number in it is not finite (the sample is dropped).
  const auto text = [](const json& j) { return all_finite(j) ? dump(j) : std::string(); };
  stability_reader_.take([&](const shipauto::StabilityStatus& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    const std::string t = text(to_json(s));
    if (!accept("StabilityStatus", t)) return;
    store_.put(Role::kStability, t, now);
    store_.add_history({now, s.heel_deg(), s.restoring_moment_Nm(), s.restoring_moment_min_Nm(), s.reduction_pct(),
                        stability_monitor::level_name(s.level())});
  });
  wave_reader_.take([&](const shipauto::WaveEstimate& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    const std::string t = text(to_json(s));
    if (!accept("WaveEstimate", t)) return;
    store_.put(Role::kWave, t, now);
    wave_ = s;
  });
  plan_reader_.take([&](const shipauto::ReturnPlan& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    const std::string t = text(to_json(s));
    if (accept("ReturnPlan", t)) store_.put(Role::kPlan, t, now);
  });
  // NaN marks a value that is not available: null in the JSON (the page shows it so), never
  // a default nor the last value. Position is always required: without it, no sample.
  const auto text_nan_as_null = [](const json& j) { return no_infinity(j) ? dump(j) : std::string(); };
  own_reader_.take([&](const shipauto::OwnShipState& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    if (std::isnan(s.x_m()) || std::isnan(s.y_m())) {
      return void(accept("OwnShipState", "", "without a position (x_m or y_m NaN)"));  // dropped, counted
    }
    const std::string t = text_nan_as_null(to_json(s));
    if (!accept("OwnShipState", t, "with an infinite number")) return;
    store_.put(Role::kOwnShip, t, now);
    own_ = s;
  });
  quality_reader_.take([&](const shipauto::OwnShipStateQuality& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    const std::string t = text_nan_as_null(to_json(s));
    if (accept("OwnShipStateQuality", t, "with an infinite number")) store_.put(Role::kOwnShipQuality, t, now);
  });
  const auto is_disposed = [](const eprosima::fastdds::dds::SampleInfo& info) {
    return info.instance_state == eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE;
  };
  target_reader_.take(
      [&](const shipauto::TargetTrack& s, const eprosima::fastdds::dds::SampleInfo& info) {
        const std::string t = text(to_json(s));
        if (!accept("TargetTrack", t)) return;
        if (!store_.put_target(s.target_id(), t, now)) {
          if (dropped_.count("TargetTrack beyond web.max_targets")) {
            spdlog::warn("dropped TargetTrack '{}': {} targets shown already (web.max_targets)", s.target_id(),
                         config_.store.max_targets);
          }
          return;
        }
        target_handles_[info.instance_handle] = s.target_id();
      },
      [&](const eprosima::fastdds::dds::SampleInfo& info) {
        // A disposed target goes away with its TargetInfo (the bridge disposes both); one
        // whose writer is gone stays, shown stale.
        if (!is_disposed(info)) return;
        const auto it = target_handles_.find(info.instance_handle);
        if (it == target_handles_.end()) return;
        if (store_.erase_target(it->second)) spdlog::info("target '{}' disposed: no longer shown", it->second);
        target_handles_.erase(it);
      });
  info_reader_.take(
      [&](const shipauto::TargetInfo& s, const eprosima::fastdds::dds::SampleInfo& info) {
        const std::string t = text_nan_as_null(to_json(s));
        if (!accept("TargetInfo", t, "with an infinite number")) return;
        if (!store_.put_target_info(s.target_id(), t, now)) {
          if (dropped_.count("TargetInfo beyond web.max_targets")) {
            spdlog::warn("dropped TargetInfo '{}': {} target infos kept already (web.max_targets)", s.target_id(),
                         config_.store.max_targets);
          }
          return;
        }
        info_handles_[info.instance_handle] = s.target_id();
      },
      [&](const eprosima::fastdds::dds::SampleInfo& info) {
        if (!is_disposed(info)) return;
        const auto it = info_handles_.find(info.instance_handle);
        if (it == info_handles_.end()) return;
        store_.erase_target_info(it->second);
        info_handles_.erase(it);
      });
  track_reader_.take([&](const shipauto::ProgrammedTrack& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);  // a target's own track
    const std::string t = text(to_json(s));
    if (accept("ProgrammedTrack", t)) store_.put(Role::kTrack, t, now);
  });
  criteria_reader_.take([&](const shipauto::StabilityCriteria& s, const auto&) {
    if (s.vessel_id() != vessel) return void(++other_vessel_);
    criteria_ = s;
    update_polar();
  });
}

// The criteria with, when the guidance is valid and web.polar.length_m is set, the polar of
// the MSC.1/Circ.1228 zones over speed x heading ("polar": speeds, headings, one hex digit
// pair per cell with the ZoneBit mask, own ship's speed and heading).
void WebNode::update_polar() {
  if (!criteria_) return;
  json j = to_json(*criteria_);
  const bool own_known = own_ && std::isfinite(own_->heading_deg()) && std::isfinite(own_->speed_mps());
  if (config_.polar.length_m > 0 && criteria_->guidance_valid() && wave_ && own_ && !own_known) {
    // The bridge sends NaN for a heading or speed that is not valid: no polar, and why.
    j["polar_error"] = std::string("own ship's ") + (std::isfinite(own_->heading_deg()) ? "speed" : "heading") +
                       " is not available (OwnShipState " +
                       (std::isfinite(own_->heading_deg()) ? "speed_mps" : "heading_deg") + " NaN)";
  }
  if (config_.polar.length_m > 0 && criteria_->guidance_valid() && wave_ && own_known) {
    stability::GuidanceInput g;
    g.length_m = config_.polar.length_m;
    g.heading_deg = wrap_360(own_->heading_deg());
    g.speed_kn = std::fabs(own_->speed_mps()) / stability::kKnotMps;
    g.wave_period_s = wave_->wave_period_s();
    g.wave_from_deg = wrap_360(own_->heading_deg() + wave_->relative_heading_deg());
    g.roll_period_s = criteria_->roll_period_s();
    g.wave_height_m = 2.0 * wave_->amplitude_m();
    g.bands.synchronous_rel = config_.polar.synchronous_band_pct / 100.0;
    g.bands.parametric_rel = config_.polar.parametric_band_pct / 100.0;
    std::vector<double> speeds, headings;
    for (double v = 0; v <= config_.polar.max_speed_kn + 1e-9; v += config_.polar.speed_step_kn) speeds.push_back(v);
    for (double h = 0; h < 360 - 1e-9; h += config_.polar.heading_step_deg) headings.push_back(h);
    const auto grid = stability::evaluate_polar_grid(g, speeds, headings);
    if (grid.ok()) {
      std::string cells;
      cells.reserve(grid.value().zones.size() * 2);
      for (const std::uint8_t z : grid.value().zones) cells += fmt::format("{:02x}", z);
      j["polar"] = {{"speeds_kn", grid.value().speeds_kn},
                    {"headings_deg", grid.value().headings_deg},
                    {"zones", cells},
                    {"successive_applies", grid.value().successive == stability::ZoneStatus::kClear},
                    {"wave_from_deg", g.wave_from_deg},
                    {"own_speed_kn", g.speed_kn},
                    {"own_heading_deg", g.heading_deg}};
    } else {
      j["polar_error"] = grid.error();
    }
  }
  const std::string t = all_finite(j) ? dump(j) : std::string();
  if (accept("StabilityCriteria", t)) {
    store_.put(Role::kCriteria, t, steady_now());
  }
}

namespace {
// A writer is matched and, on a topic with a liveliness lease, alive.
template <typename R>
bool writer_alive(const R& reader, const config::TopicSettings& topic) {
  const auto& c = reader.counters();
  return c.matched_writers.load() > 0 && (topic.liveliness_lease_ms <= 0 || c.alive_writers.load() > 0);
}
}  // namespace

void WebNode::on_tick() {
  store_.set_writer_alive(Role::kStability, writer_alive(stability_reader_, config_.stability_topic));
  store_.set_writer_alive(Role::kWave, writer_alive(wave_reader_, config_.wave_topic));
  store_.set_writer_alive(Role::kPlan, writer_alive(plan_reader_, config_.plan_topic));
  store_.set_writer_alive(Role::kOwnShip, writer_alive(own_reader_, config_.own_ship_topic));
  store_.set_writer_alive(Role::kTargets, writer_alive(target_reader_, config_.target_topic));
  store_.set_writer_alive(Role::kTrack, writer_alive(track_reader_, config_.track_topic));
  store_.set_writer_alive(Role::kCriteria, writer_alive(criteria_reader_, config_.criteria_topic));
  store_.set_writer_alive(Role::kOwnShipQuality, writer_alive(quality_reader_, config_.own_ship_quality_topic));
  if (const std::size_t n = store_.drop_targets_older_than(config_.max_target_age_s, steady_now())) {
    spdlog::info("{} target(s) forgotten: no TargetTrack for {} s (web.max_target_age_s)", n, config_.max_target_age_s);
  }
  forget_stale_handles();
}

void WebNode::forget_stale_handles() {
  for (auto* handles : {&target_handles_, &info_handles_}) {
    for (auto it = handles->begin(); it != handles->end();) {
      it = store_.knows_target(it->second) ? std::next(it) : handles->erase(it);
    }
  }
}

void WebNode::on_stop() {
  if (http_) http_->stop();
  if (dropped_.total() > 0) spdlog::info("samples dropped by reason: {}", dropped_.breakdown());
}

std::string WebNode::status() const {
  const Snapshot s = store_.snapshot();
  std::string have;
  for (const Role role : kAllRoles) {
    const bool present =
        role == Role::kTargets ? !s.targets.empty() : s.latest[static_cast<std::size_t>(role)].has_value();
    if (present) have += std::string(have.empty() ? "" : ",") + role_key(role);
  }
  return fmt::format(
      "serving {}; have {}; {} target(s), {} with TargetInfo; {}; {} sample(s) of other vessels ignored; {}",
      http_->url(), have.empty() ? "nothing yet" : have, s.targets.size(), s.target_info.size(), http_->status(),
      other_vessel_, dropped_.summary());
}

}  // namespace shipauto::web
