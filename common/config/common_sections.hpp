#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/document.hpp"

namespace shipauto::config {

// `service:` — the part of every service's file that names it and sets its logging.
struct ServiceSettings {
  std::string name;
  std::string log_level = "info";   // trace, debug, info, warn, error, critical, off
  double status_log_period_s = 10;  // how often the service logs its counters
};

// `dds.security:` — DDS Security builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC).
struct SecuritySettings {
  bool enabled = false;
  std::string identity_ca, cert, key, permissions_ca, governance, permissions;  // file paths
};

// `dds:` — participant and transports.
struct DdsSettings {
  int domain_id = 0;
  bool udp = true;
  bool shm = true;
  std::vector<std::string> interfaces;     // IPv4 addresses to bind UDP to (empty: all)
  std::vector<std::string> initial_peers;  // "host" or "host:port"
  // Transport sizes, tuned for a reliable stream of tens of thousands of samples/s between
  // processes (tests/bench/bench_recorder_throughput.cpp; with Fast DDS's own defaults,
  // 512 KiB and 512 messages, a burst of a few hundred samples overflows them). Both ends
  // use them: the segment is the sender's, the port queue the receiver's.
  double shm_segment_mb = 8;           // MiB of shared memory per participant (committed at start)
  int shm_port_queue_capacity = 8192;  // messages a receiving SHM port holds before dropping
  int udp_send_buffer_kb = 4096;       // KiB, SO_SNDBUF of the UDP sockets; 0: the system's default
  int udp_receive_buffer_kb = 4096;    // KiB, SO_RCVBUF; the kernel caps both at net.core.[rw]mem_max
  std::string discovery_server;        // "host:port" of a Fast DDS discovery server (empty: simple discovery)
  double lease_duration_s = 3.0;       // participant lease: a dead process leaves discovery after this
  double announcement_period_s = 1.0;
  // Reliable writers, at Fast DDS's defaults (tests/bench/LATENCY.md): without the HEARTBEAT
  // piggybacked on DATA a reader does less timer work per sample (Fast DDS wakes its event
  // thread per heartbeat); one-hop latency fell by a quarter in some runs here and not in
  // others, so it is a setting to measure on the target machine, not a shipped default.
  bool heartbeat_piggyback = true;  // a HEARTBEAT piggybacked on DATA
  double heartbeat_period_ms =
      3000;  // periodic HEARTBEAT of reliable writers: bounds repairs and acks when not piggybacked
  SecuritySettings security;
};

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

// One entry of `topics:` — the topic's name and its QoS, with the service's defaults.
struct TopicSettings {
  std::string name;
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int depth = 1;                   // KEEP_LAST depth per instance
  double deadline_ms = 0;          // 0: no deadline
  double liveliness_lease_ms = 0;  // 0: infinite (LIVELINESS AUTOMATIC)
  int max_instances = 64;          // keys kept per reader/writer
};

struct CommonSettings {
  ServiceSettings service;
  DdsSettings dds;
};

// Reads `service:` and `dds:` of a service file.
CommonSettings parse_common(Section root, const std::string& default_service_name);

// Reads `topics.<role>` with `defaults`; every key optional.
TopicSettings parse_topic(Section topics, const std::string& role, const TopicSettings& defaults);

std::string to_string(Reliability);
std::string to_string(Durability);

}  // namespace shipauto::config
