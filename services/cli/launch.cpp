#include "services/cli/launch.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>

#include "common/config/document.hpp"
#include "common/runtime/exit_codes.hpp"
#include "services/cli/finite.hpp"

namespace shipauto::cli {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// A line longer than this without a newline is written out in pieces of this size.
constexpr std::size_t kMaxLine = 64 * 1024;
// After the last child has been reaped, how long output still held open by its own
// children (e.g. a `sleep` of a shell script) is waited for.
constexpr auto kDrainGrace = std::chrono::milliseconds(500);
// Upper bound of one poll wait: children are also reaped by polling, not only on SIGCHLD.
constexpr auto kMaxPollWait = std::chrono::milliseconds(250);

const char* signal_abbrev(int sig) {
  switch (sig) {
    case SIGHUP: return "SIGHUP";
    case SIGINT: return "SIGINT";
    case SIGQUIT: return "SIGQUIT";
    case SIGILL: return "SIGILL";
    case SIGTRAP: return "SIGTRAP";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGKILL: return "SIGKILL";
    case SIGUSR1: return "SIGUSR1";
    case SIGSEGV: return "SIGSEGV";
    case SIGUSR2: return "SIGUSR2";
    case SIGPIPE: return "SIGPIPE";
    case SIGALRM: return "SIGALRM";
    case SIGTERM: return "SIGTERM";
    case SIGCHLD: return "SIGCHLD";
    case SIGCONT: return "SIGCONT";
    case SIGSTOP: return "SIGSTOP";
    case SIGTSTP: return "SIGTSTP";
    case SIGTTIN: return "SIGTTIN";
    case SIGTTOU: return "SIGTTOU";
    case SIGXCPU: return "SIGXCPU";
    case SIGXFSZ: return "SIGXFSZ";
    case SIGSYS: return "SIGSYS";
    default: return nullptr;
  }
}

// "SIGKILL", or "signal 42".
std::string signal_text(int sig) {
  const char* name = signal_abbrev(sig);
  return name != nullptr ? std::string(name) : "signal " + std::to_string(sig);
}

std::string errno_text(int err) { return std::strerror(err); }

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string self_exe_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return exe.parent_path().string();
}

std::vector<std::string> path_dirs() {
  std::vector<std::string> out;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return out;
  std::string all(path);
  std::size_t start = 0;
  while (true) {
    const std::size_t colon = all.find(':', start);
    std::string dir = all.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    out.push_back(dir.empty() ? "." : dir);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return out;
}

std::string absolute_normal(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return abs.lexically_normal().string();
}

struct Lookup {
  std::string path;     // absolute, when found
  std::string problem;  // otherwise
};

// Finds the program of `executable:`. With a '/': relative to the launch file. A bare name:
// the search dirs, the directory of the running binary, then PATH.
Lookup find_executable(const std::string& executable, const std::string& abs_file,
                       const std::vector<std::string>& search_dirs) {
  if (executable.find('/') != std::string::npos) {
    const std::string path = config::resolve_relative_to(abs_file, executable);
    std::error_code ec;
    if (!fs::exists(path, ec)) return {"", "no such file: " + path};
    if (fs::is_directory(path, ec)) return {"", "is a directory: " + path};
    if (!is_executable_file(path)) return {"", "not executable (no x permission): " + path};
    return {path, ""};
  }
  std::vector<std::string> dirs;
  for (const auto& d : search_dirs) dirs.push_back(absolute_normal(d));
  const std::string self = self_exe_dir();
  if (!self.empty()) dirs.push_back(self);
  const std::size_t named = dirs.size();
  for (const auto& d : path_dirs()) dirs.push_back(d);
  for (const auto& d : dirs) {
    const std::string candidate = (fs::path(d) / executable).string();
    if (is_executable_file(candidate)) return {absolute_normal(candidate), ""};
  }
  std::string where;
  for (std::size_t i = 0; i < named; ++i) where += (i > 0 ? ", " : "") + dirs[i];
  return {"", "program '" + executable + "' not found (looked in " + (where.empty() ? "" : where + " and ") +
                  "on PATH); give a path with '/' relative to the launch file, or install it"};
}

// An argument as a shell would need it, for the start-up line.
std::string shell_quote(const std::string& arg) {
  const bool plain = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("@%+=:,./-_", c) != nullptr;
  });
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

}  // namespace

