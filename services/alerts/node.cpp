#include "services/alerts/node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

namespace shipauto::alerts {

namespace {

double steady_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::int64_t utc_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string where(const UdpEndpoint& e) { return e.address + ":" + std::to_string(e.port); }

std::string state_of(const Alert& a) {
  if (!a.active) return "inactive";
  return std::string(a.key == "stability" ? level_name(a.priority) : "active") +
         (a.acknowledged ? " acknowledged" : " unacknowledged");
}

}  // namespace

AlertsNode::AlertsNode(const AlertsConfig& config, runtime::RunLoop& loop)
    : config_(config),
      participant_(config.common.dds, config.common.service.name),
      status_reader_(participant_, config.status_topic, runtime::reader_callback(loop, false)),
      manager_(config.alerts, steady_s()),
      sender_(config.destinations, config.multicast_ttl) {
  if (config_.listen) receiver_ = std::make_unique<UdpReceiver>(config_.listen_on);
  std::string to;
  for (const auto& d : config_.destinations) to += (to.empty() ? "" : ", ") + where(d);
  const char* format = config_.alerts.format == Format::kAlr   ? "ALR"
                       : config_.alerts.format == Format::kAlf ? "ALF"
                                                               : "ALR and ALF";
  spdlog::info(
      "alerts of '{}': reading {} (liveliness lease {} ms); sending {} (talker {}{}{}{}{}) to {}; {}",
      config_.vessel_id, config_.status_topic.name, config_.status_topic.liveliness_lease_ms, format,
      config_.alerts.talker,
      config_.alerts.format == Format::kAlf
          ? std::string()
          : ", ALR repeated every " + decimal_field(config_.alerts.repeat_s) + " s while unacknowledged",
      config_.alerts.format == Format::kAlr
          ? std::string()
          : ", alert list ALC every " + decimal_field(config_.alerts.alc_period_s) + " s",
      config_.alerts.heartbeat_s > 0 ? ", heartbeat HBT every " + decimal_field(config_.alerts.heartbeat_s) + " s"
                                     : std::string(", no heartbeat"),
      config_.iec_61162_450 ? ", IEC 61162-450 datagrams" : "", to,
      receiver_
          ? "acknowledgements (ACK, ACN) on UDP " + config_.listen_on.address + ":" + std::to_string(receiver_->port())
          : std::string("no acknowledgement input (input.listen not set)"));
}

std::chrono::nanoseconds AlertsNode::tick_period() const { return std::chrono::milliseconds(100); }

void AlertsNode::on_wake() {
  status_reader_.take([&](const shipauto::StabilityStatus& s, const auto&) {
    if (s.vessel_id() != config_.vessel_id) {
      if (dropped_.count("other vessel_id")) spdlog::warn("StabilityStatus of vessel '{}' ignored", s.vessel_id());
      return;
    }
    const int level = static_cast<int>(s.level());
    if (level < 0 || level > 3) {
      if (dropped_.count("level out of range"))
        spdlog::warn("StabilityStatus dropped: level {} is not one of NORMAL, CAUTION, WARNING, ALARM", level);
      return;
    }
    ++statuses_;
    if (level != last_level_) {
      spdlog::info("stability level {} ({})", level_name(static_cast<Level>(level)),
                   s.reason().empty() ? "no reason given" : s.reason());
      last_level_ = level;
    }
    manager_.set_level(static_cast<Level>(level), s.reason(), steady_s(), utc_ms());
  });
  send_due();
}

void AlertsNode::receive() {
  if (!receiver_) return;
  for (const std::string& datagram : receiver_->poll()) {
    const nmea::Datagram d = nmea::split_datagram(datagram);
    for (const std::string& line : d.lines) {
      auto parsed = nmea::parse_sentence(line);
      if (!parsed) {
        rejected_.add(parsed.problem().reason);
        spdlog::warn("received line rejected ({}): {}", nmea::reason_name(parsed.problem().reason),
                     parsed.problem().detail);
        continue;
      }
      const std::string what = manager_.on_sentence(parsed.value(), steady_s(), utc_ms());
      if (!what.empty()) spdlog::info("{}", what);
    }
  }
}

void AlertsNode::send_due() {
  const double now = steady_s();
  std::vector<std::string> sentences = manager_.due(now);
  for (std::string& s : manager_.periodic(now)) sentences.push_back(std::move(s));
  for (const std::string& sentence : sentences) {
    std::string datagram;
    if (config_.iec_61162_450) {
      line_count_ = line_count_ % 999 + 1;
      datagram.assign(nmea::kUdPbCHeader.data(), nmea::kUdPbCHeader.size());
      datagram += nmea::encode_tag_block({{'s', config_.source_id}, {'n', std::to_string(line_count_)}});
    }
    datagram += sentence;
    std::string error;
    const int failed = sender_.send(datagram, &error);
    ++datagrams_;
    if (failed > 0) {
      send_failures_ += static_cast<std::uint64_t>(failed);
      spdlog::warn("cannot send an alert sentence to {}", error);
    }
    // The cyclic ones (ALC, HBT) at debug level: they would fill the log.
    const bool cyclic = sentence.compare(3, 3, "ALC") == 0 || sentence.compare(3, 3, "HBT") == 0;
    spdlog::log(cyclic ? spdlog::level::debug : spdlog::level::info, "sent {}",
                sentence.substr(0, sentence.size() - 2));
  }
}

void AlertsNode::on_tick() {
  const double now = steady_s();
  const bool alive = status_reader_.counters().alive_writers.load() > 0;
  const bool was_active = manager_.monitor_lost().active;
  manager_.set_monitor_alive(alive, now, utc_ms());
  manager_.tick(now, utc_ms());
  if (manager_.monitor_lost().active != was_active)
    spdlog::log(manager_.monitor_lost().active ? spdlog::level::warn : spdlog::level::info, "stability monitor {}",
                manager_.monitor_lost().active ? "lost: no live StabilityStatus writer" : "back");
  receive();
  send_due();
}

void AlertsNode::on_stop() {
  spdlog::info("alerts: {} sentences sent, {} send failures, {}", manager_.counters().sentences_sent, send_failures_,
               dropped_.summary());
}

std::string AlertsNode::status() const {
  const AlertCounters& c = manager_.counters();
  std::string rejects;
  for (int r = 0; r < nmea::kReasonCount; ++r) {
    const auto n = rejected_[static_cast<nmea::Reason>(r)];
    if (n > 0)
      rejects += std::string(rejects.empty() ? "" : ", ") + nmea::reason_name(static_cast<nmea::Reason>(r)) + " " +
                 std::to_string(n);
  }
  return "stability alert " + state_of(manager_.stability()) + ", monitor-lost alert " +
         state_of(manager_.monitor_lost()) + "; " + std::to_string(statuses_) + " StabilityStatus read, " +
         dropped_.summary() + "; " + std::to_string(c.sentences_sent) + " sentences sent (" +
         std::to_string(send_failures_) + " send failures); " + std::to_string(c.acks) + " acknowledged, " +
         std::to_string(c.acks_unknown) + " ACK/ACN for no alert of ours, " + std::to_string(c.repeats) +
         " repeats on request, " + std::to_string(c.refused) +
         " commands refused (ARC); received lines rejected: " + (rejects.empty() ? "none" : rejects);
}

}  // namespace shipauto::alerts
