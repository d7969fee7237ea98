// The whole pipeline as separate processes over real Fast DDS on this machine: simulator,
// estimator, monitor, planner and recorder from the shipped configuration files (on a
// test domain), a subscriber in the test checking what arrives, and the recording.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <thread>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "services/cli/record_info.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/ProgrammedTrackPubSubTypes.h"
#include "shipauto_idl/ReturnPlanPubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/TargetTrackPubSubTypes.h"
#include "shipauto_idl/WaveElevationPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
const std::string kConfig = SHIPAUTO_SOURCE_DIR "/config";

struct Service {
  const char* name;
  const char* binary;
  const char* config;
};

const Service kServices[] = {
    {"recorder", "shipauto-recorder", "recorder.yaml"},
    {"monitor", "shipauto-stability-monitor", "stability_monitor.yaml"},
    {"estimator", "shipauto-wave-estimator", "wave_estimator.yaml"},
    {"planner", "shipauto-return-planner", "return_planner.yaml"},
    {"simulator", "shipauto-simulator", "simulator.yaml"},
};

// The shipped configuration files, moved to `domain` and recording into `dir`.
void write_configs(const std::string& dir, int domain) {
  for (const auto& s : kServices) {
    std::string text = read_file(kConfig + "/" + s.config);
    ASSERT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain))) << s.config;
    if (std::string(s.name) == "recorder") {
      ASSERT_TRUE(replace_all(text, "file: ../demo-output/recording.db", "file: recording.db"));
    }
    write_file(dir + "/" + s.config, text);
  }
}

config::TopicSettings topic(const std::string& name, bool transient_local) {
  config::TopicSettings t;
  t.name = name;
  t.depth = 50;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  return t;
}

// Subscribes to all seven topics, as any other participant of the domain would.
struct Observer {
  explicit Observer(int domain)
      : participant(settings(domain), "pipeline-test"),
        own(participant, topic("OwnShipState", false), nullptr),
        elevation(participant, topic("WaveElevation", false), nullptr),
        target(participant, topic("TargetTrack", false), nullptr),
        track(participant, topic("ProgrammedTrack", true), nullptr),
        estimate(participant, topic("WaveEstimate", true), nullptr),
        status(participant, topic("StabilityStatus", true), nullptr),
        plan(participant, topic("ReturnPlan", true), nullptr) {}

  static config::DdsSettings settings(int domain) {
    config::DdsSettings s;
    s.domain_id = domain;
    return s;
  }

  void poll() {
    own.take([&](const OwnShipState& s, const auto&) {
      ++counts["OwnShipState"];
      last_own = s;
    });
    elevation.take([&](const WaveElevation&, const auto&) { ++counts["WaveElevation"]; });
    target.take([&](const TargetTrack&, const auto&) { ++counts["TargetTrack"]; });
    track.take([&](const ProgrammedTrack&, const auto&) { ++counts["ProgrammedTrack"]; });
    estimate.take([&](const WaveEstimate& s, const auto&) {
      ++counts["WaveEstimate"];
      last_estimate = s;
    });
    status.take([&](const StabilityStatus& s, const auto&) {
      ++counts["StabilityStatus"];
      last_status = s;
    });
    plan.take([&](const ReturnPlan& s, const auto&) {
      ++counts["ReturnPlan"];
      last_plan = s;
    });
  }

  bool tracking() const { return last_estimate.status() == WAVE_TRACKING; }
  // A status computed on a tracked wave: non-zero moments, fresh inputs.
  bool assessed() const {
    return last_status.inputs_fresh() && last_status.restoring_moment_calm_Nm() > 0 &&
           last_status.reason().find("assessed in calm water") == std::string::npos;
  }

  dds::Participant participant;
  dds::Reader<OwnShipStatePubSubType> own;
  dds::Reader<WaveElevationPubSubType> elevation;
  dds::Reader<TargetTrackPubSubType> target;
  dds::Reader<ProgrammedTrackPubSubType> track;
  dds::Reader<WaveEstimatePubSubType> estimate;
  dds::Reader<StabilityStatusPubSubType> status;
  dds::Reader<ReturnPlanPubSubType> plan;
  std::map<std::string, int> counts;
  OwnShipState last_own;
  WaveEstimate last_estimate;
  StabilityStatus last_status;
  ReturnPlan last_plan;
};

