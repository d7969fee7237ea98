// The input-driven modes over real Fast DDS, as processes: the wave estimator with
// estimator.publish_on_sample and the stability monitor with monitor.publish_on_input
// (domain 196), and the return planner with planner.replan_on_input (domain 197). The test
// writes the inputs and checks that every accepted input comes out at once, traced by
// source_stamp_ns, and logs the latencies it saw (stamp differences on this host's clock).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/ReturnPlanPubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "shipauto_idl/WaveElevationPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"
#include "tests/support/passed_g1.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr int kWaveDomain = 196;
constexpr int kPlannerDomain = 197;
constexpr double kPi = 3.14159265358979323846;
const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
const std::string kConfig = SHIPAUTO_SOURCE_DIR "/config";

config::TopicSettings topic(const std::string& name, bool transient_local, int depth, double deadline_ms = 0) {
  config::TopicSettings t;
  t.name = name;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  t.depth = depth;
  t.deadline_ms = deadline_ms;
  return t;
}

config::DdsSettings dds_on(int domain) {
  config::DdsSettings s;
  s.domain_id = domain;
  return s;
}

// Waits for `done` (polled); the limit only ends a stuck test.
bool wait_for(const std::function<bool()>& done) { return eventually(done, kStuck); }

// "p50 / p99 / max" of latencies in microseconds.
std::string percentiles_us(std::vector<double> us) {
  if (us.empty()) return "none";
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return us[std::min(us.size() - 1, static_cast<std::size_t>(q * us.size()))]; };
  char text[128];
  std::snprintf(text, sizeof text, "p50 %.0f us, p99 %.0f us, max %.0f us (n=%zu)", at(0.5), at(0.99), us.back(),
                us.size());
  return text;
}

// The demo's regular wave (A = 3 m, lambda = 150 m, from 30 deg off the starboard bow) met
// at 5 m/s, in the hull-frame form of services/wave_estimator/core/wave_estimator.hpp,
// with t counted from the test's origin.
struct Wave {
  double amplitude_m = 3.0, wavelength_m = 150.0, q_rad = 30 * kPi / 180, speed_mps = 5.0, phi_rad = 0.4;
  double k() const { return 2 * kPi / wavelength_m; }
  double omega_e() const { return std::sqrt(9.81 * k()) + k() * speed_mps * std::cos(q_rad); }
  double elevation(double xi, double eta, double t) const {
    return amplitude_m * std::sin(omega_e() * t + k() * std::cos(q_rad) * xi + k() * std::sin(q_rad) * eta + phi_rad);
  }
  double delta(double t, double xi_aft) const { return omega_e() * t + k() * std::cos(q_rad) * xi_aft + phi_rad; }
};

struct Sensor {
  const char* id;
  double x_m, y_m;
};
// As in config/wave_estimator.yaml.
const Sensor kSensors[] = {{"bow", 40, 0}, {"forward", 30, 0}, {"aft-port", -40, -6}, {"aft-starboard", -40, 6}};

