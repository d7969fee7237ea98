#include "common/dds/participant.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>
#include <netdb.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/dds/shm_ports.hpp"

namespace shipauto::dds {

// Makes refused participants visible: Fast DDS reports a failed authentication only to
// the participant's listener.
class ParticipantWatch : public fdds::DomainParticipantListener {
 public:
  explicit ParticipantWatch(fdds::DomainParticipantListener* extra) : extra_(extra) {}

  void on_participant_discovery(fdds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (extra_) extra_->on_participant_discovery(p, std::move(info));
  }
  void on_publisher_discovery(fdds::DomainParticipant* p,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (extra_) extra_->on_publisher_discovery(p, std::move(info));
  }
  void on_subscriber_discovery(fdds::DomainParticipant* p,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (extra_) extra_->on_subscriber_discovery(p, std::move(info));
  }
  void onParticipantAuthentication(fdds::DomainParticipant* p,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    std::ostringstream guid;
    guid << info.guid;
    if (info.status == Info::UNAUTHORIZED_PARTICIPANT) {
      const auto n = ++refused;
      spdlog::warn("DDS Security: refused participant {} (authentication failed; {} refused so far)", guid.str(), n);
    } else {
      spdlog::info("DDS Security: participant {} authenticated", guid.str());
    }
    if (extra_) extra_->onParticipantAuthentication(p, std::move(info));
  }
  std::atomic<std::uint64_t> refused{0};

 private:
  fdds::DomainParticipantListener* extra_ = nullptr;
};

namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Resolves a host name or dotted address to an IPv4 dotted address.
std::string resolve_ipv4(const std::string& host) {
  in_addr addr{};
  if (inet_pton(AF_INET, host.c_str(), &addr) == 1) return host;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* result = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &result) != 0 || result == nullptr) {
    throw std::runtime_error("dds: cannot resolve host '" + host + "' to an IPv4 address");
  }
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(result->ai_addr)->sin_addr, text, sizeof(text));
  freeaddrinfo(result);
  return text;
}

Locator_t make_locator(const std::string& host_port, bool port_required) {
  Locator_t locator;
  const auto colon = host_port.rfind(':');
  std::string host = host_port;
  uint32_t port = 0;  // 0: Fast DDS derives the well-known ports of the domain
  if (colon != std::string::npos) {
    host = host_port.substr(0, colon);
    port = static_cast<uint32_t>(std::stoul(host_port.substr(colon + 1)));
  } else if (port_required) {
    throw std::runtime_error("dds: '" + host_port + "' needs a port");
  }
  IPLocator::setIPv4(locator, resolve_ipv4(host));
  locator.port = port;
  return locator;
}

// The kernel silently caps SO_SNDBUF/SO_RCVBUF at net.core.wmem_max/rmem_max: say so (at
// info level: Debian's default cap, 208 KiB, is below our default, and SHM carries the
// traffic between processes of one host anyway).
void log_if_capped(int requested_kb, const char* sysctl, const char* key) {
  if (requested_kb <= 0) return;
  std::ifstream in(std::string("/proc/sys/net/core/") + sysctl);
  long long max_bytes = 0;
  if (!(in >> max_bytes) || max_bytes >= static_cast<long long>(requested_kb) * 1024) return;
  spdlog::info(
      "dds.transports.{} is {} KiB but the kernel caps socket buffers at net.core.{} = {} KiB; "
      "raise it (sysctl -w net.core.{}={}) for the configured size",
      key, requested_kb, sysctl, max_bytes / 1024, sysctl, static_cast<long long>(requested_kb) * 1024);
}

eprosima::fastrtps::Duration_t seconds(double s) { return eprosima::fastrtps::Duration_t(s); }

void add_property(fdds::DomainParticipantQos& qos, const std::string& name, const std::string& value) {
  qos.properties().properties().emplace_back(name, value);
}

}  // namespace

