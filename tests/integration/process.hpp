#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace shipauto::test {

// A child in a process group of its own, its stdout and stderr going to a log file, killed
// (SIGKILL) as a group: for programs that start others and do not stop them on SIGTERM
// (gpsfake 3.22 leaves its gpsd running). argv[0] is the executable's path.
class ProcessGroup {
 public:
  ProcessGroup(std::vector<std::string> argv, const std::string& log_file);
  ~ProcessGroup() { kill_group(); }
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  void kill_group();  // SIGKILL to the group, and reap the leader; idempotent

 private:
  pid_t pid_ = -1;
};

// A child process of a test, its stdout and stderr going to a log file.
class Process {
 public:
  Process(std::vector<std::string> argv, const std::string& log_file);
  ~Process();  // SIGKILLs the child if it still runs
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // SIGTERM, then wait up to `timeout`; the exit code (128+signal if killed), nullopt on timeout.
  std::optional<int> terminate(std::chrono::milliseconds timeout, std::chrono::milliseconds* took = nullptr);
  void kill_hard();  // SIGKILL and reap
  std::optional<int> wait(std::chrono::milliseconds timeout);
  std::string log() const;

 private:
  pid_t pid_ = -1;
  std::string log_file_;
  std::optional<int> status_;
};

// Reads a whole file ("" if missing).
std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);
// Replaces every occurrence; fails the calling test (returns false) if there is none.
bool replace_all(std::string& text, const std::string& from, const std::string& to);
// A fresh directory under the build tree's testing area.
std::string make_temp_dir(const std::string& name);

// A UDP port on 127.0.0.1 that the OS reports free now (bound to port 0, then released):
// a test hands it to a server it starts, and retries with another if the server lost it.
int free_udp_port();
// True once some socket of this machine is bound to UDP `port` (from /proc/net/udp{,6}):
// a test waits for this instead of sleeping after it starts a server.
bool udp_port_bound(int port);

}  // namespace shipauto::test