TEST(InputDriven, EveryAcceptedElevationSampleGivesAWaveEstimateAndAStatusCarryingItsStamp) {
  const std::string dir = make_temp_dir("input-driven-wave");
  std::string est = read_file(kConfig + "/wave_estimator.yaml");
  ASSERT_TRUE(replace_all(est, "domain_id: 42", "domain_id: " + std::to_string(kWaveDomain)));
  ASSERT_TRUE(replace_all(est, "publish_rate_hz: 2", "publish_rate_hz: 2\n  publish_on_sample: true"));
  // Deep queues: the test writes 30 s of history at once, and every estimate must reach the
  // monitor (the default depth 1 keeps only the newest of a burst).
  ASSERT_TRUE(replace_all(est, "reliability: reliable, depth: 20", "reliability: reliable, depth: 1000"));
  ASSERT_TRUE(replace_all(est, "depth: 1,", "depth: 200,"));
  write_file(dir + "/estimator.yaml", est);
  std::string mon = read_file(kConfig + "/stability_monitor.yaml");
  ASSERT_TRUE(replace_all(mon, "domain_id: 42", "domain_id: " + std::to_string(kWaveDomain)));
  // 1 Hz periodic (the least the 1000 ms deadline allows), so that most statuses are input-driven.
  ASSERT_TRUE(replace_all(mon, "publish_rate_hz: 10", "publish_rate_hz: 1\n  publish_on_input: true"));
  ASSERT_TRUE(replace_all(mon, "depth: 1,", "depth: 200,"));
  write_file(dir + "/monitor.yaml", mon);

  dds::Participant participant(dds_on(kWaveDomain), "input-driven-test");
  dds::Writer<WaveElevationPubSubType> elevation_writer(participant, topic("WaveElevation", false, 1000));
  dds::Writer<OwnShipStatePubSubType> own_writer(participant, topic("OwnShipState", false, 5, 200));
  dds::Reader<WaveEstimatePubSubType> estimate_reader(participant, topic("WaveEstimate", true, 1000), nullptr);
  dds::Reader<StabilityStatusPubSubType> status_reader(participant, topic("StabilityStatus", true, 1000), nullptr);

  Process estimator({kBin + "/shipauto-wave-estimator", "--config", dir + "/estimator.yaml"}, dir + "/estimator.log");
  Process monitor({kBin + "/shipauto-stability-monitor", "--config", dir + "/monitor.yaml"}, dir + "/monitor.log");
  ASSERT_TRUE(wait_for([&] {
    return elevation_writer.counters().matched_readers.load() >= 1 &&
           own_writer.counters().matched_readers.load() >= 1 && status_reader.counters().matched_writers.load() >= 1 &&
           estimate_reader.counters().matched_writers.load() >= 1;
  })) << estimator.log()
      << monitor.log();

  const Wave wave;
  const StampNs t0_ns = utc_now_ns() - 30 * kNsPerSecond;  // the wave's t = 0
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);  // ~40 dB
  const auto own_ship = [&] {
    OwnShipState s;
    s.vessel_id("own");
    s.stamp_ns(utc_now_ns());
    s.speed_mps(wave.speed_mps);
    s.heel_deg(15);
    s.draft_m(4);
    own_writer.write(s);
  };
  const auto elevation = [&](const Sensor& sensor, StampNs stamp) {
    WaveElevation e;
    e.sensor_id(sensor.id);
    e.vessel_id("own");
    e.stamp_ns(stamp);
    e.elevation_m(wave.elevation(sensor.x_m, sensor.y_m, ns_to_s(stamp - t0_ns)) + noise(rng));
    e.sensor_x_m(sensor.x_m);
    e.sensor_y_m(sensor.y_m);
    elevation_writer.write(e);
  };

  // 30 s of history at 10 Hz per sensor, written at once, then live samples until the
  // periodic fit is TRACKING.
  StampNs last_stamp = 0;
  for (StampNs stamp = t0_ns; stamp < utc_now_ns() - 100'000'000; stamp += 100'000'000) {
    for (const auto& s : kSensors) elevation(s, stamp);
    last_stamp = stamp;
  }
  own_ship();
  bool tracking = false;
  const auto warm_until = Clock::now() + kStuck;
  while (!tracking && Clock::now() < warm_until) {
    last_stamp = std::max(last_stamp + 100'000'000, utc_now_ns());
    for (const auto& s : kSensors) elevation(s, last_stamp);
    own_ship();
    estimate_reader.take(
        [&](const WaveEstimate& e, const auto&) { tracking = tracking || e.status() == WAVE_TRACKING; });
    std::this_thread::sleep_for(100ms);  // the sensors' 10 Hz
  }
  ASSERT_TRUE(tracking) << estimator.log();
  status_reader.take([](const StabilityStatus&, const auto&) {});
  estimate_reader.take([](const WaveEstimate&, const auto&) {});

  // Live: one sensor every 25 ms (each sensor 100 ms apart, far above the 5 ms minimum),
  // stamped now; 4 s, 160 samples.
  std::map<StampNs, Clock::time_point> written_at;
  std::vector<double> estimate_latency_us, status_latency_us, status_stamp_latency_us;
  std::map<StampNs, WaveEstimate> estimates;    // input-driven: stamp == source_stamp
  std::map<StampNs, StabilityStatus> statuses;  // first status per source stamp
  std::map<StampNs, int> statuses_per_stamp;
  const auto poll = [&] {
    const auto now = Clock::now();
    estimate_reader.take([&](const WaveEstimate& e, const auto&) {
      auto it = written_at.find(e.source_stamp_ns());
      if (it == written_at.end() || e.stamp_ns() != e.source_stamp_ns()) return;
      if (estimates.emplace(e.source_stamp_ns(), e).second) {
        estimate_latency_us.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
      }
    });
    status_reader.take([&](const StabilityStatus& s, const auto&) {
      auto it = written_at.find(s.source_stamp_ns());
      if (it == written_at.end()) return;
      ++statuses_per_stamp[s.source_stamp_ns()];
      if (statuses.emplace(s.source_stamp_ns(), s).second) {
        status_latency_us.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
        status_stamp_latency_us.push_back(1e-3 * static_cast<double>(s.stamp_ns() - s.source_stamp_ns()));
      }
    });
  };
  for (int i = 0; i < 160; ++i) {
    const Sensor& sensor = kSensors[i % 4];
    const StampNs stamp = std::max(last_stamp + 1'000'000, utc_now_ns());
    last_stamp = stamp;
    written_at[stamp] = Clock::now();
    elevation(sensor, stamp);
    if (i % 4 == 0) own_ship();
    // Poll often for a fair arrival time, ~25 ms in all (the sensors' pace).
    const auto next = Clock::now() + 25ms;
    while (Clock::now() < next) {
      poll();
      std::this_thread::sleep_for(500us);
    }
  }
  wait_for([&] {
    poll();
    return estimates.size() == written_at.size() && statuses.size() == written_at.size();
  });

  // One WaveEstimate per accepted sample: stamped with the sample, the fit's wave, the phase
  // carried to the sample's stamp (the truth within the fit's accuracy).
  EXPECT_EQ(estimates.size(), written_at.size());
  for (const auto& [stamp, e] : estimates) {
    EXPECT_EQ(e.status(), WAVE_TRACKING) << e.reason();
    EXPECT_NEAR(e.amplitude_m(), wave.amplitude_m, 0.15);
    EXPECT_NEAR(e.wavelength_m(), wave.wavelength_m, 7.5);
    EXPECT_GE(e.phase_rad(), 0.0);
    EXPECT_LT(e.phase_rad(), 2 * kPi);
    const double error = std::remainder(e.phase_rad() - wave.delta(ns_to_s(stamp - t0_ns), -50), 2 * kPi);
    EXPECT_LT(std::abs(error), 5 * kPi / 180) << "phase at " << stamp;
  }
  // One StabilityStatus per accepted sample, carrying its stamp, assessed on the tracked wave.
  EXPECT_EQ(statuses.size(), written_at.size());
  for (const auto& [stamp, _] : written_at) {
    ASSERT_EQ(statuses.count(stamp), 1u) << "no StabilityStatus with source_stamp_ns " << stamp << "\n"
                                         << monitor.log();
    const auto& s = statuses.at(stamp);
    EXPECT_EQ(s.reason().find("assessed in calm water"), std::string::npos) << s.reason();
    EXPECT_GE(s.stamp_ns(), stamp);
  }
  std::printf("[ latency  ] WaveElevation written -> input-driven WaveEstimate received (1 hop + estimator): %s\n",
              percentiles_us(estimate_latency_us).c_str());
  std::printf("[ latency  ] WaveElevation written -> StabilityStatus received (2 hops + both, + 1 hop): %s\n",
              percentiles_us(status_latency_us).c_str());
  std::printf("[ latency  ] StabilityStatus.stamp_ns - source_stamp_ns (up to the monitor's assessment start): %s\n",
              percentiles_us(status_stamp_latency_us).c_str());

  EXPECT_EQ(estimator.terminate(60s), 0) << estimator.log();
  EXPECT_EQ(monitor.terminate(60s), 0) << monitor.log();
  EXPECT_NE(estimator.log().find("mode: input-driven (estimator.publish_on_sample)"), std::string::npos)
      << estimator.log();
  EXPECT_NE(monitor.log().find("mode: input-driven (monitor.publish_on_input)"), std::string::npos) << monitor.log();
  EXPECT_NE(monitor.log().find("input-driven statuses: "), std::string::npos) << monitor.log();
}