fdds::DomainParticipantQos participant_qos(const config::DdsSettings& settings, const std::string& name,
                                           bool all_discovery) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = seconds(settings.lease_duration_s);
  discovery.leaseDuration_announcementperiod = seconds(settings.announcement_period_s);

  qos.transport().use_builtin_transports = false;
  if (settings.udp) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = settings.interfaces;
    // With an initial peer without port, Fast DDS opens this many participant ports per
    // peer; a bridge computer may run all six shipauto processes.
    udp->maxInitialPeersRange = 16;
    // 0 keeps the system's default (Fast DDS then reads it from a socket).
    udp->sendBufferSize = static_cast<uint32_t>(settings.udp_send_buffer_kb) * 1024u;
    udp->receiveBufferSize = static_cast<uint32_t>(settings.udp_receive_buffer_kb) * 1024u;
    qos.transport().user_transports.push_back(udp);
  }
  if (settings.shm) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    // Fast DDS's defaults (512 KiB, 512 messages) overflow under a reliable stream of a few
    // thousand samples/s: dropped messages then wait for heartbeats (docs/FASTDDS_NOTES.md).
    // The largest message stays Fast DDS's default (512 KiB), which the segment (>= 0.5 MiB) holds.
    shm->segment_size(static_cast<uint32_t>(settings.shm_segment_mb * 1024 * 1024));
    shm->port_queue_capacity(static_cast<uint32_t>(settings.shm_port_queue_capacity));
    qos.transport().user_transports.push_back(shm);
  }
  for (const auto& peer : settings.initial_peers) {
    qos.wire_protocol().builtin.initialPeersList.push_back(make_locator(peer, false));
  }
  if (!settings.discovery_server.empty()) {
    discovery.discoveryProtocol = all_discovery ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    // Server id 0: the prefix `fastdds discovery -i 0` uses.
    eprosima::fastdds::rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    server.metatrafficUnicastLocatorList.push_back(make_locator(settings.discovery_server, true));
    discovery.m_DiscoveryServers.push_back(server);
  }
  if (settings.security.enabled) {
    const auto& s = settings.security;
    const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
    const std::string access = "dds.sec.access.builtin.Access-Permissions.";
    add_property(qos, "dds.sec.auth.plugin", "builtin.PKI-DH");
    add_property(qos, auth + "identity_ca", "file://" + s.identity_ca);
    add_property(qos, auth + "identity_certificate", "file://" + s.cert);
    add_property(qos, auth + "private_key", "file://" + s.key);
    add_property(qos, "dds.sec.access.plugin", "builtin.Access-Permissions");
    add_property(qos, access + "permissions_ca", "file://" + s.permissions_ca);
    add_property(qos, access + "governance", "file://" + s.governance);
    add_property(qos, access + "permissions", "file://" + s.permissions);
    add_property(qos, "dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  return qos;
}

std::string check_security_files(const config::SecuritySettings& s) {
  if (!s.enabled) return "";
  std::string problems;
  const std::pair<const char*, const std::string*> files[] = {{"identity_ca", &s.identity_ca},
                                                              {"cert", &s.cert},
                                                              {"key", &s.key},
                                                              {"permissions_ca", &s.permissions_ca},
                                                              {"governance", &s.governance},
                                                              {"permissions", &s.permissions}};
  for (const auto& [key, path] : files) {
    std::ifstream in(*path);
    if (!in) problems += std::string(problems.empty() ? "" : "; ") + "dds.security." + key + ": cannot read " + *path;
  }
  return problems;
}

Participant::Participant(const config::DdsSettings& settings, const std::string& name,
                         fdds::DomainParticipantListener* extra)
    : watch_(std::make_unique<ParticipantWatch>(extra)), domain_id_(settings.domain_id), settings_(settings) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (settings.security.enabled) {
    const std::string problems = check_security_files(settings.security);
    if (!problems.empty()) throw SecurityError("DDS Security: " + problems);
  }
  if (settings.udp) {
    log_if_capped(settings.udp_send_buffer_kb, "wmem_max", "udp_send_buffer_kb");
    log_if_capped(settings.udp_receive_buffer_kb, "rmem_max", "udp_receive_buffer_kb");
  }
  if (settings.shm) {
    for (const BrokenPort& p : clear_broken_shm_ports(settings.domain_id)) {
      if (p.removed)
        spdlog::warn(
            "removed {}: a Fast DDS shared-memory port file left {} by a process killed while creating it (it "
            "would hang this participant's start-up)",
            p.path, p.state);
      else if (!p.error.empty())
        spdlog::error(
            "cannot remove {} ({}): a Fast DDS shared-memory port file left {}, on which start-up may hang; remove "
            "it by hand",
            p.path, p.error, p.state);
    }
    const ShmCleanup dead = release_dead_shm_locks(settings.domain_id);
    const auto port_list = [](const std::vector<unsigned>& ports) {
      std::string out;
      for (unsigned port : ports) out += (out.empty() ? "" : ", ") + std::to_string(port);
      return out;
    };
    if (!dead.released_ports.empty())
      spdlog::info(
          "shared memory: port(s) {} of domain {} were regenerated by their writers after their reader died: "
          "released the dead reader's lock so that this participant listens where the writers write",
          port_list(dead.released_ports), settings.domain_id);
    if (!dead.removed_ports.empty() || !dead.removed_segments.empty())
      spdlog::info(
          "shared memory: removed what dead processes left in /dev/shm: {} port(s) of domain {}{}{}, {} segment(s)",
          dead.removed_ports.size(), settings.domain_id, dead.removed_ports.empty() ? "" : " ",
          dead.removed_ports.empty() ? "" : "(" + port_list(dead.removed_ports) + ")", dead.removed_segments.size());
    for (const std::string& e : dead.errors) spdlog::warn("shared memory clean-up: {}", e);
  }
  participant_ = factory->create_participant(settings.domain_id, participant_qos(settings, name, extra != nullptr),
                                             watch_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr && settings.security.enabled) {
    throw SecurityError(
        "DDS Security refused the configured files: the certificate must be signed by dds.security.identity_ca, "
        "the governance and permissions documents signed by dds.security.permissions_ca and unmodified, and the "
        "permissions must grant the certificate's subject (" +
        settings.security.cert + ", " + settings.security.permissions + ")");
  }
  if (participant_ == nullptr) {
    throw std::runtime_error("dds: cannot create the participant on domain " + std::to_string(settings.domain_id));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw std::runtime_error("dds: cannot create publisher/subscriber");
  }
  std::string transports = std::string(settings.udp ? "UDPv4" : "") + (settings.udp && settings.shm ? "+" : "") +
                           (settings.shm ? "SHM" : "");
  if (settings.shm) {
    transports +=
        fmt::format(", SHM segment {:g} MiB, port queue {}", settings.shm_segment_mb, settings.shm_port_queue_capacity);
  }
  spdlog::info("DDS participant '{}' on domain {} ({}{}{}{})", name, settings.domain_id, transports,
               settings.initial_peers.empty() ? "" : ", initial peers set",
               settings.discovery_server.empty() ? "" : ", discovery server " + settings.discovery_server,
               settings.security.enabled ? ", DDS Security on" : "");
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

std::uint64_t Participant::refused_participants() const { return watch_->refused.load(); }

fdds::Topic* Participant::topic(const std::string& topic_name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = topics_.find(topic_name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw std::runtime_error("dds: topic '" + topic_name + "' is used with two types: " +
                               it->second->get_type_name() + " and " + type.get_type_name());
    }
    return it->second;
  }
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("dds: cannot register type " + type_name);
    }
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("dds: cannot create topic " + topic_name);
  topics_.emplace(topic_name, topic);
  return topic;
}

}  // namespace shipauto::dds
