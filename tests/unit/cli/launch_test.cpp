// `shipauto launch`: the launcher runs in a forked process (its own signal mask, its stdout
// and stderr in a file), with small shell scripts as the children.

#include "services/cli/launch.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "services/cli/child_output.hpp"
#include "services/cli/supervisor.hpp"

namespace shipauto::cli {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "shipauto-launch-XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = fs::canonical(templ).string();
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

void write_file(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A /bin/sh script, executable.
std::string write_script(const std::string& path, const std::string& body) {
  write_file(path, "#!/bin/sh\n" + body);
  ::chmod(path.c_str(), 0755);
  return path;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::size_t count_lines(const std::string& text, const std::string& exact) {
  std::size_t n = 0;
  for (const auto& l : lines_of(text)) n += l == exact ? 1 : 0;
  return n;
}

// Index of the first line containing `needle`, or -1.
int line_index(const std::string& text, const std::string& needle, int from = 0) {
  const auto lines = lines_of(text);
  for (int i = from; i < static_cast<int>(lines.size()); ++i) {
    if (lines[i].find(needle) != std::string::npos) return i;
  }
  return -1;
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 20000ms) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return condition();
}

struct LaunchRun {
  int rc = -1;
  std::string output;  // the launcher's stdout and stderr
  double seconds = 0;
};

// Runs run_launch in a forked process, its stdout and stderr in `dir/launcher.out`.
// `during` (optional) is called with the launcher's pid and the output file while it runs.
LaunchRun run_launcher(const TempDir& dir, const LaunchOptions& options,
                       const std::function<void(pid_t, const std::string&)>& during = {}) {
  const std::string out_file = dir / "launcher.out";
  std::fflush(stdout);
  std::fflush(stderr);
  std::cout.flush();
  std::cerr.flush();
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::close(fd);
    const int rc = run_launch(options);
    // The launcher leaves no zombie and restores the signal mask it found.
    if (::waitpid(-1, nullptr, WNOHANG) != -1 || errno != ECHILD) std::printf("TEST: CHILD LEFT UNREAPED\n");
    sigset_t mask;
    ::pthread_sigmask(SIG_SETMASK, nullptr, &mask);
    if (sigismember(&mask, SIGINT) || sigismember(&mask, SIGTERM) || sigismember(&mask, SIGCHLD)) {
      std::printf("TEST: SIGNAL MASK NOT RESTORED\n");
    }
    std::cout.flush();
    std::cerr.flush();
    std::fflush(stdout);
    std::fflush(stderr);
    ::_exit(rc);
  }
  LaunchRun run;
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return run;
  }
  if (during) during(pid, out_file);
  int status = 0;
  const bool ended = wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 60000ms);
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    ADD_FAILURE() << "the launcher did not end within 60 s";
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.output = read_file(out_file);
  run.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  EXPECT_FALSE(contains(run.output, "TEST: CHILD LEFT UNREAPED")) << run.output;
  EXPECT_FALSE(contains(run.output, "TEST: SIGNAL MASK NOT RESTORED")) << run.output;
  return run;
}

// A child that stops cleanly on SIGTERM, printing something first.
const char* kPolite =
    "trap 'echo \"$0 got TERM\"; exit 0' TERM\n"
    "echo \"up: $*\"\n"
    "while :; do sleep 0.05; done\n";

