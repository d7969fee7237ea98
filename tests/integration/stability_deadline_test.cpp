// The stability monitor's DEADLINE contract over real Fast DDS: the test publishes the
// monitor's inputs, stops and restarts the wave estimate, and kills the monitor. What is
// asserted holds however the machine schedules the processes: an input is never called stale
// before its deadline has passed since it was last written, it is called stale (and fresh
// again) eventually, and every bad sample is counted. How long each took is printed, not
// asserted: a loaded machine may stall any process for seconds.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <thread>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "shipauto_idl/OwnShipStatePubSubTypes.h"
#include "shipauto_idl/StabilityStatusPubSubTypes.h"
#include "shipauto_idl/WaveEstimatePubSubTypes.h"
#include "tests/integration/process.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

config::TopicSettings topic(const std::string& name, double deadline_ms, double lease_ms, bool transient_local) {
  config::TopicSettings t;
  t.name = name;
  t.deadline_ms = deadline_ms;
  t.liveliness_lease_ms = lease_ms;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  t.depth = transient_local ? 1 : 5;
  return t;
}

WaveEstimate tracked_wave() {
  WaveEstimate w;
  w.vessel_id("own");
  w.stamp_ns(utc_now_ns());
  w.amplitude_m(3.0);
  w.wavelength_m(150.0);
  w.encounter_period_s(6.88);
  w.encounter_frequency_radps(2 * 3.14159265358979 / 6.88);
  w.wave_period_s(9.8);
  w.celerity_mps(15.3);
  w.relative_heading_deg(30.0);
  w.phase_rad(1.0);
  w.quality(1.0);
  w.status(WAVE_TRACKING);
  return w;
}

OwnShipState own_ship() {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(utc_now_ns());
  s.speed_mps(7.5);
  s.course_deg(30);
  s.heading_deg(30);
  s.heel_deg(15.0);
  s.draft_m(4.0);
  return s;
}

class MonitorDeadlines : public ::testing::Test {
 protected:
  // Each test on its own domain: ctest runs them in parallel.
  static int domain_of_current_test() {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    static const char* names[] = {"StaleWaveInputWithinTheDeadlineAndFreshAgain", "StaleOwnShipInputIsNamed",
                                  "KilledMonitorMissesItsDeadlineAndLosesLiveliness",
                                  "ImpossibleSamplesAreDroppedCountedAndLogged"};
    for (int i = 0; i < 4; ++i) {
      if (name == names[i]) return 121 + i;
    }
    return 129;
  }

  void SetUp() override {
    const int kDomain = domain_of_current_test();
    dir_ = make_temp_dir("monitor-deadlines");
    std::string text = read_file(SHIPAUTO_SOURCE_DIR "/config/stability_monitor.yaml");
    ASSERT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(kDomain)));
    write_file(dir_ + "/monitor.yaml", text);
    config::DdsSettings dds;
    dds.domain_id = kDomain;
    participant_ = std::make_unique<dds::Participant>(dds, "deadline-test");
    // Offered deadlines within the monitor's requested ones (1000 ms and 500 ms).
    wave_writer_ =
        std::make_unique<dds::Writer<WaveEstimatePubSubType>>(*participant_, topic("WaveEstimate", 500, 0, true));
    own_writer_ =
        std::make_unique<dds::Writer<OwnShipStatePubSubType>>(*participant_, topic("OwnShipState", 200, 0, false));
    // Requested as any consumer of the monitor would: its offered deadline and lease.
    status_reader_ = std::make_unique<dds::Reader<StabilityStatusPubSubType>>(
        *participant_, topic("StabilityStatus", 1000, 2000, true), nullptr);
    monitor_ = std::make_unique<Process>(std::vector<std::string>{SHIPAUTO_BINARY_DIR "/bin/shipauto-stability-monitor",
                                                                  "--config", dir_ + "/monitor.yaml"},
                                         dir_ + "/monitor.log");
  }

  // Publishes at the inputs' own rates (OwnShipState 10 Hz, WaveEstimate 5 Hz; wave only
  // when `with_wave`) and returns true as soon as `until(status)` holds for a received
  // status; gives up only after `limit` (a stuck test).
  template <typename Pred>
  bool run(bool with_wave, Pred until, Clock::time_point* when = nullptr, std::chrono::milliseconds limit = kStuck) {
    const auto end = Clock::now() + limit;
    int tick = 0;
    while (Clock::now() < end) {
      own_writer_->write(own_ship());
      if (with_wave && tick % 2 == 0) {
        wave_writer_->write(tracked_wave());
        last_wave_write_ = Clock::now();
      }
      ++tick;
      bool hit = false;
      status_reader_->take([&](const StabilityStatus& s, const auto&) {
        last_ = s;
        if (!hit && until(s)) hit = true;
      });
      if (hit) {
        if (when) *when = Clock::now();
        return true;
      }
      std::this_thread::sleep_for(100ms);  // the publishing rate, not a synchronisation
    }
    return false;
  }

  Clock::time_point last_wave_write_{};

  std::string dir_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<WaveEstimatePubSubType>> wave_writer_;
  std::unique_ptr<dds::Writer<OwnShipStatePubSubType>> own_writer_;
  std::unique_ptr<dds::Reader<StabilityStatusPubSubType>> status_reader_;
  std::unique_ptr<Process> monitor_;
  StabilityStatus last_;
};