std::vector<std::string> LaunchProcess::argv() const {
  std::vector<std::string> out{executable};
  if (!config.empty()) {
    out.push_back("--config");
    out.push_back(config);
  }
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

LaunchFile load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs) {
  config::Document doc = config::Document::load(file);
  const std::string abs_file = absolute_normal(file);
  LaunchFile out;
  out.file = file;
  out.directory = fs::path(abs_file).parent_path().string();

  config::Section root = doc.root();
  const bool has_launch = root.has("launch");
  if (!has_launch && doc.issues().empty()) {
    root.error("launch", "required section missing (launch: name, stop_timeout_s, output_dir, processes)");
  }
  config::Section launch = root.section("launch");
  out.name = launch.string("name", fs::path(file).stem().string());
  if (launch.has("name") && out.name.empty()) launch.error("name", "must not be empty");
  out.stop_timeout_s = launch.number("stop_timeout_s", 5.0, config::Range::non_negative(), "s");
  const std::string output_dir = launch.string("output_dir", "");
  if (!output_dir.empty()) out.output_dir = config::resolve_relative_to(abs_file, output_dir);

  const std::size_t issues_before = doc.issues().size();
  const bool has_processes = launch.has("processes");
  std::vector<config::Section> processes = launch.sections("processes");
  if (has_launch && !has_processes) {
    launch.error("processes", "required: the list of processes to start (name, executable, config, ...)");
  } else if (has_processes && processes.empty() && doc.issues().size() == issues_before) {
    launch.error("processes", "no processes: give at least one (name, executable, ...)");
  }

  std::map<std::string, std::string> seen;  // name -> path of the process that has it
  for (auto& s : processes) {
    LaunchProcess p;
    p.name = s.required_string("name");
    if (s.has("name")) {
      if (p.name.empty()) {
        s.error("name", "must not be empty");
      } else {
        const auto [it, inserted] = seen.emplace(p.name, s.path());
        if (!inserted) s.error("name", "duplicate process name '" + p.name + "' (already used by " + it->second + ")");
      }
    }
    const std::string executable = s.required_string("executable");
    if (s.has("executable")) {
      if (executable.empty()) {
        s.error("executable", "must not be empty");
      } else {
        Lookup found = find_executable(executable, abs_file, search_dirs);
        if (found.path.empty()) s.error("executable", found.problem);
        p.executable = found.path;
      }
    }
    const std::string cfg = s.string("config", "");
    if (!cfg.empty()) {
      p.config = config::resolve_relative_to(abs_file, cfg);
      std::error_code ec;
      if (!fs::exists(p.config, ec)) s.error("config", "config file not found: " + p.config);
      else if (fs::is_directory(p.config, ec)) s.error("config", "is a directory, not a config file: " + p.config);
    }
    p.args = s.strings("args", {});
    p.start_delay_s = s.number("start_delay_s", 0.0, config::Range::non_negative(), "s");
    p.required = s.boolean("required", true);
    out.processes.push_back(std::move(p));
  }
  doc.finish();
  return out;
}

std::vector<std::string> check_launch_file(const std::string& file, const std::vector<std::string>& search_dirs) {
  try {
    load_launch_file(file, search_dirs);
  } catch (const config::ConfigError& e) {
    std::vector<std::string> out;
    for (const auto& issue : e.issues()) out.push_back(issue.to_string());
    return out;
  } catch (const std::exception& e) {
    return {file + ": " + e.what()};
  }
  return {};
}

namespace {

struct Stream {
  int fd = -1;
  std::string buffer;
};

struct Child {
  enum class State { kNotStarted, kRunning, kEnded, kExecFailed };
  const LaunchProcess* spec = nullptr;
  State state = State::kNotStarted;
  pid_t pid = -1;
  int status = 0;        // from waitpid, when kEnded
  std::string problem;   // when kExecFailed
  bool term_sent = false;
  bool kill_sent = false;
  Stream out;
  Stream err;

