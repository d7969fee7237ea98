#include "services/sensor_bridge/node.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace shipauto::sensor_bridge {

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double wrap_360(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  return d >= 360.0 ? 0.0 : d;
}

constexpr double kKnot = 1852.0 / 3600.0;

// "2026-12-20T12:00:03.000Z"
std::string utc_text(std::int64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1000000000LL);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>((ns / 1000000) % 1000));
  return buf;
}

}  // namespace

SensorBridgeNode::SensorBridgeNode(const SensorBridgeConfig& config, runtime::RunLoop& loop)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      own_writer_(participant_, config.own_ship_topic),
      target_writer_(participant_, config.target_topic),
      track_writer_(participant_, config.track_topic),
      queue_(100000, [&loop] { loop.wake(); }),
      fusion_(config.quantities),
      targets_(config.own_mmsi, config.missing_rate_of_turn) {
  if (config_.origin) {
    plane_.emplace(*config_.origin);
    spdlog::info("plane origin {:.6f}, {:.6f} (configured)", config_.origin->lat_deg, config_.origin->lon_deg);
  }
  if (config_.udp.enabled) {
    udp_ = std::make_unique<UdpInput>(config_.udp, queue_);
    spdlog::info("NMEA UDP input on {}:{}", config_.udp.address, udp_->port());
  }
  if (config_.gpsd.enabled) gpsd_ = std::make_unique<GpsdClient>(config_.gpsd, queue_);
}

SensorBridgeNode::~SensorBridgeNode() {
  gpsd_.reset();
  udp_.reset();
}

std::chrono::nanoseconds SensorBridgeNode::tick_period() const {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / config_.publish_rate_hz));
}

void SensorBridgeNode::on_wake() {
  for (const Input& in : queue_.take()) process(in);
}

void SensorBridgeNode::process(const Input& in) {
  if (const auto* c = std::get_if<ConnectionInput>(&in.event)) {
    c->connected ? ++gpsd_connects_ : ++gpsd_disconnects_;
    if (c->connected) gpsd_time_.reset();  // a new gpsd (or a restarted log) may start earlier
  } else if (const auto* t = std::get_if<TpvInput>(&in.event)) {
    on_tpv(*t, in.received_ns);
  } else if (const auto* a = std::get_if<AisInput>(&in.event)) {
    std::visit([&](const auto& r) { on_ais(nmea::ais::Report{r}, false, in.source, in.received_ns); }, a->report);
  } else if (const auto* l = std::get_if<LineInput>(&in.event)) {
    on_line(l->line, in.source, in.received_ns);
  }
}

void SensorBridgeNode::reject(const std::string& reason, const std::string& detail) {
  ++rejects_[reason];
  if (first_reject_.emplace(reason, detail).second) spdlog::warn("first {} reject: {}", reason, detail);
  spdlog::debug("reject {}: {}", reason, detail);
}

bool SensorBridgeNode::ensure_plane(double lat_deg, double lon_deg) {
  if (plane_) return true;
  if (std::abs(lat_deg) > 89.9) return false;
  plane_.emplace(GeoPoint{lat_deg, lon_deg});
  spdlog::info("plane origin {:.6f}, {:.6f} (first good fix)", lat_deg, lon_deg);
  return true;
}

void SensorBridgeNode::on_tpv(const TpvInput& t, std::int64_t now) {
  ++tpv_;
  if (t.mode < 2) {
    reject("not_available", fmt::format("gpsd TPV mode {}: no fix", t.mode));
    if (t.mode == 1) {  // the receiver says it lost the fix: its last values are not current any more
      for (Quantity q : {Quantity::kPosition, Quantity::kCourse, Quantity::kSpeed})
        fusion_.invalidate(q, Source::kGpsd);
    }
    return;
  }
  if (!t.lat_deg || !t.lon_deg) {
    reject("not_available", "gpsd TPV without latitude/longitude");
    return;
  }
  if (t.time_ns && !gpsd_time_.accept(*t.time_ns)) {
    reject("time_step_back", fmt::format("gpsd TPV time {} is earlier than the last fix's, {}", utc_text(*t.time_ns),
                                         utc_text(gpsd_time_.last().value_or(0))));
    return;
  }
  if (!ensure_plane(*t.lat_deg, *t.lon_deg)) {
    reject("out_of_range", "fix within 0.1 deg of a pole: no plane origin");
    return;
  }
  const PlanePoint p = plane_->to_plane(GeoPoint{*t.lat_deg, *t.lon_deg});
  fusion_.update(Quantity::kPosition, Source::kGpsd, p.x_m, p.y_m, now);
  if (t.track_deg) fusion_.update(Quantity::kCourse, Source::kGpsd, wrap_360(*t.track_deg), 0, now);
  if (t.speed_mps) fusion_.update(Quantity::kSpeed, Source::kGpsd, *t.speed_mps, 0, now);
}