TEST(Pipeline, EveryTopicArrivesWithRealValuesAndIsRecorded) {
  const int domain = 101;
  const std::string dir = make_temp_dir("pipeline");
  write_configs(dir, domain);
  Observer observer(domain);

  std::vector<std::unique_ptr<Process>> procs;
  for (const auto& s : kServices) {
    procs.push_back(
        std::make_unique<Process>(std::vector<std::string>{kBin + "/" + s.binary, "--config", dir + "/" + s.config},
                                  dir + "/" + s.name + ".log"));
  }

  // The estimator needs two encounter periods (~7 s each) in its window to track.
  eventually(
      [&] {
        observer.poll();
        return observer.counts.size() == 7 && observer.tracking() && observer.assessed() &&
               observer.last_plan.trajectory_type() > 0;
      },
      2 * kStuck);
  for (auto& p : procs) ASSERT_TRUE(p->running()) << p->log();

  for (const char* t : {"OwnShipState", "WaveElevation", "TargetTrack", "ProgrammedTrack", "WaveEstimate",
                        "StabilityStatus", "ReturnPlan"}) {
    EXPECT_GT(observer.counts[t], 0) << t << " never arrived";
  }
  // The demo wave: A = 3 m, lambda = 150 m, from 30 deg off the starboard bow.
  const auto& e = observer.last_estimate;
  ASSERT_TRUE(observer.tracking()) << "estimator status " << e.status() << ": " << e.reason();
  EXPECT_NEAR(e.amplitude_m(), 3.0, 0.15);
  EXPECT_NEAR(e.wavelength_m(), 150.0, 7.5);
  EXPECT_NEAR(e.relative_heading_deg(), 30.0, 3.0);
  EXPECT_GT(e.source_stamp_ns(), 0);
  // The monitor assessed the tracked wave at the ship's heel (15 +- 5 deg).
  const auto& st = observer.last_status;
  ASSERT_TRUE(observer.assessed()) << st.reason();
  EXPECT_NEAR(st.heel_deg(), 15.0, 5.5);
  EXPECT_GT(st.restoring_moment_Nm(), 0.0);
  EXPECT_LE(st.restoring_moment_min_Nm(), st.restoring_moment_Nm());
  EXPECT_EQ(st.reference_heel_deg().size(), 3u);
  // The planner found a return for own ship 600 m to starboard of the track.
  const auto& plan = observer.last_plan;
  EXPECT_GE(plan.trajectory_type(), 1);
  EXPECT_LE(plan.trajectory_type(), 3);
  EXPECT_GT(plan.cross_track_m(), 590.0);  // to starboard: positive, and growing on the evasion course
  EXPECT_LT(plan.cross_track_m(), 1000.0);
  EXPECT_LE(plan.t_bn_s(), plan.t_bk_s());
  EXPECT_LE(plan.t_kn_s(), plan.t_kk_s());
  // The simulator publishes target-1's own programmed track (ProgrammedTrack keyed
  // "target-1"), so the planner evaluates Table 1: no row fits the demo's geometry (the
  // target is forward of the beam), so the situation is empty and the reason says why.
  EXPECT_EQ(plan.situation(), "");
  EXPECT_NE(
      plan.reason().find("situation with target 'target-1': unclassified, no row of Table 1 for q_v = -1, q_c = 0"),
      std::string::npos)
      << plan.reason();

  // SIGTERM ends every service with exit code 0 (the recorder last, so that it records
  // everything the others wrote). How long each took is printed: within a second on a
  // machine that keeps up (the services' stop is driven by their loop's wake-up, not a
  // timer), but a loaded machine may take longer, which is no failure of the service.
  for (auto it = procs.rbegin(); it != procs.rend(); ++it) {
    std::chrono::milliseconds took{};
    const auto rc = (*it)->terminate(kStuck, &took);
    ASSERT_TRUE(rc.has_value()) << (*it)->log();
    EXPECT_EQ(*rc, 0) << (*it)->log();
    std::cout << "[ stop     ] " << (*it)->pid() << " exited " << took.count() << " ms after SIGTERM\n";
  }

  auto info = cli::read_recording_info(dir + "/recording.db");
  ASSERT_TRUE(info.ok()) << info.error();
  std::map<std::string, cli::TopicInfo> recorded;
  for (const auto& t : info.value().topics) recorded[t.name] = t;
  for (const char* t : {"OwnShipState", "WaveElevation", "TargetTrack", "ProgrammedTrack", "WaveEstimate",
                        "StabilityStatus", "ReturnPlan"}) {
    ASSERT_EQ(recorded.count(t), 1u) << t;
    EXPECT_GT(recorded[t].count, 0) << t << " not recorded";
    EXPECT_EQ(recorded[t].type, std::string("shipauto::") + t);
    EXPECT_EQ(recorded[t].gaps, 0) << t;
  }
  // The recorder saw at least what the test saw of the sensor stream (both from t = 0).
  EXPECT_GE(recorded["WaveElevation"].count, observer.counts["WaveElevation"] * 9 / 10);
}

