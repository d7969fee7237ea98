#include "tests/deploy/netns_hosts.hpp"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace shipauto::test::netns {

namespace {

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

const std::string& setpriv_binary() {
  static const std::string path = [] {
    for (const char* p : {"/usr/bin/setpriv", "/bin/setpriv"}) {
      if (executable(p)) return std::string(p);
    }
    return std::string();
  }();
  return path;
}

CommandResult ip(std::vector<std::string> args) {
  args.insert(args.begin(), ip_binary());
  return run(args);
}

std::string describe(const std::vector<std::string>& args, const CommandResult& r) {
  std::string text = "ip";
  for (const auto& a : args) text += " " + a;
  return text + " -> exit " + std::to_string(r.rc) + ": " + r.output;
}

// Failures that mean "this machine cannot do it", not "the test is wrong".
bool means_unavailable(const std::string& output) {
  for (const char* s : {"Operation not permitted", "Permission denied", "not supported", "Not supported",
                        "Unknown device type", "Read-only file system", "Function not implemented"}) {
    if (output.find(s) != std::string::npos) return true;
  }
  return false;
}

std::vector<pid_t> pids_in(const std::string& ns) {
  std::vector<pid_t> pids;
  std::istringstream in(ip({"netns", "pids", ns}).output);
  for (std::string line; std::getline(in, line);) {
    try {
      if (!line.empty()) pids.push_back(static_cast<pid_t>(std::stol(line)));
    } catch (const std::exception&) {
    }
  }
  return pids;
}

bool alive(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

}  // namespace

CommandResult run(const std::vector<std::string>& argv) {
  CommandResult result;
  if (argv.empty() || argv[0].empty()) {
    result.output = "no program to run";
    return result;
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    result.output = "pipe failed";
    return result;
  }
  std::vector<char*> args;
  std::vector<std::string> copy = argv;
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    result.output = "fork failed";
    return result;
  }
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof(buffer))) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    result.output.append(buffer, static_cast<size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

const std::string& ip_binary() {
  static const std::string path = [] {
    for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
      if (executable(p)) return std::string(p);
    }
    return std::string();
  }();
  return path;
}

std::vector<std::string> list_namespaces() {
  std::vector<std::string> names;
  std::istringstream in(ip({"netns", "list"}).output);
  for (std::string line; std::getline(in, line);) {
    const auto end = line.find(' ');  // "name (id: 3)"
    std::string name = line.substr(0, end);
    if (!name.empty()) names.push_back(name);
  }
  return names;
}