void SensorBridgeNode::on_ais(const nmea::ais::Report& r, bool own, Source source, std::int64_t now) {
  (void)source;
  if (const auto* s = std::get_if<nmea::ais::StaticData>(&r)) {
    ++ais_;
    targets_.static_data(*s, own);
    return;
  }
  const auto* p = std::get_if<nmea::ais::Position>(&r);
  if (p == nullptr) return;  // other message types: not used
  ++ais_;
  if (own || (targets_.own_mmsi() && *targets_.own_mmsi() == p->mmsi)) {
    ++own_ais_;
    if (own && !targets_.own_mmsi()) spdlog::info("own ship MMSI {} (from !AIVDO)", p->mmsi);
    (void)targets_.position(*p, true, plane_ ? *plane_ : LocalPlane(GeoPoint{}), now);
    return;
  }
  if (!plane_) {
    reject("not_available", fmt::format("AIS MMSI {}: no plane origin yet (no fix, no origin configured)", p->mmsi));
    return;
  }
  auto t = targets_.position(*p, false, *plane_, now);
  if (!t) {
    reject(t.problem());
    return;
  }
  const Target& target = *t.value();
  if (auto missing = targets_.incomplete(target)) {
    ++targets_incomplete_;
    reject(*missing);
    return;
  }
  shipauto::TargetTrack out;
  out.target_id(std::to_string(target.mmsi));
  out.stamp_ns(wall_ns());
  out.x_m(target.position.x_m);
  out.y_m(target.position.y_m);
  out.course_deg(wrap_360(*target.cog_deg));
  out.speed_mps(*target.sog_mps);
  out.rate_of_turn_dps(target.rot_dps.value_or(0.0));  // kStraight: the configured assumption
  if (target_writer_.write(out)) ++targets_published_;
}

void SensorBridgeNode::on_line(const std::string& line, Source source, std::int64_t now) {
  auto s = nmea::parse_sentence(line);
  if (!s) {
    reject(s.problem());
    return;
  }
  const std::string type = s.value().type();
  ++sentences_[std::string(source_name(source)) + ":" + type];
  // From gpsd, the fix and the AIS targets come as TPV and AIS reports: its raw RMC, GGA, VTG,
  // VDM ... are only counted. Decoded are the sentences gpsd 3.22 passes on without a report
  // of its own (THS, ROT, XDR, PASHR, the route sentences), HDT and own ship's VDO.
  if (source == Source::kGpsd) {
    static const char* const kUsed[] = {"HDT", "THS", "ROT", "XDR", "PASHR", "VDO", "RMB", "APB", "RTE", "WPL"};
    bool used = false;
    for (const char* u : kUsed) used = used || type == u;
    if (!used) return;
  }
  auto m = nmea::decode(s.value());
  if (!m) {
    reject(m.problem());
    return;
  }
  on_message(m.value(), source, now);
}