TEST(InputDriven, EveryOwnShipStateGivesAReturnPlanCarryingItsStamp) {
  const std::string dir = make_temp_dir("input-driven-planner");
  std::string text = read_file(kConfig + "/return_planner.yaml");
  ASSERT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(kPlannerDomain)));
  ASSERT_TRUE(replace_all(text, "max_target_age_s: 30", "max_target_age_s: 30\n  replan_on_input: true"));
  // tests/data/scenarios/passed_g1.yaml's safe distance, so that a type-1 plan is admissible.
  ASSERT_TRUE(replace_all(text, "safe_distance_m: 1000", "safe_distance_m: 500"));
  ASSERT_TRUE(replace_all(text, "depth: 1,", "depth: 200,"));  // return_plan only: every plan reaches the test
  write_file(dir + "/planner.yaml", text);

  dds::Participant participant(dds_on(kPlannerDomain), "input-driven-planner-test");
  dds::Writer<OwnShipStatePubSubType> own_writer(participant, topic("OwnShipState", false, 5));
  dds::Writer<TargetTrackPubSubType> target_writer(participant, topic("TargetTrack", false, 5));
  dds::Writer<ProgrammedTrackPubSubType> track_writer(participant, topic("ProgrammedTrack", true, 1));
  dds::Reader<ReturnPlanPubSubType> plan_reader(participant, topic("ReturnPlan", true, 1000), nullptr);
  Process planner({kBin + "/shipauto-return-planner", "--config", dir + "/planner.yaml"}, dir + "/planner.log");
  ASSERT_TRUE(wait_for([&] {
    return own_writer.counters().matched_readers.load() >= 1 && target_writer.counters().matched_readers.load() >= 1 &&
           track_writer.counters().matched_readers.load() >= 1 && plan_reader.counters().matched_writers.load() >= 1;
  })) << planner.log();

  ProgrammedTrack track;
  track.vessel_id("own");
  track.stamp_ns(utc_now_ns());
  track.course_deg(0);
  track_writer.write(track);
  // passed_g1.yaml: own ship 1 km to port of its northbound track, the target on its
  // starboard quarter on 315 deg.
  StampNs last_stamp = 0;
  const auto write_inputs = [&](double t_s) {
    StampNs now = std::max(last_stamp + 1'000'000, utc_now_ns());
    last_stamp = now;
    target_writer.write(test::passed_g1_target(now));
    own_writer.write(test::passed_g1_own_ship(now, 7.5 * t_s));
    return now;
  };
  bool planned = false;
  const auto warm_until = Clock::now() + kStuck;
  while (!planned && Clock::now() < warm_until) {
    write_inputs(0);
    std::this_thread::sleep_for(100ms);  // own ship's 10 Hz
    plan_reader.take([&](const ReturnPlan&, const auto&) { planned = true; });
  }
  ASSERT_TRUE(planned) << planner.log();

  // 30 OwnShipState at 10 Hz: each one gives a plan with its stamp.
  std::map<StampNs, Clock::time_point> written_at;
  std::map<StampNs, ReturnPlan> plans;
  std::vector<double> latency_us;
  const auto poll = [&] {
    const auto now = Clock::now();
    plan_reader.take([&](const ReturnPlan& p, const auto&) {
      auto it = written_at.find(p.source_stamp_ns());
      if (it == written_at.end()) return;
      if (plans.emplace(p.source_stamp_ns(), p).second) {
        latency_us.push_back(std::chrono::duration<double, std::micro>(now - it->second).count());
      }
    });
  };
  for (int i = 0; i < 30; ++i) {
    const auto at = Clock::now();
    const StampNs stamp = write_inputs(0.1 * (i + 1));
    written_at[stamp] = at;
    const auto next = Clock::now() + 100ms;  // own ship's 10 Hz
    while (Clock::now() < next) {
      poll();
      std::this_thread::sleep_for(500us);
    }
  }
  wait_for([&] {
    poll();
    return plans.size() == written_at.size();
  });
  EXPECT_EQ(plans.size(), written_at.size());
  for (const auto& [stamp, _] : written_at) {
    ASSERT_EQ(plans.count(stamp), 1u) << "no ReturnPlan with source_stamp_ns " << stamp << "\n" << planner.log();
    const auto& p = plans.at(stamp);
    EXPECT_EQ(p.stamp_ns(), stamp);
    EXPECT_TRUE(p.admissible()) << p.reason();
    EXPECT_GE(p.trajectory_type(), 1) << p.reason();
    // The target was taken into account, as in a periodic replan.
    EXPECT_NE(p.reason().find("situation with target 'T1'"), std::string::npos) << p.reason();
  }
  std::printf(
      "[ latency  ] OwnShipState written -> input-driven ReturnPlan received (2 hops + one plan, 1 target): %s\n",
      percentiles_us(latency_us).c_str());

  EXPECT_EQ(planner.terminate(60s), 0) << planner.log();
  EXPECT_NE(planner.log().find("mode: input-driven (planner.replan_on_input)"), std::string::npos) << planner.log();
  EXPECT_NE(planner.log().find("input-driven plans: "), std::string::npos) << planner.log();

  // planner.min_input_interval_ms bounds the work. With 10 s (its largest value) the first
  // input that passes the gate makes the one plan, and a burst of 20 OwnShipState written at
  // once right after it is skipped, however the processes are scheduled (only a planner
  // stalled for 10 s would let one through: a stuck test).
  ASSERT_TRUE(replace_all(text, "replan_on_input: true", "replan_on_input: true\n  min_input_interval_ms: 10000"));
  write_file(dir + "/planner_limited.yaml", text);
  ASSERT_TRUE(wait_for([&] { return own_writer.counters().matched_readers.load() == 0; }));  // the first one is gone
  Process limited({kBin + "/shipauto-return-planner", "--config", dir + "/planner_limited.yaml"},
                  dir + "/planner_limited.log");
  ASSERT_TRUE(wait_for([&] {
    return own_writer.counters().matched_readers.load() >= 1 && plan_reader.counters().matched_writers.load() >= 1;
  })) << limited.log();
  plan_reader.take([](const ReturnPlan&, const auto&) {});
  // Until the planner has its track and target and makes its first input-driven plan (an
  // input before the track counts as a pass without a plan, and the next passes 10 s later).
  bool first = false;
  const auto first_until = Clock::now() + kStuck;
  while (!first && Clock::now() < first_until) {
    write_inputs(0);
    std::this_thread::sleep_for(100ms);  // own ship's 10 Hz
    plan_reader.take([&](const ReturnPlan& p, const auto&) { first = first || p.admissible(); });
  }
  ASSERT_TRUE(first) << limited.log();
  for (int i = 0; i < 20; ++i) write_inputs(0.1 * (i + 1));
  // Every sample of the burst reached the planner (reliable) before it stops: its writer is
  // told so by the acknowledgements.
  ASSERT_TRUE(own_writer.wait_for_acknowledgments(kStuck)) << limited.log();
  EXPECT_EQ(limited.terminate(kStuck), 0) << limited.log();
  EXPECT_NE(limited.log().find("at most one per 10000 ms"), std::string::npos) << limited.log();
  const std::string log = limited.log();
  const auto at = log.find("input-driven plans: ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string line = log.substr(at, log.find('\n', at) - at);
  unsigned long written = 0, skipped = 0;
  ASSERT_EQ(std::sscanf(line.c_str(), "input-driven plans: %lu written, %lu skipped", &written, &skipped), 2) << line;
  std::printf("[ gate     ] %s\n", line.c_str());
  EXPECT_GE(written, 1u) << line;
  EXPECT_GE(skipped, 1u) << line;  // the burst (some of it may be overwritten in the depth-5 history)
}

}  // namespace
}  // namespace shipauto::test