  bool failed() const {
    if (state == State::kExecFailed) return true;
    if (state == State::kEnded) return !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return false;
  }
  std::string how_ended() const {
    switch (state) {
      case State::kNotStarted: return "not started";
      case State::kRunning: return "running";
      case State::kExecFailed: return "cannot execute: " + problem;
      case State::kEnded:
        if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
        if (WIFSIGNALED(status)) return "killed by " + signal_text(WTERMSIG(status));
        return "ended (status " + std::to_string(status) + ")";
    }
    return "";
  }
};

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Writes one whole line "[name] text" to stdout and flushes it.
void emit_line(const std::string& name, const char* data, std::size_t size) {
  if (size > 0 && data[size - 1] == '\r') --size;
  std::string line;
  line.reserve(name.size() + size + 4);
  line += '[';
  line += name;
  line += "] ";
  line.append(data, size);
  line += '\n';
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

// Writes the complete lines of the buffer (and, at the end of the stream, the rest).
void emit_lines(Stream& s, const std::string& name, bool eof) {
  std::size_t start = 0;
  while (true) {
    const std::size_t nl = s.buffer.find('\n', start);
    if (nl == std::string::npos) break;
    emit_line(name, s.buffer.data() + start, nl - start);
    start = nl + 1;
  }
  s.buffer.erase(0, start);
  while (s.buffer.size() >= kMaxLine) {
    emit_line(name, s.buffer.data(), kMaxLine);
    s.buffer.erase(0, kMaxLine);
  }
  if (eof && !s.buffer.empty()) {
    emit_line(name, s.buffer.data(), s.buffer.size());
    s.buffer.clear();
  }
}

// One read of a stream; false when it has ended (the fd is then closed).
bool read_once(Stream& s, const std::string& name) {
  if (s.fd < 0) return false;
  char chunk[16384];
  while (true) {
    const ssize_t n = ::read(s.fd, chunk, sizeof chunk);
    if (n > 0) {
      s.buffer.append(chunk, static_cast<std::size_t>(n));
      emit_lines(s, name, false);
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    emit_lines(s, name, true);
    close_fd(s.fd);
    return false;
  }
}

// Reads what is in the pipe now (bounded, so a chatty grandchild cannot hold us).
void read_available(Stream& s, const std::string& name) {
  for (int i = 0; i < 64 && s.fd >= 0; ++i) {
    pollfd p{s.fd, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return;
    if (!read_once(s, name)) return;
  }
}

void make_std_fds_open() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
      const int opened = ::open("/dev/null", O_RDWR);
      if (opened >= 0 && opened != fd) ::close(opened);
    }
  }
}

// In the forked child: make `fd` be `target`, inherited by the program.
void move_fd(int fd, int target) {
  if (fd == target) {
    ::fcntl(fd, F_SETFD, 0);
  } else {
    ::dup2(fd, target);
  }
}

void close_fds_from(unsigned first, unsigned last) {
  if (first > last) return;
#ifdef SYS_close_range
  if (::syscall(SYS_close_range, first, last, 0) == 0) return;
#endif
  const long max_fd = ::sysconf(_SC_OPEN_MAX);
  const unsigned limit = static_cast<unsigned>(std::min<long>(max_fd > 0 ? max_fd : 1024, 65536));
  for (unsigned fd = first; fd <= last && fd < limit; ++fd) ::close(static_cast<int>(fd));
}

class Launcher {
 public:
  Launcher(const LaunchFile& launch, const LaunchOptions& options) : launch_(launch), options_(options) {
    for (const auto& p : launch_.processes) {
      Child c;
      c.spec = &p;
      children_.push_back(std::move(c));
    }
  }

  ~Launcher() {
    // Safety net (an exception in run): nobody is left running or unreaped.
    for (auto& c : children_) {
      if (c.state == Child::State::kRunning) {
        ::kill(c.pid, SIGKILL);
        int status = 0;
        while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
        }
        c.state = Child::State::kEnded;
        c.status = status;
      }
      close_fd(c.out.fd);
      close_fd(c.err.fd);
    }
    close_fd(devnull_);
    close_fd(signal_fd_);
    if (signals_set_) {
      ::sigaction(SIGPIPE, &old_sigpipe_, nullptr);
      ::sigaction(SIGCHLD, &old_sigchld_, nullptr);
      ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    }
  }

