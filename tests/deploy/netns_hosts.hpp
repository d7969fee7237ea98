#pragma once

// Separate "computers" on one machine for deployment tests: network namespaces (one per
// host, each with its own lo and an eth0 on a test subnet) whose veth peers sit on a
// bridge in a namespace of its own, so nothing of the test is visible in (or routed by)
// the root namespace. Needs root and iproute2.
//
// Every namespace is named <prefix>-<pid>-<tag>-<host>: parallel runs do not clash, and
// leftovers of a run that died (its pid gone) can be recognised and removed.

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shipauto::test::netns {

struct CommandResult {
  int rc = -1;         // exit code, 128+signal if killed, -1 if it could not run
  std::string output;  // stdout and stderr
};

// Runs argv[0] (an absolute path) with argv, no shell, and waits for it.
CommandResult run(const std::vector<std::string>& argv);

// The absolute path of iproute2's `ip`, "" if none is installed.
const std::string& ip_binary();

struct LinkCounters {
  std::uint64_t rx_packets = 0;
  std::uint64_t tx_packets = 0;
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_bytes = 0;
};

struct Host {
  std::string name;     // e.g. "simulator"
  std::string ns;       // the namespace
  std::string address;  // its eth0 address, without prefix length
};

class Subnet {
 public:
  // `subnet` is the first three octets, e.g. "10.77.0"; the i-th host gets .(i+1)/24.
  Subnet(std::string prefix, std::string tag, std::string subnet = "10.77.0");
  ~Subnet();  // remove()
  Subnet(const Subnet&) = delete;
  Subnet& operator=(const Subnet&) = delete;

  // Makes the bridge namespace and one namespace per host. With `block_multicast` the
  // bridge forwards no multicast (snooping off, mcast_flood off on every port), so only
  // unicast and broadcast cross it.
  // Returns "" on success, else what failed; `*unavailable` is set when the failure means
  // namespaces / veth / bridges are not available here (not root, no kernel support, no
  // permission) rather than a bug. Whatever was made is removed by remove() anyway.
  std::string create(const std::vector<std::string>& hosts, bool block_multicast, bool* unavailable);

  const std::vector<Host>& hosts() const { return hosts_; }
  const Host& host(const std::string& name) const;  // throws std::out_of_range
  std::string bridge_ns() const { return base_ + "-bridge"; }

  // argv to run `argv` inside `host`'s namespace: setpriv --pdeathsig KILL (if installed,
  // so that a crashed test leaves no services behind) ip netns exec NS argv... . Both exec
  // in place: the process's pid is the service's pid, signals go straight to it.
  std::vector<std::string> exec_argv(const std::string& host, const std::vector<std::string>& argv) const;

  // Packet counters of `dev` in `host`'s namespace (throws if they cannot be read).
  LinkCounters counters(const std::string& host, const std::string& dev) const;

  // SIGKILLs whatever still runs in the namespaces, deletes the veth pairs, the bridge
  // and the namespaces. Idempotent.
  void remove();
  // This subnet's namespaces that still exist (empty after remove()).
  std::vector<std::string> leftovers() const;

  // Removes the namespaces named <prefix>-<pid>-... of processes that no longer run
  // (a crashed earlier run). Returns how many were removed.
  static int remove_stale(const std::string& prefix);

 private:
  std::string prefix_;
  std::string base_;  // <prefix>-<pid>-<tag>
  std::string subnet_;
  std::vector<Host> hosts_;
  std::vector<std::string> made_;  // namespaces made (or being made), in order
};

// Every namespace name `ip netns list` shows.
std::vector<std::string> list_namespaces();
// SIGKILLs the processes in `ns` and deletes it (errors ignored).
void delete_namespace(const std::string& ns);

}  // namespace shipauto::test::netns