TEST(Pipeline, LaunchReportsAKilledServiceAndKeepsTheOthers) {
  const int domain = 102;
  const std::string dir = make_temp_dir("launch");
  write_configs(dir, domain);
  write_file(dir + "/launch.yaml",
             "launch:\n  name: test\n  stop_timeout_s: 5\n  processes:\n"
             "    - {name: recorder, executable: shipauto-recorder, config: recorder.yaml}\n"
             "    - {name: monitor, executable: shipauto-stability-monitor, config: stability_monitor.yaml}\n"
             "    - {name: estimator, executable: shipauto-wave-estimator, config: wave_estimator.yaml}\n"
             "    - {name: simulator, executable: shipauto-simulator, config: simulator.yaml}\n");
  // The launcher finds the services next to itself (the build tree's bin/).
  Process launcher({kBin + "/shipauto", "launch", dir + "/launch.yaml"}, dir + "/launch.log");

  std::smatch m;
  std::string log;
  const std::regex started(R"(started estimator \(pid (\d+)\))");
  // All running and matched: the monitor has said, in a status line, that both its inputs
  // (the estimator's WaveEstimate, the simulator's OwnShipState) are fresh.
  const std::regex monitor_fresh(R"(\[monitor\] .*status: .*inputs fresh;)");
  ASSERT_TRUE(eventually([&] {
    log = launcher.log();
    return std::regex_search(log, m, started) && std::regex_search(log, monitor_fresh);
  })) << log;
  ASSERT_TRUE(std::regex_search(log, m, started)) << log;
  const pid_t estimator = std::stoi(m[1]);
  const std::size_t before_kill = log.size();  // what the monitor says from here on
  ASSERT_EQ(::kill(estimator, SIGKILL), 0);

  // The launcher reports it; the monitor, still running, sees its input go stale.
  bool reported = false, monitor_noticed = false;
  eventually([&] {
    log = launcher.log();
    reported = log.find("estimator (pid " + std::to_string(estimator) + ") killed by signal 9") != std::string::npos;
    monitor_noticed = log.find("[monitor] ") != std::string::npos &&
                      log.find("inputs not fresh: WaveEstimate", before_kill) != std::string::npos;
    return reported && monitor_noticed;
  });
  EXPECT_TRUE(reported) << log;
  EXPECT_TRUE(monitor_noticed) << log;
  EXPECT_TRUE(launcher.running()) << log;

  const auto rc = launcher.terminate(15s);
  log = launcher.log();
  ASSERT_TRUE(rc.has_value()) << log;
  EXPECT_EQ(*rc, 1) << "a failed process makes the launch fail\n" << log;
  for (const char* name : {"recorder", "monitor", "simulator"}) {
    EXPECT_NE(log.find(std::string("launch: ") + name + ": exit 0"), std::string::npos) << name << "\n" << log;
  }
}

TEST(Pipeline, ServicesValidateTheirConfiguration) {
  const std::string monitor = kBin + "/shipauto-stability-monitor";
  const std::string dir = make_temp_dir("validate");
  Process ok({monitor, "--config", kConfig + "/stability_monitor.yaml", "--validate-config"}, dir + "/ok.log");
  EXPECT_EQ(ok.wait(60s), 0) << ok.log();
  const std::string bad = SHIPAUTO_TEST_DATA_DIR "/config/out_of_range.yaml";
  Process negative({monitor, "--config", bad, "--validate-config"}, dir + "/bad.log");
  EXPECT_EQ(negative.wait(60s), 2);
  EXPECT_NE(negative.log().find(bad + ":4:11: ship.beam_m: must be > 0 m, got -13"), std::string::npos)
      << negative.log();
  Process no_args({monitor}, dir + "/noargs.log");
  EXPECT_EQ(no_args.wait(60s), 2);
  EXPECT_NE(no_args.log().find("--config"), std::string::npos) << no_args.log();
  for (const auto& s : kServices) {
    Process p({kBin + "/" + s.binary, "--config", kConfig + "/" + s.config, "--validate-config"},
              dir + "/" + s.name + ".log");
    EXPECT_EQ(p.wait(60s), 0) << p.log();
  }
}

}  // namespace
}  // namespace shipauto::test