void SensorBridgeNode::on_message(const nmea::Message& m, Source source, std::int64_t now) {
  const bool udp = source == Source::kUdp;
  if (const auto* v = std::get_if<nmea::Hdt>(&m)) {
    fusion_.update(Quantity::kHeading, source, v->heading_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Ths>(&m)) {
    fusion_.update(Quantity::kHeading, source, v->heading_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Rot>(&m)) {
    fusion_.update(Quantity::kRateOfTurn, source, v->rate_dpm / 60.0, 0, now);
  } else if (const auto* v = std::get_if<nmea::Xdr>(&m)) {
    if (v->roll_deg) fusion_.update(Quantity::kHeel, source, *v->roll_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Pashr>(&m)) {
    fusion_.update(Quantity::kHeel, source, v->roll_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Rmc>(&m)) {
    if (!udp) return;  // from gpsd the fix comes as TPV
    if (!udp_time_.accept(static_cast<std::int64_t>(v->utc_s * 1e9))) {
      reject("time_step_back", fmt::format("UDP RMC time of day {} s is earlier than the last one", v->utc_s));
      return;
    }
    if (!ensure_plane(v->lat_deg, v->lon_deg)) return;
    const PlanePoint p = plane_->to_plane(GeoPoint{v->lat_deg, v->lon_deg});
    fusion_.update(Quantity::kPosition, source, p.x_m, p.y_m, now);
    fusion_.update(Quantity::kSpeed, source, v->sog_kn * kKnot, 0, now);
    if (v->cog_deg) fusion_.update(Quantity::kCourse, source, *v->cog_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Gga>(&m)) {
    if (!udp) return;
    if (!udp_time_.accept(static_cast<std::int64_t>(v->utc_s * 1e9))) {
      reject("time_step_back", fmt::format("UDP GGA time of day {} s is earlier than the last one", v->utc_s));
      return;
    }
    if (!ensure_plane(v->lat_deg, v->lon_deg)) return;
    const PlanePoint p = plane_->to_plane(GeoPoint{v->lat_deg, v->lon_deg});
    fusion_.update(Quantity::kPosition, source, p.x_m, p.y_m, now);
  } else if (const auto* v = std::get_if<nmea::Vtg>(&m)) {
    if (!udp) return;
    fusion_.update(Quantity::kSpeed, source, v->sog_kn * kKnot, 0, now);
    if (v->cog_true_deg) fusion_.update(Quantity::kCourse, source, *v->cog_true_deg, 0, now);
  } else if (const auto* v = std::get_if<nmea::Vdm>(&m)) {
    // From gpsd only !xxVDO matters here (it names own ship; gpsd's AIS report has no own flag);
    // gpsd's JSON AIS reports carry the targets. On UDP, shipauto decodes AIS itself.
    if (!udp && !v->own_ship) return;
    auto whole = (udp ? udp_ais_ : gpsd_vdo_).add(*v);
    if (!whole) {
      reject(whole.problem());
      return;
    }
    if (!whole.value()) return;
    auto report = nmea::ais::decode_payload(whole.value()->payload, whole.value()->fill_bits);
    if (!report) {
      reject(report.problem());
      return;
    }
    on_ais(report.value(), v->own_ship, source, now);
  }
  if (config_.track_source != SensorBridgeConfig::TrackSource::kSentences) return;
  if (const auto* v = std::get_if<nmea::Wpl>(&m)) route_.waypoint(*v);
  if (const auto* v = std::get_if<nmea::Rte>(&m)) route_.route(*v);
  if (const auto* v = std::get_if<nmea::Rmb>(&m)) route_.rmb(*v);
  if (const auto* v = std::get_if<nmea::Apb>(&m)) route_.apb(*v);
}

void SensorBridgeNode::publish_own_ship(std::int64_t now) {
  std::optional<Value> v[kQuantityCount];
  bool complete = plane_.has_value();
  for (int i = 0; i < kQuantityCount; ++i) {
    const auto q = static_cast<Quantity>(i);
    if (fusion_.rule(q).sources.empty()) continue;
    v[i] = fusion_.select(q, now);
    complete = complete && v[i].has_value();
  }
  // Logged when the set of stale quantities changes (not on every tick as their ages grow).
  std::string stale_names;
  for (int i = 0; i < kQuantityCount; ++i) {
    const auto q = static_cast<Quantity>(i);
    if (!fusion_.rule(q).sources.empty() && !v[i])
      stale_names += std::string(stale_names.empty() ? "" : ",") + quantity_name(q);
  }
  stale_text_.clear();
  for (const auto& s : fusion_.stale(now)) stale_text_ += (stale_text_.empty() ? "" : "; ") + s;
  if (stale_names != last_stale_) {
    if (!stale_names.empty()) {
      spdlog::warn("OwnShipState withheld, stale or missing: {}", stale_text_);
    } else {
      spdlog::info("every own-ship input fresh: publishing OwnShipState");
    }
    last_stale_ = stale_names;
  }
  // A quantity configured with no source (sources: []) is not published either: the IDL
  // has no way to mark a field missing, so a sample goes out only when every field is real.
  for (int i = 0; i < kQuantityCount; ++i) complete = complete && v[i].has_value();
  if (!complete) {
    ++own_withheld_;
    return;
  }
  const auto get = [&](Quantity q) -> const Value& { return *v[static_cast<int>(q)]; };
  shipauto::OwnShipState out;
  out.vessel_id(config_.vessel_id);
  const double age = get(Quantity::kPosition).age_s;
  out.stamp_ns(wall_ns() - static_cast<std::int64_t>(age * 1e9));  // when the fix was received
  out.x_m(get(Quantity::kPosition).a);
  out.y_m(get(Quantity::kPosition).b);
  out.course_deg(get(Quantity::kCourse).a);
  out.heading_deg(get(Quantity::kHeading).a);
  out.speed_mps(get(Quantity::kSpeed).a);
  out.rate_of_turn_dps(get(Quantity::kRateOfTurn).a);
  out.heel_deg(get(Quantity::kHeel).a);
  out.draft_m(config_.draft_m);
  if (own_writer_.write(out)) ++own_published_;
}

void SensorBridgeNode::publish_track(std::int64_t now) {
  if (!plane_ || config_.track_source == SensorBridgeConfig::TrackSource::kNone) return;
  const std::optional<Leg> leg =
      config_.track_source == SensorBridgeConfig::TrackSource::kYaml
          ? std::optional<Leg>(leg_between(*plane_, config_.track_from, config_.track_to, "from", "to"))
          : route_.leg(*plane_);
  if (!leg) return;
  const bool changed = !last_leg_ || last_leg_->point.x_m != leg->point.x_m || last_leg_->point.y_m != leg->point.y_m ||
                       last_leg_->course_deg != leg->course_deg;
  if (!changed && now < next_track_ns_) return;
  if (changed) {
    spdlog::info("programmed track: leg {} -> {}, course {:.1f} deg, through x {:.1f} m, y {:.1f} m", leg->origin_id,
                 leg->destination_id, leg->course_deg, leg->point.x_m, leg->point.y_m);
  }
  shipauto::ProgrammedTrack out;
  out.vessel_id(config_.vessel_id);
  out.stamp_ns(wall_ns());
  out.x_m(leg->point.x_m);
  out.y_m(leg->point.y_m);
  out.course_deg(leg->course_deg);
  if (track_writer_.write(out)) ++tracks_published_;
  last_leg_ = leg;
  next_track_ns_ = now + static_cast<std::int64_t>(config_.track_period_s * 1e9);
}

void SensorBridgeNode::on_tick() {
  on_wake();
  const std::int64_t now = monotonic_ns();
  publish_own_ship(now);
  publish_track(now);
  for (std::uint32_t mmsi : targets_.expire(now, config_.target_timeout_s)) {
    shipauto::TargetTrack gone;
    gone.target_id(std::to_string(mmsi));
    if (target_writer_.dispose(gone)) ++targets_disposed_;
    spdlog::info("target {} unheard for {} s: disposed", mmsi, config_.target_timeout_s);
  }
}

std::string SensorBridgeNode::status() const {
  long long gpsd_n = 0, udp_n = 0;
  for (const auto& [k, n] : sentences_) (k.rfind("gpsd:", 0) == 0 ? gpsd_n : udp_n) += n;
  std::string out;
  if (gpsd_) {
    out += fmt::format("gpsd {} ({} connects, {} lost) | ", gpsd_->connected() ? "connected" : "DISCONNECTED",
                       gpsd_connects_, gpsd_disconnects_);
  }
  if (udp_) out += fmt::format("udp {} datagrams ({} IEC 61162-450) | ", udp_->datagrams(), udp_->datagrams_450());
  out += fmt::format("sentences gpsd {} udp {} | reports tpv {} ais {} (own {}) | own ship published {} withheld {}",
                     gpsd_n, udp_n, tpv_, ais_, own_ais_, own_published_, own_withheld_);
  out += fmt::format(" | targets {} (published {}, incomplete {}, disposed {})", targets_.targets().size(),
                     targets_published_, targets_incomplete_, targets_disposed_);
  if (config_.track_source != SensorBridgeConfig::TrackSource::kNone) {
    out += fmt::format(
        " | programmed track {} ({} published)",
        last_leg_ ? "leg " + last_leg_->origin_id + " -> " + last_leg_->destination_id : std::string("none"),
        tracks_published_);
  }
  std::string rej;
  for (const auto& [reason, n] : rejects_) rej += fmt::format("{}{} {}", rej.empty() ? "" : ", ", reason, n);
  out += " | rejects " + (rej.empty() ? std::string("none") : rej);
  if (queue_.dropped() > 0) out += fmt::format(" | input queue dropped {}", queue_.dropped());
  out += " | stale " + (stale_text_.empty() ? std::string("none") : stale_text_);
  return out;
}

}  // namespace shipauto::sensor_bridge