  int run() {
    make_std_fds_open();
    devnull_ = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    if (devnull_ < 0) {
      spdlog::error("launch: cannot open /dev/null: {}", errno_text(errno));
      return runtime::kExitRuntimeFailure;
    }
    if (!setup_signals()) return runtime::kExitRuntimeFailure;

    spdlog::info("launch: {}: starting {} process(es) from {}{}", launch_.name, children_.size(), launch_.file,
                 options_.duration_s > 0 ? fmt::format(", stopping after {} s", options_.duration_s)
                                         : std::string(", until SIGINT/SIGTERM"));
    const auto t0 = Clock::now();
    std::optional<Clock::time_point> end_at;
    if (options_.duration_s > 0) end_at = t0 + to_duration(options_.duration_s);
    std::size_t next = 0;
    Clock::time_point next_start_at = t0 + to_duration(children_.empty() ? 0.0 : children_[0].spec->start_delay_s);
    std::optional<Clock::time_point> drain_until;

    while (true) {
      auto now = Clock::now();
      while (!stopping_ && next < children_.size() && now >= next_start_at) {
        start(children_[next]);
        ++next;
        now = Clock::now();
        if (next < children_.size()) next_start_at = now + to_duration(children_[next].spec->start_delay_s);
      }
      reap();
      now = Clock::now();
      if (!stopping_ && end_at && now >= *end_at) {
        begin_stop(fmt::format("the duration of {} s has elapsed", options_.duration_s), next);
      }
      if (!stopping_ && next == children_.size() && running_count() == 0) {
        spdlog::info("launch: every process has ended");
        stopping_ = true;
        kill_at_ = now;
      }
      if (stopping_ && !kill_sent_ && now >= kill_at_ && running_count() > 0) kill_remaining();
      if (stopping_ && running_count() == 0) {
        if (!drain_until) drain_until = now + kDrainGrace;
        if (open_streams() == 0 || now >= *drain_until) break;
      }

      // Wait for output, a signal, or the next deadline.
      Clock::time_point wake = now + kMaxPollWait;
      if (!stopping_ && next < children_.size()) wake = std::min(wake, next_start_at);
      if (!stopping_ && end_at) wake = std::min(wake, *end_at);
      if (stopping_ && !kill_sent_) wake = std::min(wake, kill_at_);
      if (drain_until) wake = std::min(wake, *drain_until);
      const auto wait_ms = std::chrono::duration_cast<std::chrono::milliseconds>(wake - now).count();
      poll_once(static_cast<int>(std::max<long long>(0, wait_ms) + (wake > now ? 1 : 0)), next);
    }

    for (auto& c : children_) {
      emit_lines(c.out, c.spec->name, true);
      emit_lines(c.err, c.spec->name, true);
      close_fd(c.out.fd);
      close_fd(c.err.fd);
    }
    drain_signals();
    return summarize();
  }