TEST(Launch, LinesArePrefixedAndWhole) {
  TempDir dir;
  write_script(dir / "chatty.sh",
               "i=0\n"
               "while [ $i -lt 100 ]; do echo \"out $i\"; echo \"err $i\" >&2; i=$((i+1)); done\n"
               "printf 'half-'; sleep 0.3; echo 'line'\n"
               "printf 'no newline at the end'\n");
  write_script(dir / "long.sh",
               "i=0\n"
               "while [ $i -lt 100 ]; do echo \"other $i\"; i=$((i+1)); done\n"
               "head -c 20000 /dev/zero | tr '\\0' x; echo\n");
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  name: lines\n"
             "  processes:\n"
             "    - {name: chatty, executable: ./chatty.sh}\n"
             "    - {name: long, executable: ./long.sh}\n");
  const LaunchRun run = run_launcher(dir, {dir / "launch.yaml", 0, {}, false});
  EXPECT_EQ(run.rc, 0) << run.output;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(count_lines(run.output, "[chatty] out " + std::to_string(i)), 1u) << i;
    EXPECT_EQ(count_lines(run.output, "[chatty] err " + std::to_string(i)), 1u) << i;
    EXPECT_EQ(count_lines(run.output, "[long] other " + std::to_string(i)), 1u) << i;
  }
  EXPECT_EQ(count_lines(run.output, "[chatty] half-line"), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[chatty] no newline at the end"), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[long] " + std::string(20000, 'x')), 1u);
  // Every line is either the launcher's own or one whole child line.
  const std::regex child_line(R"(^\[(chatty|long)\] (out \d+|err \d+|other \d+|half-line|no newline at the end)$)");
  for (const auto& line : lines_of(run.output)) {
    if (contains(line, "launch: ")) continue;
    if (line == "[long] " + std::string(20000, 'x')) continue;  // (std::regex recurses per character)
    EXPECT_TRUE(std::regex_match(line, child_line)) << "not a whole line: " << line.substr(0, 200);
  }
  EXPECT_TRUE(contains(run.output, "launch: every process has ended")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: chatty: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: long: exit 0")) << run.output;
}

TEST(Launch, DurationStopsEverythingInReverseOrderWithExitZero) {
  TempDir dir;
  write_script(dir / "bin/first.sh", kPolite);
  write_script(dir / "bin/second.sh",
               "trap 'echo \"second got TERM\"; exit 0' TERM\n"
               "echo \"cwd $(pwd)\"\n"
               "echo \"env $SHIPAUTO_LAUNCH_TEST_VALUE\"\n"
               "while :; do sleep 0.05; done\n");
  write_file(dir / "cfg/first.yaml", "anything: 1\n");
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  name: demo\n"
             "  stop_timeout_s: 5\n"
             "  output_dir: out/deep\n"
             "  processes:\n"
             "    - name: first\n"
             "      executable: first.sh\n"  // bare name: found in search_dirs
             "      config: cfg/first.yaml\n"
             "      args: [--flag, two words]\n"
             "    - name: second\n"
             "      executable: bin/second.sh\n"  // a path: relative to the launch file
             "      start_delay_s: 0.2\n");
  ::setenv("SHIPAUTO_LAUNCH_TEST_VALUE", "inherited-42", 1);
  const LaunchRun run = run_launcher(dir, {dir / "launch.yaml", 1.5, {dir / "bin"}, false});
  ::unsetenv("SHIPAUTO_LAUNCH_TEST_VALUE");
  EXPECT_EQ(run.rc, 0) << run.output;
  EXPECT_TRUE(fs::is_directory(dir / "out/deep"));
  EXPECT_TRUE(contains(run.output, "launch: started first (pid ")) << run.output;
  EXPECT_TRUE(contains(
      run.output, "): " + (dir / "bin/first.sh") + " --config " + (dir / "cfg/first.yaml") + " --flag 'two words'"))
      << run.output;
  EXPECT_EQ(count_lines(run.output, "[first] up: --config " + (dir / "cfg/first.yaml") + " --flag two words"), 1u)
      << run.output;
  EXPECT_EQ(count_lines(run.output, "[second] cwd " + dir.path()), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[second] env inherited-42"), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[first] " + (dir / "bin/first.sh") + " got TERM"), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[second] second got TERM"), 1u) << run.output;
  // The second one started after the first, and is stopped first.
  const int started_first = line_index(run.output, "launch: started first");
  const int started_second = line_index(run.output, "launch: started second");
  EXPECT_GE(started_first, 0);
  EXPECT_GT(started_second, started_first);
  const int term_second = line_index(run.output, "launch: sending SIGTERM to second");
  const int term_first = line_index(run.output, "launch: sending SIGTERM to first");
  EXPECT_GE(term_second, 0) << run.output;
  EXPECT_GT(term_first, term_second) << run.output;
  EXPECT_TRUE(contains(run.output, "the duration of 1.5 s has elapsed")) << run.output;
  EXPECT_FALSE(contains(run.output, "sending SIGKILL")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: first: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: second: exit 0")) << run.output;
  EXPECT_GE(run.seconds, 1.4);
  EXPECT_LT(run.seconds, 20.0);
}