void delete_namespace(const std::string& ns) {
  // Only processes started in this namespace by a shipauto test can be in it.
  auto pids = pids_in(ns);
  for (pid_t pid : pids) ::kill(pid, SIGKILL);
  // A namespace lives on (with its links) while a process is in it: give them a moment.
  for (int i = 0; i < 200; ++i) {
    bool any = false;
    for (pid_t pid : pids) any = any || alive(pid);
    if (!any) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ip({"netns", "delete", ns});
}

Subnet::Subnet(std::string prefix, std::string tag, std::string subnet)
    : prefix_(std::move(prefix)),
      base_(prefix_ + "-" + std::to_string(getpid()) + "-" + tag),
      subnet_(std::move(subnet)) {}

Subnet::~Subnet() { remove(); }

std::string Subnet::create(const std::vector<std::string>& hosts, bool block_multicast, bool* unavailable) {
  *unavailable = false;
  if (ip_binary().empty()) {
    *unavailable = true;
    return "iproute2's ip is not installed";
  }
  if (geteuid() != 0) {
    *unavailable = true;
    return "network namespaces need root (euid " + std::to_string(geteuid()) + ")";
  }
  if (hosts.size() > 250) return "too many hosts";
  auto step = [&](const std::vector<std::string>& args) -> std::string {
    const auto r = ip(args);
    if (r.rc == 0) return "";
    *unavailable = means_unavailable(r.output);
    return describe(args, r);
  };
  std::string err;
  const std::string bridge = bridge_ns();
  made_.push_back(bridge);
  if (!(err = step({"netns", "add", bridge})).empty()) return err;
  // Without IGMP snooping every multicast frame is "unregistered", and ports with
  // mcast_flood off get none of them (broadcast, hence ARP, still floods).
  if (!(err =
            step({"-n", bridge, "link", "add", "br0", "type", "bridge", "mcast_snooping", block_multicast ? "0" : "1"}))
           .empty()) {
    return err;
  }
  if (!(err = step({"-n", bridge, "link", "set", "br0", "up"})).empty()) return err;
  for (size_t i = 0; i < hosts.size(); ++i) {
    Host h{hosts[i], base_ + "-" + hosts[i], subnet_ + "." + std::to_string(i + 1)};
    const std::string port = "p" + std::to_string(i + 1);
    made_.push_back(h.ns);
    if (!(err = step({"netns", "add", h.ns})).empty()) return err;
    // Both ends made where they belong: nothing passes through the root namespace.
    if (!(err = step({"-n", bridge, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", h.ns}))
             .empty()) {
      return err;
    }
    if (!(err = step({"-n", bridge, "link", "set", port, "master", "br0", "up"})).empty()) return err;
    if (!(err = step({"-n", h.ns, "addr", "add", h.address + "/24", "dev", "eth0"})).empty()) return err;
    if (!(err = step({"-n", h.ns, "link", "set", "eth0", "up"})).empty()) return err;
    if (!(err = step({"-n", h.ns, "link", "set", "lo", "up"})).empty()) return err;
    // A route (blackhole, unreachable) cannot stop it: with IP_MULTICAST_IF set, which Fast
    // DDS does, the kernel sends multicast on-link whatever the routing table says.
    if (block_multicast) {
      if (!(err = step({"-n", bridge, "link", "set", port, "type", "bridge_slave", "mcast_flood", "off"})).empty()) {
        return err;
      }
    }
    hosts_.push_back(h);
  }
  // veth carrier comes up asynchronously: wait until every eth0 reports LOWER_UP.
  for (const auto& h : hosts_) {
    bool up = false;
    for (int i = 0; i < 200 && !up; ++i) {
      up = ip({"-n", h.ns, "link", "show", "dev", "eth0"}).output.find("LOWER_UP") != std::string::npos;
      if (!up) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!up) return "eth0 of " + h.ns + " did not come up";
  }
  return "";
}

const Host& Subnet::host(const std::string& name) const {
  for (const auto& h : hosts_) {
    if (h.name == name) return h;
  }
  throw std::out_of_range("no host " + name);
}

std::vector<std::string> Subnet::exec_argv(const std::string& name, const std::vector<std::string>& argv) const {
  std::vector<std::string> out;
  if (!setpriv_binary().empty()) out = {setpriv_binary(), "--pdeathsig", "KILL"};
  out.insert(out.end(), {ip_binary(), "netns", "exec", host(name).ns});
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

LinkCounters Subnet::counters(const std::string& name, const std::string& dev) const {
  const auto r = ip({"-n", host(name).ns, "-s", "-j", "link", "show", "dev", dev});
  static const std::regex rx(R"re("rx":\{"bytes":(\d+),"packets":(\d+))re");
  static const std::regex tx(R"re("tx":\{"bytes":(\d+),"packets":(\d+))re");
  std::smatch mr, mt;
  if (r.rc != 0 || !std::regex_search(r.output, mr, rx) || !std::regex_search(r.output, mt, tx)) {
    throw std::runtime_error("cannot read the counters of " + dev + " in " + host(name).ns + ": " + r.output);
  }
  LinkCounters c;
  c.rx_bytes = std::stoull(mr[1]);
  c.rx_packets = std::stoull(mr[2]);
  c.tx_bytes = std::stoull(mt[1]);
  c.tx_packets = std::stoull(mt[2]);
  return c;
}

void Subnet::remove() {
  if (made_.empty()) return;
  const std::string bridge = bridge_ns();
  // Hosts first (their processes, then the veth pairs from the bridge side), the bridge last.
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
    if (*it == bridge) continue;
    for (pid_t pid : pids_in(*it)) ::kill(pid, SIGKILL);
  }
  for (size_t i = 1; i < made_.size(); ++i) ip({"-n", bridge, "link", "delete", "p" + std::to_string(i)});
  ip({"-n", bridge, "link", "delete", "br0"});
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) delete_namespace(*it);
  made_.clear();
  hosts_.clear();
}

std::vector<std::string> Subnet::leftovers() const {
  std::vector<std::string> out;
  for (const auto& ns : list_namespaces()) {
    if (ns.rfind(base_ + "-", 0) == 0) out.push_back(ns);
  }
  return out;
}

int Subnet::remove_stale(const std::string& prefix) {
  if (ip_binary().empty() || geteuid() != 0) return 0;
  int removed = 0;
  const std::string head = prefix + "-";
  for (const auto& ns : list_namespaces()) {
    if (ns.rfind(head, 0) != 0) continue;
    const auto dash = ns.find('-', head.size());
    long pid = 0;
    try {
      pid = std::stol(ns.substr(head.size(), dash - head.size()));
    } catch (const std::exception&) {
      continue;
    }
    if (pid <= 0 || pid == getpid() || alive(static_cast<pid_t>(pid))) continue;
    delete_namespace(ns);
    ++removed;
  }
  return removed;
}

}  // namespace shipauto::test::netns