bool fresh_and_assessed(const StabilityStatus& s) {
  return s.inputs_fresh() && s.restoring_moment_calm_Nm() > 0 &&
         s.reason().find("assessed in calm water") == std::string::npos;
}

TEST_F(MonitorDeadlines, StaleWaveInputWithinTheDeadlineAndFreshAgain) {
  ASSERT_TRUE(run(true, fresh_and_assessed)) << last_.reason() << "\n" << monitor_->log();
  EXPECT_NEAR(last_.heel_deg(), 15.0, 1e-9);

  // Stop the wave source: the monitor's requested 1000 ms deadline expires.
  const auto last_wave = last_wave_write_;
  Clock::time_point stale_at;
  ASSERT_TRUE(run(
      false, [](const StabilityStatus& s) { return !s.inputs_fresh(); }, &stale_at))
      << monitor_->log();
  const auto stale_after = std::chrono::duration_cast<std::chrono::milliseconds>(stale_at - last_wave);
  std::cout << "inputs_fresh false " << stale_after.count() << " ms after the last WaveEstimate (deadline 1000 ms)\n";
  // The monitor counts from when it received the sample, which is after the write; 10 ms for
  // the granularity of the two processes' timers.
  EXPECT_GE(stale_after.count(), 1000 - 10) << "stale before the deadline";
  EXPECT_NE(last_.reason().find("stale input: WaveEstimate"), std::string::npos) << last_.reason();
  EXPECT_EQ(last_.reason().find("OwnShipState"), std::string::npos) << "only the wave is stale: " << last_.reason();
  EXPECT_GE(last_.level(), STABILITY_CAUTION);

  // Restart it: fresh again at the next samples.
  const auto restarted = Clock::now();
  Clock::time_point fresh_at;
  ASSERT_TRUE(run(true, fresh_and_assessed, &fresh_at)) << last_.reason();
  std::cout << "fresh again " << std::chrono::duration_cast<std::chrono::milliseconds>(fresh_at - restarted).count()
            << " ms after the wave source restarted\n";
  EXPECT_EQ(monitor_->terminate(60s), 0) << monitor_->log();
}

TEST_F(MonitorDeadlines, StaleOwnShipInputIsNamed) {
  ASSERT_TRUE(run(true, fresh_and_assessed)) << last_.reason() << "\n" << monitor_->log();
  const auto end = Clock::now() + kStuck;
  bool stale = false;
  while (Clock::now() < end && !stale) {  // wave only: OwnShipState's 500 ms deadline expires
    wave_writer_->write(tracked_wave());
    status_reader_->take([&](const StabilityStatus& s, const auto&) {
      last_ = s;
      stale = stale || (!s.inputs_fresh() && s.reason().find("stale input: OwnShipState") != std::string::npos);
    });
    std::this_thread::sleep_for(100ms);  // the wave's publishing rate
  }
  EXPECT_TRUE(stale) << last_.reason();
  EXPECT_EQ(monitor_->terminate(60s), 0) << monitor_->log();
}

TEST_F(MonitorDeadlines, KilledMonitorMissesItsDeadlineAndLosesLiveliness) {
  ASSERT_TRUE(run(true, fresh_and_assessed)) << last_.reason() << "\n" << monitor_->log();
  const auto missed_before = status_reader_->counters().deadline_missed.load();
  const auto lost_before = status_reader_->counters().liveliness_lost.load();
  const auto killed = Clock::now();
  monitor_->kill_hard();
  Clock::time_point missed_at{}, lost_at{};
  const bool both = eventually([&] {
    if (missed_at == Clock::time_point{} && status_reader_->counters().deadline_missed.load() > missed_before)
      missed_at = Clock::now();
    if (lost_at == Clock::time_point{} && status_reader_->counters().liveliness_lost.load() > lost_before)
      lost_at = Clock::now();
    return missed_at != Clock::time_point{} && lost_at != Clock::time_point{};
  });
  using std::chrono::duration_cast;
  using std::chrono::milliseconds;
  ASSERT_TRUE(missed_at != Clock::time_point{}) << "requested-deadline-missed never fired";
  ASSERT_TRUE(lost_at != Clock::time_point{}) << "liveliness never lost";
  EXPECT_TRUE(both);
  std::cout << "after SIGKILL: deadline (1000 ms) missed at " << duration_cast<milliseconds>(missed_at - killed).count()
            << " ms, liveliness (lease 2000 ms) lost at " << duration_cast<milliseconds>(lost_at - killed).count()
            << " ms\n";
}