 private:
  static Clock::duration to_duration(double seconds) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }

  bool setup_signals() {
    sigemptyset(&blocked_);
    sigaddset(&blocked_, SIGINT);
    sigaddset(&blocked_, SIGTERM);
    sigaddset(&blocked_, SIGCHLD);
    if (::pthread_sigmask(SIG_BLOCK, &blocked_, &old_mask_) != 0) {
      spdlog::error("launch: cannot block signals");
      return false;
    }
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    struct sigaction deflt {};
    deflt.sa_handler = SIG_DFL;
    sigemptyset(&deflt.sa_mask);
    // SIGPIPE ignored: a closed stdout must not kill the launcher and orphan the children.
    // SIGCHLD default: an inherited SIG_IGN would make the kernel reap the children for us.
    ::sigaction(SIGPIPE, &ignore, &old_sigpipe_);
    ::sigaction(SIGCHLD, &deflt, &old_sigchld_);
    signals_set_ = true;
    signal_fd_ = ::signalfd(-1, &blocked_, SFD_NONBLOCK | SFD_CLOEXEC);
    if (signal_fd_ < 0) {
      spdlog::error("launch: signalfd: {}", errno_text(errno));
      return false;
    }
    return true;
  }

  void start(Child& c) {
    const LaunchProcess& p = *c.spec;
    const std::vector<std::string> args = p.argv();
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::string command;
    for (const auto& a : args) command += (command.empty() ? "" : " ") + shell_quote(a);

    int out_pipe[2] = {-1, -1};
    int err_pipe[2] = {-1, -1};
    int exec_pipe[2] = {-1, -1};
    if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0 || ::pipe2(exec_pipe, O_CLOEXEC) != 0) {
      const int e = errno;
      for (int* fds : {out_pipe, err_pipe, exec_pipe}) {
        close_fd(fds[0]);
        close_fd(fds[1]);
      }
      fail_to_start(c, "cannot create pipes: " + errno_text(e));
      return;
    }
    const char* dir = launch_.directory.c_str();
    const pid_t parent = ::getpid();
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      // The child: async-signal-safe calls only until exec.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the launcher killed hard: stop too
      if (::getppid() != parent) ::_exit(127);
      ::sigaction(SIGPIPE, &old_sigpipe_, nullptr);
      ::sigaction(SIGCHLD, &old_sigchld_, nullptr);
      ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
      move_fd(devnull_, 0);
      move_fd(out_pipe[1], 1);
      move_fd(err_pipe[1], 2);
      int report[2] = {0, 0};  // {stage, errno}: 0 chdir, 1 exec
      if (::chdir(dir) != 0) {
        report[1] = errno;
        (void)!::write(exec_pipe[1], report, sizeof report);
        ::_exit(127);
      }
      const unsigned keep = static_cast<unsigned>(exec_pipe[1]);
      if (keep > 3) close_fds_from(3, keep - 1);
      close_fds_from(keep + 1, ~0U);
      ::execv(argv[0], argv.data());
      report[0] = 1;
      report[1] = errno;
      (void)!::write(exec_pipe[1], report, sizeof report);
      ::_exit(127);
    }
    const int fork_errno = errno;
    close_fd(out_pipe[1]);
    close_fd(err_pipe[1]);
    close_fd(exec_pipe[1]);
    if (pid < 0) {
      close_fd(out_pipe[0]);
      close_fd(err_pipe[0]);
      close_fd(exec_pipe[0]);
      fail_to_start(c, "fork: " + errno_text(fork_errno));
      return;
    }
    int report[2] = {0, 0};
    ssize_t got = 0;
    while ((got = ::read(exec_pipe[0], report, sizeof report)) < 0 && errno == EINTR) {
    }
    close_fd(exec_pipe[0]);
    if (got > 0) {
      // exec (or chdir) failed: the child has exited with 127; reap it now.
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      close_fd(out_pipe[0]);
      close_fd(err_pipe[0]);
      const std::string what = report[0] == 0 ? "cannot change to directory " + launch_.directory
                                              : p.executable;
      c.pid = pid;
      fail_to_start(c, what + ": " + errno_text(report[1]));
      return;
    }
    ::fcntl(out_pipe[0], F_SETFL, O_NONBLOCK);
    ::fcntl(err_pipe[0], F_SETFL, O_NONBLOCK);
    c.out.fd = out_pipe[0];
    c.err.fd = err_pipe[0];
    c.pid = pid;
    c.state = Child::State::kRunning;
    spdlog::info("launch: started {} (pid {}): {}", p.name, pid, command);
  }

  void fail_to_start(Child& c, const std::string& problem) {
    c.state = Child::State::kExecFailed;
    c.problem = problem;
    spdlog::error("launch: cannot execute {}: {}{}", c.spec->name, problem,
                  c.spec->required ? "" : " (not required: the launch goes on)");
  }

  // Collects every child that has ended, after reading what it wrote.
  void reap() {
    for (auto& c : children_) {
      if (c.state != Child::State::kRunning) continue;
      int status = 0;
      pid_t r;
      while ((r = ::waitpid(c.pid, &status, WNOHANG)) < 0 && errno == EINTR) {
      }
      if (r == 0) continue;
      if (r < 0) {
        // ECHILD: someone else reaped it; nothing more to know.
        spdlog::warn("launch: {} (pid {}): waitpid: {}", c.spec->name, c.pid, errno_text(errno));
        c.state = Child::State::kEnded;
        c.status = 0xff00;  // counts as exit 255
        continue;
      }
      read_available(c.out, c.spec->name);
      read_available(c.err, c.spec->name);
      c.state = Child::State::kEnded;
      c.status = status;
      report_end(c);
    }
  }

  void report_end(const Child& c) {
    std::string how;
    if (WIFEXITED(c.status)) {
      how = "exited with code " + std::to_string(WEXITSTATUS(c.status));
    } else if (WIFSIGNALED(c.status)) {
      const int sig = WTERMSIG(c.status);
      how = "killed by signal " + std::to_string(sig) + " (" + signal_text(sig) + ")";
      if (WCOREDUMP(c.status)) how += ", core dumped";
    } else {
      how = "ended with status " + std::to_string(c.status);
    }
    const std::string who = fmt::format("launch: {} (pid {})", c.spec->name, c.pid);
    if (stopping_) {
      spdlog::info("{} {}", who, how);
      return;
    }
    const std::size_t others = running_count();
    const std::string rest = others > 0 ? fmt::format("; {} other process(es) keep running", others) : "";
    const std::string note = c.spec->required ? "" : " (not required)";
    if (c.failed() && c.spec->required) {
      spdlog::error("{} {}{}", who, how, rest);
    } else {
      spdlog::warn("{} {}{}{}", who, how, note, rest);
    }
  }

  void begin_stop(const std::string& reason, std::size_t next) {
    stopping_ = true;
    kill_at_ = Clock::now() + to_duration(launch_.stop_timeout_s);
    spdlog::info("launch: stopping ({}): SIGTERM to every process in reverse start order, SIGKILL after {} s",
                 reason, launch_.stop_timeout_s);
    for (std::size_t i = next; i < children_.size(); ++i) {
      spdlog::info("launch: {} not started", children_[i].spec->name);
    }
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      if (it->state != Child::State::kRunning) continue;
      spdlog::info("launch: sending SIGTERM to {} (pid {})", it->spec->name, it->pid);
      if (::kill(it->pid, SIGTERM) == 0) it->term_sent = true;
    }
  }

  void kill_remaining() {
    kill_sent_ = true;
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      if (it->state != Child::State::kRunning) continue;
      spdlog::warn("launch: {} (pid {}) still running {} s after SIGTERM: sending SIGKILL", it->spec->name, it->pid,
                   launch_.stop_timeout_s);
      if (::kill(it->pid, SIGKILL) == 0) it->kill_sent = true;
    }
  }

  std::size_t running_count() const {
    return static_cast<std::size_t>(std::count_if(children_.begin(), children_.end(), [](const Child& c) {
      return c.state == Child::State::kRunning;
    }));
  }

  std::size_t open_streams() const {
    std::size_t n = 0;
    for (const auto& c : children_) n += (c.out.fd >= 0 ? 1 : 0) + (c.err.fd >= 0 ? 1 : 0);
    return n;
  }

  void poll_once(int timeout_ms, std::size_t next) {
    std::vector<pollfd> fds;
    std::vector<std::pair<Stream*, const std::string*>> streams;
    fds.push_back(pollfd{signal_fd_, POLLIN, 0});
    for (auto& c : children_) {
      for (Stream* s : {&c.out, &c.err}) {
        if (s->fd < 0) continue;
        fds.push_back(pollfd{s->fd, POLLIN, 0});
        streams.emplace_back(s, &c.spec->name);
      }
    }
    const int n = ::poll(fds.data(), fds.size(), timeout_ms);
    if (n < 0) {
      if (errno != EINTR) spdlog::warn("launch: poll: {}", errno_text(errno));
      return;
    }
    if (n == 0) return;
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents != 0) read_once(*streams[i - 1].first, *streams[i - 1].second);
    }
    if (fds[0].revents != 0) handle_signals(next);
  }

  void handle_signals(std::size_t next) {
    signalfd_siginfo info{};
    while (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      const int sig = static_cast<int>(info.ssi_signo);
      if (sig == SIGCHLD) continue;  // reaped at the top of the loop
      if (!stopping_) {
        begin_stop(signal_text(sig) + " received", next);
      } else if (!kill_sent_ && running_count() > 0) {
        spdlog::warn("launch: {} received again while stopping: killing the processes left now", signal_text(sig));
        kill_at_ = Clock::now();
      }
    }
  }

  // Signals that came in after the end are consumed, not delivered when the mask is restored.
  void drain_signals() {
    signalfd_siginfo info{};
    while (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    }
  }

  int summarize() {
    std::vector<std::string> failed;
    for (const auto& c : children_) {
      const std::string how = c.how_ended();
      const std::string note = c.spec->required ? "" : " (not required)";
      if (c.failed() && c.spec->required) {
        spdlog::error("launch: {}: {}", c.spec->name, how);
        failed.push_back(c.spec->name);
      } else if (c.failed()) {
        spdlog::warn("launch: {}: {}{}", c.spec->name, how, note);
      } else {
        spdlog::info("launch: {}: {}{}", c.spec->name, how, note);
      }
    }
    if (failed.empty()) {
      spdlog::info("launch: {}: all required processes ended with exit code 0", launch_.name);
      return runtime::kExitOk;
    }
    std::string names;
    for (const auto& n : failed) names += (names.empty() ? "" : ", ") + n;
    spdlog::error("launch: {}: failed ({})", launch_.name, names);
    return runtime::kExitRuntimeFailure;
  }

  const LaunchFile& launch_;
  const LaunchOptions& options_;
  std::vector<Child> children_;
  int devnull_ = -1;
  int signal_fd_ = -1;
  sigset_t blocked_{};
  sigset_t old_mask_{};
  struct sigaction old_sigpipe_ {};
  struct sigaction old_sigchld_ {};
  bool signals_set_ = false;
  bool stopping_ = false;
  bool kill_sent_ = false;
  Clock::time_point kill_at_{};
};

}  // namespace

