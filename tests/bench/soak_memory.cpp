// Memory soak (issue 8; ctest label `soak`, not in the default run): the demo's services as
// separate processes on their own domain, with every *sample* rate of the demo ×10
// (simulator: WaveElevation 100 Hz per sensor, OwnShipState 100 Hz, TargetTrack 10 Hz,
// ProgrammedTrack 5 Hz; the services' own publish rates are those of the demo), for
// --duration seconds (default 600). Resident memory (VmRSS from /proc/<pid>/status) of every
// process is sampled each second.
//
// Goals: every service ≤ 40 MB resident in the steady state (the recorder: 40 MB plus its
// configured max_buffer_mb), and no growth after the warm-up: growth = mean RSS over the last
// 60 s − mean RSS over the 60 s after --warmup (default 120 s) ≤ 1 MB. Prints the table per
// service and exits 1 if a goal is missed or a process died. Usage:
//   soak_memory [--duration S] [--warmup S]
// A bare Fast DDS participant process was measured at about 17.5 MB resident here.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/process.hpp"

namespace {

using shipauto::test::Process;
using shipauto::test::read_file;
using shipauto::test::replace_all;
using shipauto::test::write_file;

constexpr int kDomain = 198;
constexpr double kServiceLimitMb = 40.0;
constexpr double kGrowthLimitMb = 1.0;
constexpr double kWindowS = 60.0;  // averaging window at the start and end of the steady state

// VmRSS in MB, or -1 if the process is gone.
double rss_mb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream s(line.substr(6));
      double kb = 0;
      s >> kb;
      return kb / 1024.0;
    }
  }
  return -1.0;
}

std::string config_for(const std::string& dir, const std::string& file) {
  std::string text = read_file(SHIPAUTO_SOURCE_DIR "/config/" + file);
  if (!replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(kDomain))) std::exit(2);
  if (file == "simulator.yaml") {
    bool ok = replace_all(text, "time_step_s: 0.1 ", "time_step_s: 0.01") &&
              replace_all(text, "own_ship_rate_hz: 10", "own_ship_rate_hz: 100") &&
              replace_all(text, "target_rate_hz: 1", "target_rate_hz: 10") &&
              replace_all(text, "track_rate_hz: 0.5", "track_rate_hz: 5");
    if (!ok) std::exit(2);
  }
  if (file == "recorder.yaml" && !replace_all(text, "../demo-output/recording.db", dir + "/soak.db")) std::exit(2);
  const std::string path = dir + "/" + file;
  write_file(path, text);
  return path;
}

struct Series {
  std::string name;
  std::unique_ptr<Process> proc;
  std::vector<double> rss;  // one per second; -1 once gone
  double limit_mb = kServiceLimitMb;
};

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  to = std::min(to, v.size());
  if (from >= to) return -1.0;
  return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to), 0.0) /
         static_cast<double>(to - from);
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 600;
  double warmup_s = 120;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    char* end = nullptr;
    const double v = std::strtod(argv[i + 1], &end);
    if (*end != '\0' || !(v > 0)) {
      std::fprintf(stderr, "soak_memory: %s needs a positive number of seconds, got '%s'\n", a.c_str(), argv[i + 1]);
      return 2;
    }
    if (a == "--duration") {
      duration_s = v;
    } else if (a == "--warmup") {
      warmup_s = v;
    } else {
      std::fprintf(stderr, "soak_memory: unknown argument '%s' (use --duration S, --warmup S)\n", a.c_str());
      return 2;
    }
  }
  if (duration_s < warmup_s + 2 * kWindowS) {
    std::fprintf(stderr, "soak_memory: --duration must be at least --warmup + %.0f s\n", 2 * kWindowS);
    return 2;
  }
  const std::string dir = shipauto::test::make_temp_dir("soak");
  const std::string bin = SHIPAUTO_BINARY_DIR "/bin/";
  std::printf("soak_memory: demo at 10x sample rates on domain %d for %.0f s (warm-up %.0f s), %u cores; logs in %s\n",
              kDomain, duration_s, warmup_s, std::thread::hardware_concurrency(), dir.c_str());

  const std::vector<std::pair<std::string, std::string>> services = {{"recorder", "recorder.yaml"},
                                                                     {"stability-monitor", "stability_monitor.yaml"},
                                                                     {"wave-estimator", "wave_estimator.yaml"},
                                                                     {"return-planner", "return_planner.yaml"},
                                                                     {"simulator", "simulator.yaml"}};
  std::vector<Series> all;
  for (const auto& [name, file] : services) {
    Series s;
    s.name = name;
    s.proc =
        std::make_unique<Process>(std::vector<std::string>{bin + "shipauto-" + name, "--config", config_for(dir, file)},
                                  dir + "/" + name + ".log");
    if (name == "recorder") s.limit_mb = kServiceLimitMb + 64.0;  // + max_buffer_mb of config/recorder.yaml
    all.push_back(std::move(s));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // recorder first, as in the demo
  }

  const auto start = std::chrono::steady_clock::now();
  int next_report = 60;
  for (int sec = 1; sec <= static_cast<int>(duration_s); ++sec) {
    std::this_thread::sleep_until(start + std::chrono::seconds(sec));
    for (auto& s : all) s.rss.push_back(s.proc->running() ? rss_mb(s.proc->pid()) : -1.0);
    if (sec >= next_report) {
      std::printf("  t=%4d s:", sec);
      for (const auto& s : all) std::printf(" %s %.1f MB", s.name.c_str(), s.rss.back());
      std::printf("\n");
      std::fflush(stdout);
      next_report += 60;
    }
  }

  bool ok = true;
  const auto w0 = static_cast<std::size_t>(warmup_s);
  const auto wn = static_cast<std::size_t>(kWindowS);
  std::printf("\n%-18s %10s %10s %10s %10s %10s %8s\n", "process", "start MB", "steady MB", "end MB", "max MB",
              "growth MB", "goal");
  for (auto& s : all) {
    const bool died = std::find(s.rss.begin(), s.rss.end(), -1.0) != s.rss.end();
    const double first = mean(s.rss, w0, w0 + wn);
    const double last = mean(s.rss, s.rss.size() - wn, s.rss.size());
    const double peak = *std::max_element(s.rss.begin() + static_cast<long>(w0), s.rss.end());
    const double growth = last - first;
    const bool good = !died && peak <= s.limit_mb && growth <= kGrowthLimitMb;
    ok = ok && good;
    std::printf("%-18s %10.1f %10.1f %10.1f %10.1f %+10.2f %8s%s\n", s.name.c_str(), s.rss.front(), first, last, peak,
                growth, good ? "met" : "MISSED", died ? " (process died)" : "");
  }
  std::printf(
      "goals: steady state <= %.0f MB per service (recorder: + 64 MB max_buffer_mb), growth <= %.0f MB "
      "(mean of the last %.0f s minus the mean of the %.0f s after warm-up)\n",
      kServiceLimitMb, kGrowthLimitMb, kWindowS, kWindowS);
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    const auto rc = it->proc->terminate(std::chrono::seconds(5));
    if (!rc || *rc != 0) {
      std::printf("%s did not exit 0 on SIGTERM (%s)\n", it->name.c_str(),
                  rc ? std::to_string(*rc).c_str() : "timeout");
      ok = false;
    }
  }
  std::printf("soak_memory: %s\n", ok ? "all goals met" : "GOALS MISSED");
  return ok ? 0 : 1;
}