TEST_F(MonitorDeadlines, ImpossibleSamplesAreDroppedCountedAndLogged) {
  ASSERT_TRUE(run(true, fresh_and_assessed)) << last_.reason() << "\n" << monitor_->log();
  // Bad samples in rounds, each closed by what the test waits to see in a status, so that the
  // monitor has taken (and counted) every bad sample of the round whatever the scheduling:
  // 4 bad OwnShipState (the reader keeps 5) and then a good one with a heel of its own; one
  // bad WaveEstimate (the reader keeps 1) while the wave is stale, which the status's reason
  // counts ("N sample(s) rejected since the last accepted one").
  ASSERT_TRUE(run(false, [](const StabilityStatus& s) {
    return !s.inputs_fresh() && s.reason().find("stale input: WaveEstimate") != std::string::npos;
  })) << last_.reason();
  int bad = 0;
  for (int round = 0; round < 25; ++round) {
    for (int j = 0; j < 4; ++j, ++bad) {
      OwnShipState s = own_ship();
      s.heel_deg(j % 2 ? 95.0 : std::numeric_limits<double>::infinity());
      if (j == 3) {
        s.heel_deg(15.0);
        s.draft_m(12.0);  // deeper than the hull (10 m)
      }
      own_writer_->write(s);
    }
    WaveEstimate w = tracked_wave();
    w.wavelength_m(round % 2 ? std::nan("") : -150.0);
    wave_writer_->write(w);
    ++bad;
    OwnShipState good = own_ship();
    const double heel = 10.0 + 0.01 * round;
    good.heel_deg(heel);
    own_writer_->write(good);
    const std::string rejected =
        "WaveEstimate (" + std::to_string(round + 1) + " sample(s) rejected since the last accepted one";
    ASSERT_TRUE(eventually([&] {
      bool seen = false;
      status_reader_->take([&](const StabilityStatus& st, const auto&) {
        last_ = st;
        seen = seen || (std::abs(st.heel_deg() - heel) < 1e-9 && st.reason().find(rejected) != std::string::npos);
      });
      return seen;
    })) << "round "
        << round << ": " << last_.reason() << "\n"
        << monitor_->log();
  }
  // Good samples keep the status fresh and assessed at the good heel.
  ASSERT_TRUE(run(true, [](const StabilityStatus& s) {
    return fresh_and_assessed(s) && std::abs(s.heel_deg() - 15.0) < 1e-9;
  })) << last_.reason();
  EXPECT_TRUE(monitor_->running());
  EXPECT_EQ(monitor_->terminate(60s), 0);
  const std::string log = monitor_->log();
  EXPECT_NE(log.find("dropped sample: "), std::string::npos) << log;
  // Every reason of both inputs in the stop line's breakdown.
  const auto breakdown = log.find("samples dropped by reason: ");
  ASSERT_NE(breakdown, std::string::npos) << log;
  const std::string reasons = log.substr(breakdown, log.find('\n', breakdown) - breakdown);
  for (const char* why : {"OwnShipState.heel_deg not finite: 50", "OwnShipState.heel_deg out of range: 25",
                          "OwnShipState.draft_m out of range: 25", "WaveEstimate.wavelength_m out of range: 13",
                          "WaveEstimate.wavelength_m not finite: 12"}) {
    EXPECT_NE(reasons.find(why), std::string::npos) << why << " not in: " << reasons;
  }
  // Rate-limited: a handful of lines for hundreds of bad samples, and the total in the final status.
  std::size_t lines = 0;
  for (auto pos = log.find("dropped sample:"); pos != std::string::npos; pos = log.find("dropped sample:", pos + 1))
    ++lines;
  EXPECT_LE(lines, 3u) << log;
  const auto total_at = log.rfind(" samples dropped");
  ASSERT_NE(total_at, std::string::npos) << log;
  const auto number_at = log.rfind(' ', total_at - 1) + 1;
  EXPECT_EQ(std::stoi(log.substr(number_at, total_at - number_at)), bad) << log;
}

}  // namespace
}  // namespace shipauto::test