TEST(Launch, ChildIgnoringSigtermIsKilledAfterStopTimeout) {
  TempDir dir;
  write_script(dir / "polite.sh", kPolite);
  write_script(dir / "stubborn.sh",
               "trap 'echo \"ignoring TERM\"' TERM\n"
               "echo ready\n"
               "while :; do sleep 0.05; done\n");
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  name: stubborn\n"
             "  stop_timeout_s: 0.5\n"
             "  processes:\n"
             "    - {name: polite, executable: ./polite.sh}\n"
             "    - {name: stubborn, executable: ./stubborn.sh}\n");
  const LaunchRun run = run_launcher(dir, {dir / "launch.yaml", 1.0, {}, false});
  EXPECT_EQ(run.rc, 1) << run.output;
  EXPECT_EQ(count_lines(run.output, "[stubborn] ready"), 1u) << run.output;
  EXPECT_EQ(count_lines(run.output, "[stubborn] ignoring TERM"), 1u) << run.output;
  EXPECT_TRUE(contains(run.output, "stubborn (pid ")) << run.output;
  EXPECT_TRUE(contains(run.output, "still running 0.5 s after SIGTERM: sending SIGKILL")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: stubborn: killed by SIGKILL")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: polite: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "failed (stubborn)")) << run.output;
}

TEST(Launch, ChildKilledFromOutsideIsReportedAndTheOthersKeepRunning) {
  TempDir dir;
  write_script(dir / "victim.sh",
               "echo $$ > victim.pid\n"
               "echo 'victim up'\n"
               "while :; do sleep 0.05; done\n");
  write_script(dir / "ticker.sh",
               "trap 'echo \"ticker got TERM\"; exit 0' TERM\n"
               "i=0\n"
               "while :; do echo \"tick $i\"; i=$((i+1)); sleep 0.05; done\n");
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  name: victim\n"
             "  processes:\n"
             "    - {name: ticker, executable: ./ticker.sh}\n"
             "    - {name: victim, executable: ./victim.sh}\n");
  pid_t victim = -1;
  const LaunchRun run =
      run_launcher(dir, {dir / "launch.yaml", 0, {}, false}, [&](pid_t launcher, const std::string& out) {
        ASSERT_TRUE(wait_until([&] {
          const std::string text = read_file(dir / "victim.pid");
          return !text.empty() && text.back() == '\n';
        }));
        victim = static_cast<pid_t>(std::stol(read_file(dir / "victim.pid")));
        ASSERT_EQ(::kill(victim, SIGKILL), 0);
        // Wait until the launcher has reported it and the ticker printed more lines after that.
        const bool more_ticks = wait_until([&] {
          const std::string text = read_file(out);
          const int reported = line_index(text, "killed by signal 9 (SIGKILL)");
          if (reported < 0) return false;
          const int tick = line_index(text, "[ticker] tick", reported);
          return tick >= 0 && line_index(text, "[ticker] tick", tick + 1) >= 0;
        });
        EXPECT_TRUE(more_ticks) << read_file(out);
        ::kill(launcher, SIGINT);  // as Ctrl-C would
      });
  EXPECT_EQ(run.rc, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: victim (pid " + std::to_string(victim) +
                                       ") killed by signal 9 (SIGKILL); 1 other process(es) keep running"))
      << run.output;
  EXPECT_TRUE(contains(run.output, "SIGINT received")) << run.output;
  EXPECT_EQ(count_lines(run.output, "[ticker] ticker got TERM"), 1u) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: ticker: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: victim: killed by SIGKILL")) << run.output;
}

