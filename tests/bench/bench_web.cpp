// shipauto-web (issue 15), the real service process on its own domain (65), against a
// baseline from the same server in the same run:
//   a) GET /api/state requests/s (the state rendered from the store per request) against
//      GET /style.css (a static file of the binary), with C keep-alive clients each;
//   b) /events latency: a StabilityStatus written here over DDS -> the SSE message that
//      carries it received here (median, 95th percentile, max), at the shipped pacing
//      (http.events_max_rate_hz 5) and unpaced (100 Hz), against the round trip of one
//      GET /style.css on a kept-alive connection.
// Prints the ratios. Exit code 1 when a written sample never shows up on /events, 2 on a
// setup failure. Takes about 40 s.
//
//   bench_web [--clients C (4)] [--seconds S (3)] [--samples N (100)]

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/writer.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/ReturnPlanPubSubTypes.h"
#include "shipauto_idl/StabilityCriteriaPubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "tests/integration/web_support.hpp"

namespace {

using namespace shipauto;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
constexpr int kDomain = 65;

config::TopicSettings topic(const std::string& name, bool transient_local) {
  config::TopicSettings t;
  t.name = name;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  return t;
}

std::string yaml(double events_rate_hz) {
  return "service: {name: web-bench, log_level: info}\n"
         "dds: {domain_id: " +
         std::to_string(kDomain) +
         "}\n"
         "http: {port: 0, requests_per_s: 0, events_max_rate_hz: " +
         std::to_string(events_rate_hz) + ", events_period_s: 1}\n";
}

// Requests/s of GET `path` from `clients` threads with one kept-alive connection each.
double requests_per_s(int port, const std::string& path, int clients, double seconds, std::size_t* bytes) {
  std::atomic<long> done{0};
  std::atomic<std::size_t> body_bytes{0};
  std::atomic<bool> failed{false};
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&] {
      httplib::Client client("127.0.0.1", port);
      client.set_keep_alive(true);
      client.set_tcp_nodelay(true);
      while (Clock::now() < end) {
        auto r = client.Get(path.c_str());
        if (!r || r->status != 200) {
          failed = true;
          return;
        }
        body_bytes = r->body.size();
        ++done;
      }
    });
  }
  for (auto& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  if (failed) std::printf("  (some requests of %s failed)\n", path.c_str());
  if (bytes) *bytes = body_bytes;
  return static_cast<double>(done.load()) / elapsed;
}

struct Stats {
  double median_ms = 0, p95_ms = 0, max_ms = 0;
  std::size_t n = 0;
};

Stats stats(std::vector<double> ms) {
  Stats s;
  s.n = ms.size();
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  s.median_ms = ms[ms.size() / 2];
  s.p95_ms = ms[std::min(ms.size() - 1, ms.size() * 95 / 100)];
  s.max_ms = ms.back();
  return s;
}

