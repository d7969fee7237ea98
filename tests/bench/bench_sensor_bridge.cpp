// Throughput of gpsd -> shipauto-sensor-bridge -> DDS beside gpspipe reading the same gpsd in
// the same run (issue 16). gpsd 3.22 reads a UDP source (udp://127.0.0.1:P, no pty, no
// gpsfake pacing) fed by `shipauto nmea send` at a set rate with AIS type 1 reports of 50
// targets; gpspipe -w and the bridge are both gpsd clients; a DDS reader counts the
// TargetTrack samples. Per rate: the AIS reports gpspipe saw, those the bridge published
// (its status line) and those the reader received, and the rates over each one's span.
//   build/default/bin/bench_sensor_bridge [--count N]
// Everything on 127.0.0.1; DDS domain 86; runs bounded in count and time.
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/nmea/ais.hpp"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "tests/integration/process.hpp"

namespace {

using namespace shipauto;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

int free_port(int type) {
  const int fd = socket(AF_INET, type, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

// A child in a process group of its own (gpsd, gpspipe), killed as a group.
using Child = test::ProcessGroup;

bool wait_for(const std::function<bool()>& done, std::chrono::seconds limit) {
  const auto until = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);  // polling a condition, not a synchronisation
  }
  return true;
}

long count_lines(const std::string& file, const std::string& what) {
  std::ifstream in(file);
  long n = 0;
  for (std::string l; std::getline(in, l);) n += l.find(what) != std::string::npos;
  return n;
}

long bridge_ais(const std::string& log) {
  const auto at = log.rfind("reports tpv");
  if (at == std::string::npos) return 0;
  std::smatch m;
  const std::string tail = log.substr(at, 80);
  return std::regex_search(tail, m, std::regex("ais ([0-9]+)")) ? std::stol(m[1]) : 0;
}

}  // namespace

int main(int argc, char** argv) {
  long count = 20000;
  if (argc == 3 && std::string(argv[1]) == "--count") count = std::atol(argv[2]);
  if (count < 100 || count > 1000000) {
    std::cerr << "usage: bench_sensor_bridge [--count N], N in [100, 1e6]" << std::endl;
    return 2;
  }
  const std::string dir = test::make_temp_dir("bench-sensor-bridge");
  {
    std::ofstream log(dir + "/ais.nmea");
    for (long i = 0; i < count; ++i) {
      nmea::ais::Position p;
      p.type = 1;
      p.mmsi = 244100000 + static_cast<std::uint32_t>(i % 50);
      p.lat_deg = 54.0 + (i % 50) * 0.001;
      p.lon_deg = 10.0 + i * 1e-6;
      p.sog_kn = 10;
      p.cog_deg = 90;
      p.heading_deg = 90;
      p.rot_dpm = 0;
      for (const auto& s : nmea::ais::encode_position_report(p)) log << s;
    }
  }
  std::printf("%-10s %-10s %10s %10s %12s %12s %12s %12s\n", "rate /s", "sent", "gpspipe", "bridge", "DDS recv",
              "gpspipe /s", "DDS /s", "DDS lost");
  for (double rate : {500.0, 2000.0, 5000.0}) {
    const int gpsd_port = free_port(SOCK_STREAM), feed_port = free_port(SOCK_DGRAM);
    Child gpsd(
        {"/usr/sbin/gpsd", "-N", "-n", "-S", std::to_string(gpsd_port), "udp://127.0.0.1:" + std::to_string(feed_port)},
        dir + "/gpsd.log");
    if (!wait_for([&] { return test::udp_port_bound(feed_port); }, 30s)) {
      std::cerr << "gpsd did not bind its UDP source port" << std::endl;
      return 1;
    }
    const std::string config = dir + "/bridge.yaml";
    test::write_file(config,
                     "service: {name: sensor-bridge, log_level: info, status_log_period_s: 0.2}\n"
                     "dds: {domain_id: 86}\n"
                     "own_ship: {draft_m: 4.0}\n"
                     "origin: {lat_deg: 54.0, lon_deg: 10.0}\n"
                     "gpsd: {port: " +
                         std::to_string(gpsd_port) +
                         ", reconnect_min_s: 0.05, reconnect_max_s: 0.2}\n"
                         "targets: {timeout_s: 600, missing_rate_of_turn: straight}\n");
    config::DdsSettings settings;
    settings.domain_id = 86;
    shipauto::dds::Participant participant(settings, "bench-sensor-bridge");
    config::TopicSettings t;
    t.name = "TargetTrack";
    t.depth = 100;
    shipauto::dds::Reader<TargetTrackPubSubType> reader(participant, t, nullptr);
    test::Process bridge({SHIPAUTO_BINARY_DIR "/bin/shipauto-sensor-bridge", "--config", config}, dir + "/bridge.log");
    Child pipe({"/usr/bin/gpspipe", "-w", "127.0.0.1:" + std::to_string(gpsd_port)}, dir + "/gpspipe.out");
    // Both clients connected and the reader matched before the feed starts.
    if (!wait_for(
            [&] {
              return bridge.log().find("connected to gpsd") != std::string::npos &&
                     count_lines(dir + "/gpspipe.out", "\"WATCH\"") > 0 && reader.counters().matched_writers > 0;
            },
            60s)) {
      std::cerr << "clients not ready:\n" << bridge.log() << std::endl;
      return 1;
    }
    long received = 0;
    Clock::time_point first{}, last{};
    auto take = [&] {
      reader.take([&](const TargetTrack&, const auto&) {
        if (received++ == 0) first = Clock::now();
        last = Clock::now();
      });
    };
    const auto start = Clock::now();
    test::Process sender({SHIPAUTO_BINARY_DIR "/bin/shipauto", "nmea", "send", dir + "/ais.nmea", "--udp",
                          "127.0.0.1:" + std::to_string(feed_port), "--rate", std::to_string(rate)},
                         dir + "/send.log");
    while (sender.running()) {
      take();
      std::this_thread::sleep_for(1ms);
    }
    const double send_s = std::chrono::duration<double>(Clock::now() - start).count();
    // Until both consumers have stopped growing for 2 s (bounded by 60 s).
    long prev_pipe = -1, prev_dds = -1;
    auto stable_since = Clock::now();
    const auto limit = Clock::now() + 60s;
    while (Clock::now() < limit) {
      take();
      const long p = count_lines(dir + "/gpspipe.out", "\"AIS\"");
      if (p != prev_pipe || received != prev_dds) {
        prev_pipe = p;
        prev_dds = received;
        stable_since = Clock::now();
      } else if (Clock::now() - stable_since > 2s) {
        break;
      }
      std::this_thread::sleep_for(20ms);
    }
    const long piped = count_lines(dir + "/gpspipe.out", "\"AIS\"");
    wait_for([&] { return bridge_ais(bridge.log()) >= piped; }, 5s);  // its next status line
    const long bridged = bridge_ais(bridge.log());
    (void)bridge.terminate(10s);
    const double dds_s = received > 1 ? std::chrono::duration<double>(last - first).count() : 0;
    std::printf("%-10.0f %-10ld %10ld %10ld %12ld %12.0f %12.0f %12ld\n", rate, count, piped, bridged, received,
                piped / send_s, dds_s > 0 ? received / dds_s : 0.0, bridged - received);
  }
  std::printf("gpspipe /s over the feed's duration; DDS /s between the first and the last TargetTrack received\n");
  return 0;
}