TEST(Launch, ChildExitingNonZeroOnItsOwnFailsTheLaunchUnlessNotRequired) {
  TempDir dir;
  write_script(dir / "polite.sh", kPolite);
  write_script(dir / "fails.sh", "echo 'giving up'\nexit 3\n");
  write_script(dir / "optional.sh", "exit 4\n");
  const std::string head =
      "launch:\n"
      "  stop_timeout_s: 2\n"
      "  processes:\n"
      "    - {name: polite, executable: ./polite.sh}\n"
      "    - {name: optional, executable: ./optional.sh, required: false}\n";
  write_file(dir / "optional.yaml", head);
  write_file(dir / "failing.yaml", head + "    - {name: fails, executable: ./fails.sh}\n");

  const LaunchRun optional = run_launcher(dir, {dir / "optional.yaml", 1.0, {}, false});
  EXPECT_EQ(optional.rc, 0) << optional.output;
  EXPECT_TRUE(contains(optional.output, "launch: optional: exit 4 (not required)")) << optional.output;

  const LaunchRun failing = run_launcher(dir, {dir / "failing.yaml", 1.0, {}, false});
  EXPECT_EQ(failing.rc, 1) << failing.output;
  const int said = line_index(failing.output, "[fails] giving up");
  const int exited = line_index(failing.output, ") exited with code 3");
  EXPECT_GE(said, 0) << failing.output;
  EXPECT_GT(exited, said) << "the child's last output comes before its end\n" << failing.output;
  EXPECT_TRUE(contains(failing.output, "launch: fails: exit 3")) << failing.output;
  EXPECT_TRUE(contains(failing.output, "launch: polite: exit 0")) << failing.output;
}

TEST(Launch, ExecFailureIsReportedAndCountsAsFailed) {
  TempDir dir;
  write_script(dir / "polite.sh", kPolite);
  // Exists and is executable (so the file checks pass), but its interpreter does not exist.
  write_file(dir / "broken.sh", "#!/nonexistent/interpreter\necho never\n");
  ::chmod((dir / "broken.sh").c_str(), 0755);
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  processes:\n"
             "    - {name: broken, executable: ./broken.sh}\n"
             "    - {name: polite, executable: ./polite.sh}\n");
  const LaunchRun run = run_launcher(dir, {dir / "launch.yaml", 1.0, {}, false});
  EXPECT_EQ(run.rc, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "cannot execute broken: " + (dir / "broken.sh") + ": No such file or directory"))
      << run.output;
  EXPECT_FALSE(contains(run.output, "never")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: started polite")) << run.output;
  EXPECT_EQ(count_lines(run.output, "[polite] up: "), 1u) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: broken: cannot execute")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: polite: exit 0")) << run.output;
}

// The problems of a bad file: all of them, with file:line:col and the key; nothing runs.
struct BadCase {
  const char* what;
  std::string yaml;
  std::vector<std::string> expected;  // substrings, each in one reported problem
};

