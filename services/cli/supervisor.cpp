#include "services/cli/supervisor.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

#include "common/runtime/exit_codes.hpp"
#include "common/runtime/unique_fd.hpp"
#include "services/cli/child_output.hpp"

namespace shipauto::cli {

namespace {

using Clock = std::chrono::steady_clock;
using runtime::UniqueFd;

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

}  // namespace

std::string signal_text(int sig) {
  const char* name = signal_abbrev(sig);
  return name != nullptr ? std::string(name) : "signal " + std::to_string(sig);
}

std::string shell_quote(const std::string& arg) {
  const bool plain = !arg.empty() && std::all_of(arg.begin(), arg.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("@%+=:,./-_", c) != nullptr;
  });
  if (plain) return arg;
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

namespace {

std::string errno_text(int err) { return std::strerror(err); }

struct Child {
  enum class State { kNotStarted, kRunning, kEnded, kExecFailed };
  explicit Child(const LaunchProcess& p) : spec(&p), out(p.name), err(p.name) {}

  const LaunchProcess* spec;
  State state = State::kNotStarted;
  pid_t pid = -1;
  int status = 0;       // from waitpid, when kEnded
  std::string problem;  // when kExecFailed
  bool term_sent = false;
  bool kill_sent = false;
  ChildOutput out;
  ChildOutput err;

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

void make_std_fds_open() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
      // The lowest free number: `fd` itself, which is then kept open for good.
      UniqueFd opened(::open("/dev/null", O_RDWR));
      if (opened.get() == fd) static_cast<void>(opened.release());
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

class Supervisor {
 public:
  Supervisor(const LaunchFile& launch, double duration_s) : launch_(launch), duration_s_(duration_s) {
    children_.reserve(launch_.processes.size());
    for (const auto& p : launch_.processes) children_.emplace_back(p);
  }
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  ~Supervisor() {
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
    }
    children_.clear();  // their pipes
    devnull_.reset();
    signal_fd_.reset();
    if (signals_set_) {
      ::sigaction(SIGPIPE, &old_sigpipe_, nullptr);
      ::sigaction(SIGCHLD, &old_sigchld_, nullptr);
      ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    }
  }

  int run() {
    make_std_fds_open();
    devnull_.reset(::open("/dev/null", O_RDWR | O_CLOEXEC));
    if (!devnull_) {
      spdlog::error("launch: cannot open /dev/null: {}", errno_text(errno));
      return runtime::kExitRuntimeFailure;
    }
    if (!setup_signals()) return runtime::kExitRuntimeFailure;

    spdlog::info(
        "launch: {}: starting {} process(es) from {}{}", launch_.name, children_.size(), launch_.file,
        duration_s_ > 0 ? fmt::format(", stopping after {} s", duration_s_) : std::string(", until SIGINT/SIGTERM"));
    const auto t0 = Clock::now();
    std::optional<Clock::time_point> end_at;
    if (duration_s_ > 0) end_at = t0 + to_duration(duration_s_);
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
        begin_stop(fmt::format("the duration of {} s has elapsed", duration_s_), next);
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
      c.out.finish();
      c.err.finish();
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
    signal_fd_.reset(::signalfd(-1, &blocked_, SFD_NONBLOCK | SFD_CLOEXEC));
    if (!signal_fd_) {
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

    // The child's stdout and stderr, and a pipe on which it reports a failed chdir or exec
    // (closed by a successful exec: O_CLOEXEC).
    UniqueFd out_r, out_w, err_r, err_w, exec_r, exec_w;
    if (!runtime::make_pipe(out_r, out_w, O_CLOEXEC) || !runtime::make_pipe(err_r, err_w, O_CLOEXEC) ||
        !runtime::make_pipe(exec_r, exec_w, O_CLOEXEC)) {
      fail_to_start(c, "cannot create pipes: " + errno_text(errno));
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
      move_fd(devnull_.get(), 0);
      move_fd(out_w.get(), 1);
      move_fd(err_w.get(), 2);
      int report[2] = {0, 0};  // {stage, errno}: 0 chdir, 1 exec
      if (::chdir(dir) != 0) {
        report[1] = errno;
        (void)!::write(exec_w.get(), report, sizeof report);
        ::_exit(127);
      }
      const unsigned keep = static_cast<unsigned>(exec_w.get());
      if (keep > 3) close_fds_from(3, keep - 1);
      close_fds_from(keep + 1, ~0U);
      ::execv(argv[0], argv.data());
      report[0] = 1;
      report[1] = errno;
      (void)!::write(exec_w.get(), report, sizeof report);
      ::_exit(127);
    }
    const int fork_errno = errno;
    out_w.reset();
    err_w.reset();
    exec_w.reset();
    if (pid < 0) {
      fail_to_start(c, "fork: " + errno_text(fork_errno));
      return;
    }
    int report[2] = {0, 0};
    ssize_t got = 0;
    while ((got = ::read(exec_r.get(), report, sizeof report)) < 0 && errno == EINTR) {
    }
    exec_r.reset();
    if (got > 0) {
      // exec (or chdir) failed: the child has exited with 127; reap it now.
      int status = 0;
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      out_r.reset();
      err_r.reset();
      const std::string what = report[0] == 0 ? "cannot change to directory " + launch_.directory : p.executable;
      c.pid = pid;
      fail_to_start(c, what + ": " + errno_text(report[1]));
      return;
    }
    ::fcntl(out_r.get(), F_SETFL, O_NONBLOCK);
    ::fcntl(err_r.get(), F_SETFL, O_NONBLOCK);
    c.out.attach(std::move(out_r));
    c.err.attach(std::move(err_r));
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
      c.out.read_available();
      c.err.read_available();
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
    spdlog::info("launch: stopping ({}): SIGTERM to every process in reverse start order, SIGKILL after {} s", reason,
                 launch_.stop_timeout_s);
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
    return static_cast<std::size_t>(std::count_if(children_.begin(), children_.end(),
                                                  [](const Child& c) { return c.state == Child::State::kRunning; }));
  }

  std::size_t open_streams() const {
    std::size_t n = 0;
    for (const auto& c : children_) n += (c.out.open() ? 1 : 0) + (c.err.open() ? 1 : 0);
    return n;
  }

  void poll_once(int timeout_ms, std::size_t next) {
    std::vector<pollfd> fds;
    std::vector<ChildOutput*> streams;
    fds.push_back(pollfd{signal_fd_.get(), POLLIN, 0});
    for (auto& c : children_) {
      for (ChildOutput* s : {&c.out, &c.err}) {
        if (!s->open()) continue;
        fds.push_back(pollfd{s->fd(), POLLIN, 0});
        streams.push_back(s);
      }
    }
    const int n = ::poll(fds.data(), fds.size(), timeout_ms);
    if (n < 0) {
      if (errno != EINTR) spdlog::warn("launch: poll: {}", errno_text(errno));
      return;
    }
    if (n == 0) return;
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (fds[i].revents != 0) streams[i - 1]->read_once();
    }
    if (fds[0].revents != 0) handle_signals(next);
  }

  void handle_signals(std::size_t next) {
    signalfd_siginfo info{};
    while (::read(signal_fd_.get(), &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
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
    while (::read(signal_fd_.get(), &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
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
  const double duration_s_;
  std::vector<Child> children_;
  UniqueFd devnull_;    // the children's stdin
  UniqueFd signal_fd_;  // SIGINT, SIGTERM, SIGCHLD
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

int supervise(const LaunchFile& launch, double duration_s) {
  Supervisor supervisor(launch, duration_s);
  return supervisor.run();
}

}  // namespace shipauto::cli