int run_launch(const LaunchOptions& options) {
  if (!std::isfinite(options.duration_s) || options.duration_s < 0) {
    std::cerr << "shipauto launch: the duration must be >= 0 s (0: until SIGINT/SIGTERM), got " << options.duration_s
              << std::endl;
    return runtime::kExitBadConfig;
  }
  LaunchFile launch;
  try {
    launch = load_launch_file(options.file, options.search_dirs);
  } catch (const config::ConfigError& e) {
    std::cerr << "shipauto launch: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  } catch (const std::exception& e) {
    std::cerr << "shipauto launch: " << options.file << ": " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }
  if (options.validate_only) {
    std::string names;
    for (const auto& p : launch.processes) names += (names.empty() ? "" : ", ") + p.name;
    std::cout << "shipauto launch: " << options.file << ": launch file OK (" << launch.processes.size()
              << " process(es): " << names << ")" << std::endl;
    return runtime::kExitOk;
  }
  if (!launch.output_dir.empty()) {
    std::error_code ec;
    fs::create_directories(launch.output_dir, ec);
    if (ec || !fs::is_directory(launch.output_dir, ec)) {
      spdlog::error("launch: cannot create output_dir {}: {}", launch.output_dir,
                    ec ? ec.message() : std::string("exists and is not a directory"));
      return runtime::kExitRuntimeFailure;
    }
  }
  try {
    Launcher launcher(launch, options);
    return launcher.run();
  } catch (const std::exception& e) {
    spdlog::critical("launch: {}", e.what());
    return runtime::kExitRuntimeFailure;
  }
}

void add_launch_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<LaunchOptions>();
  auto* cmd = app.add_subcommand("launch", "start the processes of a launch file; stop them on Ctrl-C/SIGTERM");
  cmd->add_option("file", o->file, "launch file (YAML)")->required();
  cmd->add_option("--duration", o->duration_s, "stop everything after S seconds (0: on SIGINT/SIGTERM)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_flag("--validate", o->validate_only, "check the launch file and every file it names, then exit");
  cmd->callback([&action, o] { action = [o] { return run_launch(*o); }; });
}

}  // namespace shipauto::cli