TEST(Launch, BadLaunchFilesAreReportedWithFileLineAndKey) {
  TempDir dir;
  const std::string marker = dir / "ran";
  write_script(dir / "touch.sh", "touch " + marker + "\n");
  write_file(dir / "cfg.yaml", "x: 1\n");
  const std::string file = dir / "launch.yaml";
  const std::vector<BadCase> cases = {
      {"unknown key",
       "launch:\n"
       "  processes:\n"
       "    - name: a\n"
       "      executable: ./touch.sh\n"
       "      colour: red\n",
       {file + ":5:7: launch.processes[0].colour: unknown key"}},
      {"unknown top-level key",
       "launch:\n"
       "  procesess: []\n",
       {file + ":2:3: launch.procesess: unknown key", file + ":2:3: launch.processes: required"}},
      {"duplicate name",
       "launch:\n"
       "  processes:\n"
       "    - {name: a, executable: ./touch.sh}\n"
       "    - {name: a, executable: ./touch.sh}\n",
       {file + ":4:14: launch.processes[1].name: duplicate process name 'a' (already used by launch.processes[0])"}},
      {"missing config file",
       "launch:\n"
       "  processes:\n"
       "    - name: a\n"
       "      executable: ./touch.sh\n"
       "      config: nowhere.yaml\n",
       {file + ":5:15: launch.processes[0].config: config file not found: " + (dir / "nowhere.yaml")}},
      {"no processes",
       "launch:\n"
       "  name: empty\n"
       "  processes: []\n",
       {file + ":3:14: launch.processes: no processes"}},
      {"no launch section",
       "processes: []\n",
       {file + ":1:1: launch: required section missing", file + ":1:1: processes: unknown key"}},
      {"executable not found",
       "launch:\n"
       "  processes:\n"
       "    - {name: a, executable: shipauto-no-such-program-here}\n"
       "    - {name: b, executable: ./missing.sh}\n",
       {file + ":3:29: launch.processes[0].executable: program 'shipauto-no-such-program-here' not found",
        file + ":4:29: launch.processes[1].executable: no such file: " + (dir / "missing.sh")}},
      {"everything at once",
       "launch:\n"
       "  stop_timeout_s: -1\n"
       "  processes:\n"
       "    - {name: a, executable: ./touch.sh, config: cfg.yaml, start_delay_s: soon}\n"
       "    - {name: a, executable: ./touch.sh, config: none.yaml, args: x, extra: 1}\n",
       {file + ":2:19: launch.stop_timeout_s: must be >= 0 s, got -1",
        file + ":4:74: launch.processes[0].start_delay_s: expected a number",
        file + ":5:14: launch.processes[1].name: duplicate process name 'a'",
        file + ":5:49: launch.processes[1].config: config file not found",
        file + ":5:66: launch.processes[1].args: expected a list of strings",
        file + ":5:69: launch.processes[1].extra: unknown key"}},
      {"not YAML", "launch: [unclosed\n", {file + ":2:1: YAML syntax error"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    write_file(file, c.yaml);
    const std::vector<std::string> problems = check_launch_file(file);
    std::string all;
    for (const auto& p : problems) all += p + "\n";
    EXPECT_EQ(problems.size(), c.expected.size()) << all;
    for (const auto& e : c.expected) {
      const bool found =
          std::any_of(problems.begin(), problems.end(), [&](const std::string& p) { return p.rfind(e, 0) == 0; });
      EXPECT_TRUE(found) << "expected a problem starting with\n  " << e << "\ngot\n" << all;
    }
    for (bool validate_only : {false, true}) {
      const LaunchRun run = run_launcher(dir, {file, 0, {}, validate_only});
      EXPECT_EQ(run.rc, 2) << run.output;
      for (const auto& p : problems) EXPECT_TRUE(contains(run.output, p)) << run.output;
      EXPECT_FALSE(contains(run.output, "launch: started")) << run.output;
      EXPECT_FALSE(fs::exists(marker));
    }
  }
  EXPECT_EQ(check_launch_file(dir / "absent.yaml").size(), 1u);
  EXPECT_EQ(run_launcher(dir, {dir / "absent.yaml", 0, {}, false}).rc, 2);
  write_file(file, "launch:\n  processes:\n    - {name: a, executable: ./touch.sh}\n");
  EXPECT_EQ(run_launcher(dir, {file, -1, {}, false}).rc, 2);
  EXPECT_FALSE(fs::exists(marker));
}

TEST(Launch, ValidateOnlyChecksWithoutStartingAnything) {
  TempDir dir;
  const std::string marker = dir / "ran";
  write_script(dir / "tools/touch.sh", "touch " + marker + "\n");
  write_file(dir / "conf/touch.yaml", "x: 1\n");
  write_file(dir / "launch/demo.yaml",
             "launch:\n"
             "  name: demo\n"
             "  output_dir: ../out\n"
             "  processes:\n"
             "    - {name: a, executable: ../tools/touch.sh, config: ../conf/touch.yaml}\n"
             "    - {name: b, executable: touch.sh}\n");
  EXPECT_TRUE(check_launch_file(dir / "launch/demo.yaml", {dir / "tools"}).empty());
  const LaunchFile lf = load_launch_file(dir / "launch/demo.yaml", {dir / "tools"});
  ASSERT_EQ(lf.processes.size(), 2u);
  EXPECT_EQ(lf.directory, dir / "launch");
  EXPECT_EQ(lf.output_dir, dir / "out");
  EXPECT_EQ(lf.processes[0].argv(),
            (std::vector<std::string>{dir / "tools/touch.sh", "--config", dir / "conf/touch.yaml"}));
  EXPECT_EQ(lf.processes[1].executable, dir / "tools/touch.sh");
  EXPECT_TRUE(lf.processes[1].config.empty());

  const LaunchRun ok = run_launcher(dir, {dir / "launch/demo.yaml", 0, {dir / "tools"}, true});
  EXPECT_EQ(ok.rc, 0) << ok.output;
  EXPECT_TRUE(contains(ok.output, "launch file OK (2 process(es): a, b)")) << ok.output;
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(dir / "out"));
  // Without the search dir the bare name is not found.
  const LaunchRun bad = run_launcher(dir, {dir / "launch/demo.yaml", 0, {}, true});
  EXPECT_EQ(bad.rc, 2) << bad.output;
  EXPECT_TRUE(contains(bad.output, "demo.yaml:6:29: launch.processes[1].executable: program 'touch.sh' not found"))
      << bad.output;
}

TEST(Launch, SigtermToTheLauncherStopsTheChildren) {
  TempDir dir;
  write_script(dir / "polite.sh", kPolite);
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  processes:\n"
             "    - {name: one, executable: ./polite.sh}\n"
             "    - {name: two, executable: ./polite.sh}\n"
             "    - {name: later, executable: ./polite.sh, start_delay_s: 30}\n");
  const LaunchRun run =
      run_launcher(dir, {dir / "launch.yaml", 0, {}, false}, [&](pid_t launcher, const std::string& out) {
        EXPECT_TRUE(wait_until([&] { return count_lines(read_file(out), "[two] up: ") == 1; })) << read_file(out);
        ::kill(launcher, SIGTERM);
      });
  EXPECT_EQ(run.rc, 0) << run.output;
  EXPECT_TRUE(contains(run.output, "SIGTERM received")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: later not started")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: one: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: two: exit 0")) << run.output;
  EXPECT_TRUE(contains(run.output, "launch: later: not started")) << run.output;
  EXPECT_LT(run.seconds, 20.0);
}

