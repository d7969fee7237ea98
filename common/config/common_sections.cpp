#include "common/config/common_sections.hpp"

#include <fstream>

namespace shipauto::config {

namespace {

SecuritySettings parse_security(Section s, const std::string& config_file) {
  SecuritySettings out;
  out.enabled = s.boolean("enabled", false);
  auto file_key = [&](const char* key) {
    std::string value = resolve_relative_to(config_file, s.string(key, ""));
    if (out.enabled && value.empty()) {
      s.error(key, "required when dds.security.enabled is true (a file path)");
    } else if (out.enabled && !std::ifstream(value)) {
      s.error(key, "cannot read " + value);
    }
    return value;
  };
  out.identity_ca = file_key("identity_ca");
  out.cert = file_key("cert");
  out.key = file_key("key");
  out.permissions_ca = file_key("permissions_ca");
  out.governance = file_key("governance");
  out.permissions = file_key("permissions");
  return out;
}

bool valid_host_port(const std::string& text, bool port_required) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) return !port_required && !text.empty();
  if (colon == 0 || colon + 1 >= text.size()) return false;
  const std::string port = text.substr(colon + 1);
  for (char c : port) {
    if (c < '0' || c > '9') return false;
  }
  const long value = port.size() > 5 ? 0 : std::stol(port);
  return value > 0 && value < 65536;
}

}  // namespace

CommonSettings parse_common(Section root, const std::string& default_service_name) {
  CommonSettings out;
  Section service = root.section("service");
  out.service.name = service.string("name", default_service_name);
  out.service.log_level =
      service.choice("log_level", "info", {"trace", "debug", "info", "warn", "error", "critical", "off"});
  out.service.status_log_period_s = service.number("status_log_period_s", 10.0, Range::positive(), "s");

  Section dds = root.section("dds");
  // Fast DDS derives UDP ports from the domain id: 7400 + 250·id must stay below 65535.
  out.dds.domain_id = static_cast<int>(dds.integer("domain_id", 0, 0, 232));
  Section transports = dds.section("transports");
  out.dds.udp = transports.boolean("udp", true);
  out.dds.shm = transports.boolean("shm", true);
  if (!out.dds.udp && !out.dds.shm) transports.error("udp", "at least one of udp and shm must be true");
  out.dds.interfaces = transports.strings("interfaces", {});
  out.dds.initial_peers = transports.strings("initial_peers", {});
  for (const auto& peer : out.dds.initial_peers) {
    if (!valid_host_port(peer, false)) transports.error("initial_peers", "'" + peer + "' is not host or host:port");
  }
  // Fast DDS 2.9 requires its largest message (512 KiB over SHM, 65 500 bytes over UDP) to
  // fit the segment and the socket buffers, hence the lower bounds.
  out.dds.shm_segment_mb = transports.number("shm_segment_mb", out.dds.shm_segment_mb, Range::closed(0.5, 1024), "MiB");
  out.dds.shm_port_queue_capacity =
      static_cast<int>(transports.integer("shm_port_queue_capacity", out.dds.shm_port_queue_capacity, 16, 1048576));
  auto socket_buffer = [&](const char* key, int fallback) {
    const auto kb = static_cast<int>(transports.integer(key, fallback, 0, 1048576));
    if (kb != 0 && kb < 64) {
      transports.error(
          key, "must be 0 (the system's default) or at least 64 KiB (a 65 500-byte UDP message must fit), got " +
                   std::to_string(kb));
      return fallback;
    }
    return kb;
  };
  out.dds.udp_send_buffer_kb = socket_buffer("udp_send_buffer_kb", out.dds.udp_send_buffer_kb);
  out.dds.udp_receive_buffer_kb = socket_buffer("udp_receive_buffer_kb", out.dds.udp_receive_buffer_kb);
  out.dds.discovery_server = dds.string("discovery_server", "");
  if (!out.dds.discovery_server.empty() && !valid_host_port(out.dds.discovery_server, true)) {
    dds.error("discovery_server", "'" + out.dds.discovery_server + "' is not host:port");
  }
  out.dds.lease_duration_s = dds.number("lease_duration_s", 3.0, Range::closed(0.5, 3600), "s");
  out.dds.announcement_period_s = dds.number("announcement_period_s", 1.0, Range::closed(0.1, 3600), "s");
  if (out.dds.announcement_period_s >= out.dds.lease_duration_s) {
    dds.error("announcement_period_s", "must be shorter than dds.lease_duration_s");
  }
  out.dds.heartbeat_piggyback = dds.boolean("heartbeat_piggyback", out.dds.heartbeat_piggyback);
  out.dds.heartbeat_period_ms =
      dds.number("heartbeat_period_ms", out.dds.heartbeat_period_ms, Range::closed(1, 60000), "ms");
  out.dds.security = parse_security(dds.section("security"), root.file());
  return out;
}

TopicSettings parse_topic(Section topics, const std::string& role, const TopicSettings& defaults) {
  TopicSettings out = defaults;
  Section t = topics.section(role);
  out.name = t.string("name", defaults.name);
  if (out.name.empty()) t.error("name", "must not be empty");
  const std::string rel =
      t.choice("reliability", defaults.reliability == Reliability::kReliable ? "reliable" : "best_effort",
               {"reliable", "best_effort"});
  out.reliability = rel == "reliable" ? Reliability::kReliable : Reliability::kBestEffort;
  const std::string dur =
      t.choice("durability", defaults.durability == Durability::kTransientLocal ? "transient_local" : "volatile",
               {"volatile", "transient_local"});
  out.durability = dur == "transient_local" ? Durability::kTransientLocal : Durability::kVolatile;
  out.depth = static_cast<int>(t.integer("depth", defaults.depth, 1, 10000));
  out.deadline_ms = t.number("deadline_ms", defaults.deadline_ms, Range::closed(0, 3.6e6), "ms (0: none)");
  out.liveliness_lease_ms =
      t.number("liveliness_lease_ms", defaults.liveliness_lease_ms, Range::closed(0, 3.6e6), "ms (0: infinite)");
  out.max_instances = static_cast<int>(t.integer("max_instances", defaults.max_instances, 1, 100000));
  return out;
}

std::string to_string(Reliability r) { return r == Reliability::kReliable ? "RELIABLE" : "BEST_EFFORT"; }
std::string to_string(Durability d) { return d == Durability::kTransientLocal ? "TRANSIENT_LOCAL" : "VOLATILE"; }

}  // namespace shipauto::config