// Round trip of GET /style.css on one kept-alive connection.
Stats static_round_trip(int port, int n) {
  httplib::Client client("127.0.0.1", port);
  client.set_keep_alive(true);
  client.set_tcp_nodelay(true);
  std::vector<double> ms;
  for (int i = 0; i < n; ++i) {
    const auto t0 = Clock::now();
    auto r = client.Get("/style.css");
    if (r && r->status == 200) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return stats(ms);
}

StabilityStatus status_with_heel(double heel) {
  StabilityStatus s;
  s.vessel_id("own");
  s.stamp_ns(utc_now_ns());
  s.source_stamp_ns(s.stamp_ns());
  s.heel_deg(heel);
  s.restoring_moment_Nm(5e7);
  s.restoring_moment_min_Nm(4.8e7);
  s.restoring_moment_calm_Nm(5.2e7);
  s.reduction_pct(7.7);
  s.reference_heel_deg({10, 20, 30});
  s.reference_moment_min_Nm({3e7, 6e7, 9e7});
  s.reference_reduction_pct({5, 6, 7});
  s.level(STABILITY_CAUTION);
  s.inputs_fresh(true);
  s.reason("caution: at reference heel 30.0 deg: reduction 7.0 %");
  return s;
}

// A realistic state: every role present (criteria with its curves, five targets).
void write_state(shipauto::dds::Participant& p) {
  static shipauto::dds::Writer<OwnShipStatePubSubType> own(p, topic("OwnShipState", false));
  static shipauto::dds::Writer<TargetTrackPubSubType> target(p, topic("TargetTrack", false));
  static shipauto::dds::Writer<ReturnPlanPubSubType> plan(p, topic("ReturnPlan", true));
  static shipauto::dds::Writer<StabilityCriteriaPubSubType> criteria(p, topic("StabilityCriteria", true));
  static shipauto::dds::Writer<WaveEstimatePubSubType> wave(p, topic("WaveEstimate", true));
  static shipauto::dds::Writer<ProgrammedTrackPubSubType> track(p, topic("ProgrammedTrack", true));
  WaveEstimate w;
  w.vessel_id("own");
  w.stamp_ns(utc_now_ns());
  w.amplitude_m(3);
  w.wavelength_m(150);
  w.wave_period_s(9.8);
  w.encounter_period_s(6.9);
  w.relative_heading_deg(30);
  w.quality(1);
  w.status(WAVE_TRACKING);
  wave.write(w);
  ProgrammedTrack k;
  k.vessel_id("own");
  k.stamp_ns(utc_now_ns());
  k.x_m(-600);
  track.write(k);
  OwnShipState o;
  o.vessel_id("own");
  o.stamp_ns(utc_now_ns());
  o.speed_mps(7.5);
  o.course_deg(30);
  o.heading_deg(30);
  o.heel_deg(15);
  o.draft_m(4);
  own.write(o);
  for (int i = 0; i < 5; ++i) {
    TargetTrack t;
    t.target_id("target-" + std::to_string(i));
    t.stamp_ns(utc_now_ns());
    t.x_m(1000.0 * i);
    t.y_m(3000);
    t.course_deg(250);
    t.speed_mps(6);
    target.write(t);
  }
  ReturnPlan r;
  r.vessel_id("own");
  r.stamp_ns(utc_now_ns());
  r.trajectory_type(1);
  r.return_course_deg(330);
  r.t_bn_s(0);
  r.t_bk_s(83);
  r.t_kn_s(337);
  r.t_kk_s(388);
  r.min_distance_m(1346);
  r.safe_distance_m(1000);
  r.admissible(true);
  r.reason("type 1: min L 1346 m admissible");
  plan.write(r);
  StabilityCriteria c;
  c.vessel_id("own");
  c.stamp_ns(utc_now_ns());
  std::vector<double> heel, gz;
  for (int i = 0; i <= 18; ++i) {
    heel.push_back(5.0 * i);
    gz.push_back(1.5 * std::sin(i * 5.0 * M_PI / 90));
  }
  c.curve_heel_deg(heel);
  c.curve_gz_m(gz);
  c.wave_gz_m(gz);
  c.criterion_name({"area_0_30", "area_0_40", "area_30_40", "gz_30", "angle_gz_max", "gm0", "weather"});
  c.criterion_value({0.17, 0.35, 0.18, 1.5, 52.8, 1.02, 0.56});
  c.criterion_required({0.055, 0.09, 0.03, 0.2, 25, 0.15, 0.046});
  c.criterion_pass({true, true, true, true, true, true, true});
  c.criteria_pass(true);
  c.advice("No dangerous zone of MSC.1/Circ.1228.");
  criteria.write(c);
}

}  // namespace