// ChildOutput alone, over a pipe of this process: whole "[name] text" lines, whatever the
// pieces the bytes come in.
struct OutputPipe {
  OutputPipe() {
    runtime::UniqueFd read_end;
    if (!runtime::make_pipe(read_end, write_end, O_CLOEXEC | O_NONBLOCK)) ADD_FAILURE() << "pipe2 failed";
    output.attach(std::move(read_end));
  }
  void write(const std::string& bytes) {
    ASSERT_EQ(::write(write_end.get(), bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  // Reads until the pipe is empty (or the stream has ended).
  void drain() {
    while (output.open()) {
      pollfd p{output.fd(), POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) break;
      if (!output.read_once()) break;
    }
  }
  std::vector<std::string> lines;
  runtime::UniqueFd write_end;
  ChildOutput output{"kid", [this](const std::string& line) { lines.push_back(line); }};
};

TEST(ChildOutput, PassesOnWholePrefixedLinesOnly) {
  OutputPipe p;
  EXPECT_TRUE(p.output.open());
  p.write("one\ntw");
  p.drain();
  EXPECT_EQ(p.lines, (std::vector<std::string>{"[kid] one\n"}));
  p.write("o\r\nthree\n\nfour");
  p.drain();
  // "\r\n" ends a line like "\n"; an empty line stays a line.
  EXPECT_EQ(p.lines, (std::vector<std::string>{"[kid] one\n", "[kid] two\n", "[kid] three\n", "[kid] \n"}));
  p.write_end.reset();  // the child has ended: its last, unfinished line is passed on
  p.drain();
  EXPECT_FALSE(p.output.open());
  EXPECT_EQ(p.lines.back(), "[kid] four\n");
  EXPECT_EQ(p.lines.size(), 5u);
  EXPECT_FALSE(p.output.read_once());
}

TEST(ChildOutput, ALongLineWithoutNewlineIsCutIntoPieces) {
  OutputPipe p;
  const std::string piece(ChildOutput::kMaxLine, 'x');
  // More than the pipe holds at once: written in parts, read in between.
  for (int i = 0; i < 5; ++i) {
    p.write(std::string(ChildOutput::kMaxLine / 2, 'x'));
    p.drain();
  }
  EXPECT_EQ(p.lines, (std::vector<std::string>{"[kid] " + piece + "\n", "[kid] " + piece + "\n"}));
  p.write("\n");
  p.drain();
  EXPECT_EQ(p.lines.size(), 3u);
  EXPECT_EQ(p.lines.back(), "[kid] " + std::string(ChildOutput::kMaxLine / 2, 'x') + "\n");
}

TEST(ChildOutput, FinishPassesOnTheRestAndCloses) {
  OutputPipe p;
  p.write("partial");
  p.output.read_available();
  EXPECT_TRUE(p.lines.empty());
  p.output.finish();
  EXPECT_FALSE(p.output.open());
  EXPECT_EQ(p.lines, (std::vector<std::string>{"[kid] partial\n"}));
  p.output.finish();  // again: nothing more
  EXPECT_EQ(p.lines.size(), 1u);
}

TEST(Supervisor, SignalTextAndShellQuote) {
  EXPECT_EQ(signal_text(SIGKILL), "SIGKILL");
  EXPECT_EQ(signal_text(SIGTERM), "SIGTERM");
  EXPECT_EQ(signal_text(SIGRTMIN + 1), "signal " + std::to_string(SIGRTMIN + 1));
  EXPECT_EQ(shell_quote("/usr/bin/shipauto-recorder"), "/usr/bin/shipauto-recorder");
  EXPECT_EQ(shell_quote("--rate=20,x@y"), "--rate=20,x@y");
  EXPECT_EQ(shell_quote("two words"), "'two words'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote(""), "''");
}

TEST(Supervisor, RunsALaunchFileWithoutTheCommand) {
  TempDir dir;
  write_script(dir / "quick.sh", "exit 0\n");
  write_script(dir / "fails.sh", "exit 5\n");
  write_file(dir / "launch.yaml",
             "launch:\n"
             "  processes:\n"
             "    - {name: quick, executable: ./quick.sh}\n");
  // In a forked process: supervise() blocks signals and reaps children of this process.
  const auto exit_code_of = [&](const LaunchFile& lf) {
    std::fflush(stdout);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int fd = ::open((dir / "supervise.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
      const int rc = supervise(lf, 0);
      std::fflush(stdout);
      ::_exit(rc);
    }
    int status = 0;
    EXPECT_TRUE(wait_until([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, 60000ms));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  LaunchFile lf = load_launch_file(dir / "launch.yaml");
  EXPECT_EQ(exit_code_of(lf), 0) << read_file(dir / "supervise.out");
  lf.processes[0].executable = dir / "fails.sh";
  EXPECT_EQ(exit_code_of(lf), 1) << read_file(dir / "supervise.out");
  EXPECT_TRUE(contains(read_file(dir / "supervise.out"), "launch: quick: exit 5"));
}

}  // namespace
}  // namespace shipauto::cli
