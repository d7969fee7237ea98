#include "services/sensor_bridge/config.hpp"

#include <arpa/inet.h>

#include <set>

namespace shipauto::sensor_bridge {

using config::Range;

namespace {

QuantityRule parse_rule(config::Section s, const std::vector<std::string>& default_sources, double default_age) {
  QuantityRule r;
  r.max_age_s = s.number("max_age_s", default_age, Range::positive(), "s");
  std::set<std::string> seen;
  for (const std::string& name : s.strings("sources", default_sources)) {
    if (name != "gpsd" && name != "udp") {
      s.error("sources", "unknown source '" + name + "' (known: gpsd, udp)");
      continue;
    }
    if (!seen.insert(name).second) {
      s.error("sources", "source '" + name + "' listed twice");
      continue;
    }
    r.sources.push_back(name == "gpsd" ? Source::kGpsd : Source::kUdp);
  }
  return r;
}

}  // namespace

SensorBridgeConfig load_sensor_bridge_config(const std::string& path) {
  auto doc = config::Document::load(path);
  auto root = doc.root();
  SensorBridgeConfig c;
  c.common = config::parse_common(root, "sensor-bridge");

  auto topics = root.section("topics");
  config::TopicSettings sensor;
  sensor.reliability = config::Reliability::kReliable;
  sensor.depth = 5;
  c.own_ship_topic = sensor;
  c.own_ship_topic.name = "OwnShipState";
  c.own_ship_topic = config::parse_topic(topics, "own_ship_state", c.own_ship_topic);
  c.target_topic = sensor;
  c.target_topic.name = "TargetTrack";
  c.target_topic = config::parse_topic(topics, "target_track", c.target_topic);
  c.track_topic.name = "ProgrammedTrack";
  c.track_topic.durability = config::Durability::kTransientLocal;
  c.track_topic = config::parse_topic(topics, "programmed_track", c.track_topic);

  auto own = root.section("own_ship");
  c.vessel_id = own.string("vessel_id", "own");
  if (c.vessel_id.empty()) own.error("vessel_id", "must not be empty");
  c.draft_m = own.required_number("draft_m", Range::positive(), "m");
  c.publish_rate_hz = own.number("publish_rate_hz", 5, Range::closed(0.1, 100), "Hz");
  if (c.own_ship_topic.deadline_ms > 0 && 1000.0 / c.publish_rate_hz > c.own_ship_topic.deadline_ms) {
    own.error("publish_rate_hz", "publishing slower than the offered deadline topics.own_ship_state.deadline_ms");
  }
  if (root.has("origin")) {
    auto o = root.section("origin");
    c.origin = GeoPoint{o.required_number("lat_deg", Range::closed(-89.9, 89.9), "deg"),
                        o.required_number("lon_deg", Range::closed(-180, 180), "deg")};
  }

  auto g = root.section("gpsd");
  c.gpsd.enabled = g.boolean("enabled", true);
  c.gpsd.host = g.string("host", "127.0.0.1");
  if (c.gpsd.host.empty()) g.error("host", "must not be empty");
  c.gpsd.port = static_cast<int>(g.integer("port", 2947, 1, 65535));
  c.gpsd.reconnect_min_s = g.number("reconnect_min_s", 0.5, Range::closed(0.01, 60), "s");
  c.gpsd.reconnect_max_s = g.number("reconnect_max_s", 8, Range::closed(0.01, 600), "s");
  if (c.gpsd.reconnect_max_s < c.gpsd.reconnect_min_s) g.error("reconnect_max_s", "must be >= reconnect_min_s");

  auto u = root.section("nmea_udp");
  c.udp.enabled = u.boolean("enabled", root.has("nmea_udp"));
  c.udp.address = u.string("address", "0.0.0.0");
  in_addr a{};
  if (inet_pton(AF_INET, c.udp.address.c_str(), &a) != 1)
    u.error("address", "'" + c.udp.address + "' is not an IPv4 address");
  c.udp.port = static_cast<int>(u.integer("port", 10110, 1, 65535));
  if (!c.gpsd.enabled && !c.udp.enabled) root.error("gpsd", "no input: enable gpsd or nmea_udp");

  auto q = root.section("quantities");
  c.quantities[static_cast<int>(Quantity::kPosition)] = parse_rule(q.section("position"), {"gpsd"}, 2.0);
  c.quantities[static_cast<int>(Quantity::kCourse)] = parse_rule(q.section("course"), {"gpsd"}, 2.0);
  c.quantities[static_cast<int>(Quantity::kSpeed)] = parse_rule(q.section("speed"), {"gpsd"}, 2.0);
  c.quantities[static_cast<int>(Quantity::kHeading)] = parse_rule(q.section("heading"), {"udp", "gpsd"}, 1.0);
  c.quantities[static_cast<int>(Quantity::kRateOfTurn)] = parse_rule(q.section("rate_of_turn"), {"udp", "gpsd"}, 2.0);
  c.quantities[static_cast<int>(Quantity::kHeel)] = parse_rule(q.section("heel"), {"gpsd", "udp"}, 1.0);
  if (c.quantities[static_cast<int>(Quantity::kPosition)].sources.empty()) {
    q.error("position", "sources must not be empty: OwnShipState needs a position");
  }

  auto t = root.section("targets");
  c.target_timeout_s = t.number("timeout_s", 360, Range::closed(1, 86400), "s");
  const std::int64_t mmsi = t.integer("own_mmsi", 0, 0, 999999999);
  if (mmsi > 0) c.own_mmsi = static_cast<std::uint32_t>(mmsi);
  c.missing_rate_of_turn = t.choice("missing_rate_of_turn", "withhold", {"withhold", "straight"}) == "straight"
                               ? MissingRateOfTurn::kStraight
                               : MissingRateOfTurn::kWithhold;
  auto pt = root.section("programmed_track");
  const std::string source = pt.choice("source", "sentences", {"none", "sentences", "yaml"});
  c.track_source = source == "none"   ? SensorBridgeConfig::TrackSource::kNone
                   : source == "yaml" ? SensorBridgeConfig::TrackSource::kYaml
                                      : SensorBridgeConfig::TrackSource::kSentences;
  c.track_period_s = pt.number("period_s", 2.0, Range::closed(0.1, 3600), "s");
  if (c.track_source == SensorBridgeConfig::TrackSource::kYaml) {
    auto from = pt.section("from");
    auto to = pt.section("to");
    c.track_from = GeoPoint{from.required_number("lat_deg", Range::closed(-89.9, 89.9), "deg"),
                            from.required_number("lon_deg", Range::closed(-180, 180), "deg")};
    c.track_to = GeoPoint{to.required_number("lat_deg", Range::closed(-89.9, 89.9), "deg"),
                          to.required_number("lon_deg", Range::closed(-180, 180), "deg")};
    if (c.track_from.lat_deg == c.track_to.lat_deg && c.track_from.lon_deg == c.track_to.lon_deg) {
      pt.error("to", "must differ from programmed_track.from: a leg needs two points");
    }
  } else {
    for (const char* key : {"from", "to"}) {
      if (pt.has(key)) pt.error(key, "only with source: yaml");
    }
  }
  doc.finish();
  return c;
}

}  // namespace shipauto::sensor_bridge