int main(int argc, char** argv) {
  int clients = 4, samples = 100;
  double seconds = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--clients")) clients = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--seconds")) seconds = std::max(0.5, std::atof(argv[i + 1]));
    if (!std::strcmp(argv[i], "--samples")) samples = std::max(10, std::atoi(argv[i + 1]));
  }
  spdlog::set_level(spdlog::level::warn);
  config::DdsSettings settings;
  settings.domain_id = kDomain;
  shipauto::dds::Participant participant(settings, "bench-web");
  config::TopicSettings st = topic("StabilityStatus", true);
  shipauto::dds::Writer<StabilityStatusPubSubType> status(participant, st);
  int rc = 0;
  std::printf("bench_web: shipauto-web on domain %d, %d client(s) x %.1f s per path, %d samples per latency run\n",
              kDomain, clients, seconds, samples);

  for (const double rate : {5.0, 100.0}) {
    test::WebService web("bench-web-" + std::to_string(static_cast<int>(rate)), yaml(rate));
    if (web.port() <= 0) {
      std::printf("shipauto-web did not start:\n%s\n", web.process().log().c_str());
      return 2;
    }
    write_state(participant);
    status.write(status_with_heel(1.5));
    test::eventually([&] {
      // Every role in: the criteria (TRANSIENT_LOCAL, written once) too.
      const std::string state = test::body_of(test::get(web.port(), "/api/state"));
      return state.find("\"heel_deg\":1.5,") != std::string::npos && state.find("\"missing\":[]") != std::string::npos;
    });

    if (rate == 5.0) {
      std::printf("\na) requests/s, %d kept-alive client(s)\n", clients);
      double best_static = 0, best_state = 0;
      std::size_t static_bytes = 0, state_bytes = 0;
      for (int round = 0; round < 2; ++round) {  // alternated, best of two: the machine is shared
        best_static = std::max(best_static, requests_per_s(web.port(), "/style.css", clients, seconds, &static_bytes));
        best_state = std::max(best_state, requests_per_s(web.port(), "/api/state", clients, seconds, &state_bytes));
      }
      std::printf("  GET /style.css  (static, %5zu B): %8.0f requests/s\n", static_bytes, best_static);
      std::printf("  GET /api/state  (state,  %5zu B): %8.0f requests/s\n", state_bytes, best_state);
      std::printf("  => /api/state / static = %.2f\n", best_static > 0 ? best_state / best_static : 0.0);
    }

    // b) latency: each sample carries its own heel; the SSE thread stamps its arrival.
    std::mutex mutex;
    std::map<std::string, Clock::time_point> arrived;
    test::SseClient events(web.port(), false, [&](const std::string& data, Clock::time_point at) {
      const auto pos = data.find("\"heel_deg\":", data.find("\"stability\":"));
      if (pos == std::string::npos) return;
      const auto end = data.find_first_of(",}", pos + 11);
      std::lock_guard<std::mutex> lock(mutex);
      arrived.emplace(data.substr(pos + 11, end - pos - 11), at);
    });
    test::eventually([&] { return events.events() >= 1; });
    std::vector<double> ms;
    int missing = 0;
    for (int i = 0; i < samples; ++i) {
      const double heel = 20.25 + i * 0.5;  // exact in binary, with a fraction: the text matches
      char key[32];
      std::snprintf(key, sizeof key, "%g", heel);
      const auto written = Clock::now();
      status.write(status_with_heel(heel));
      const bool got = test::eventually(
          [&] {
            std::lock_guard<std::mutex> lock(mutex);
            return arrived.count(key) > 0;
          },
          5s);
      if (!got) {
        ++missing;
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ms.push_back(std::chrono::duration<double, std::milli>(arrived[key] - written).count());
      // The next sample after a pause that is not a multiple of the pacing gap.
      std::this_thread::sleep_for(std::chrono::milliseconds(37 + (i * 53) % 200));
    }
    const Stats lat = stats(ms);
    const Stats base = static_round_trip(web.port(), 200);
    std::printf("\nb) /events latency, http.events_max_rate_hz %.0f: sample written -> message received\n", rate);
    std::printf("  /events:            median %7.2f ms, p95 %7.2f ms, max %7.2f ms (%zu samples, %d missing)\n",
                lat.median_ms, lat.p95_ms, lat.max_ms, lat.n, missing);
    std::printf("  GET /style.css RTT: median %7.2f ms, p95 %7.2f ms, max %7.2f ms\n", base.median_ms, base.p95_ms,
                base.max_ms);
    std::printf("  => /events median / static RTT median = %.1f\n",
                base.median_ms > 0 ? lat.median_ms / base.median_ms : 0.0);
    if (missing > 0) rc = 1;
    web.process().terminate(20s);
  }
  return rc;
}
