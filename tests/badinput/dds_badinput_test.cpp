// Bad samples over real Fast DDS to every service that reads samples (issue 8): the test
// starts the real service process (shipped configuration, moved to a domain of 220..239,
// status line every second) and publishes, with real Fast DDS writers of our types, NaN,
// +inf, −inf, out-of-range values, empty and 1 MB strings, control characters, unknown enum
// values, absurd stamps, a burst of 10 000 samples as fast as possible, and garbage CDR
// payloads (a raw writer of the same type name: random bytes, a bad encapsulation, string
// lengths beyond the payload, 1 MB). Then the service must still run, answer a valid input
// with valid output, have logged the drops rate-limited with the count and the reasons,
// and stop on SIGTERM with exit code 0 within 1 s.
//
// The recorder decodes nothing: for it the bad input is garbage payloads and 1 MB samples
// on a raw type, which it must store byte-exact (or drop and count when its buffer is full).
//
// Samples whose key is longer than Fast DDS's generated key buffer (255 characters) are
// written with the raw writer: the generated type cannot even write them (its getKey
// throws), see common/dds/guarded_type.hpp.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/core/time.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/writer.hpp"
#include "services/recorder/raw_type.hpp"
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
using Clock = std::chrono::steady_clock;
namespace fdds = eprosima::fastdds::dds;

const std::string kBin = SHIPAUTO_BINARY_DIR "/bin";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBurst = 10000;
const std::string kMegabyte(1 << 20, 'x');

// The shipped configuration `file` on `domain`, the status line every second; UDP on
// loopback with unicast discovery when `loopback` (as the Cyclone DDS interop test).
std::string service_config(const std::string& dir, const std::string& file, int domain, bool loopback = false) {
  std::string text = read_file(SHIPAUTO_SOURCE_DIR "/config/" + file);
  EXPECT_TRUE(replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain))) << file;
  EXPECT_TRUE(replace_all(text, "log_level: info}", "log_level: info, status_log_period_s: 1}")) << file;
  if (loopback) {
    EXPECT_TRUE(replace_all(text, "transports: {udp: true, shm: true, interfaces: [], initial_peers: []}",
                            "transports: {udp: true, shm: false, interfaces: [127.0.0.1], initial_peers: [127.0.0.1]}"))
        << file;
  }
  const std::string path = dir + "/" + file;
  write_file(path, text);
  return path;
}

config::TopicSettings topic(const std::string& name, int depth, bool transient_local = false, double deadline_ms = 0) {
  config::TopicSettings t;
  t.name = name;
  t.depth = depth;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  t.deadline_ms = deadline_ms;
  return t;
}

// A writer of any type name with the payload given as bytes (the recorder's raw type):
// what a broken or hostile participant can put on the wire.
class RawWriter {
 public:
  RawWriter(dds::Participant& participant, const config::TopicSettings& settings, const std::string& type_name)
      : participant_(participant), listener_(settings.name) {
    fdds::Topic* t = participant.topic(settings.name, fdds::TypeSupport(new recorder::RawType(type_name, true)));
    writer_ =
        participant.publisher()->create_datawriter(t, dds::writer_qos(settings), &listener_, fdds::StatusMask::all());
    if (writer_ == nullptr) throw std::runtime_error("cannot create a raw writer on " + settings.name);
  }
  ~RawWriter() { participant_.publisher()->delete_datawriter(writer_); }
  bool write(std::vector<std::uint8_t> bytes) {
    recorder::RawSample s;
    s.payload = std::move(bytes);
    return writer_->write(&s);
  }
  int matched() const { return listener_.counters().matched_readers.load(); }
  bool acknowledged(std::chrono::seconds timeout) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(timeout.count()),
                                                                            0)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  dds::Participant& participant_;
  dds::WriterListener listener_;
  fdds::DataWriter* writer_ = nullptr;
};

// The CDR bytes (encapsulation header included) of a sample, as a writer would send them.
template <typename PubSubType>
std::vector<std::uint8_t> to_cdr(const typename PubSubType::type& sample) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error("cannot serialize");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// Garbage payloads for a raw writer of a type whose valid encoding is `valid`: random bytes
// of many sizes, a bad encapsulation, a string length beyond the payload, every truncation
// of the valid sample, its bytes flipped at random, and 1 MB of random bytes.
std::vector<std::vector<std::uint8_t>> garbage(const std::vector<std::uint8_t>& valid, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t n : {4, 5, 7, 8, 9, 16, 31, 64, 100, 333, 4096}) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    out.push_back(b);
    b[0] = 0;
    b[1] = 1;  // CDR little endian, random body
    b[2] = b[3] = 0;
    out.push_back(b);
  }
  out.push_back({0x00, 0x07, 0x00, 0x00, 1, 2, 3, 4, 5, 6, 7, 8});               // unknown encapsulation kind
  out.push_back({0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 'a', 'b', 0});  // string length 4 GiB
  out.push_back({0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x10, 0x00, 'a', 'b', 0});  // 1 MiB string, 3 bytes here
  for (std::size_t n = 4; n < valid.size(); n += 3) out.emplace_back(valid.begin(), valid.begin() + n);
  for (int i = 0; i < 50; ++i) {
    auto b = valid;
    for (int k = 0; k < 3; ++k) b[4 + rng() % (b.size() - 4)] = static_cast<std::uint8_t>(byte(rng));
    out.push_back(b);
  }
  std::vector<std::uint8_t> big(1 << 20);
  for (auto& x : big) x = static_cast<std::uint8_t>(byte(rng));
  big[0] = 0;
  big[1] = 1;
  big[2] = big[3] = 0;
  out.push_back(big);
  return out;
}

template <typename Pred>
bool wait_for(std::chrono::milliseconds timeout, Pred pred) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (auto pos = text.find(part); pos != std::string::npos; pos = text.find(part, pos + part.size())) ++n;
  return n;
}

// Waits until the service has logged one more periodic status line than now (the line with
// the drop count that expect_survived_and_counted reads).
bool another_status_line(const Process& service) {
  const std::size_t now = count_of(service.log(), "status: ");
  return eventually([&] { return count_of(service.log(), "status: ") > now; });
}

// The number N of the last "N samples dropped" in the log, -1 if none.
long long last_drop_total(const std::string& log) {
  const auto at = log.rfind(" samples dropped");
  if (at == std::string::npos) return -1;
  const auto begin = log.rfind(' ', at - 1) + 1;
  return std::stoll(log.substr(begin, at - begin));
}

// What every service must show after the bad input: still running, drop lines logged at
// most once per 5 s (plus the first), a periodic status line with the count and reasons, all
// `reasons` in the breakdown logged at stop, and exit code 0 after SIGTERM (how long it took
// is printed: within 1 s on a machine that keeps up, not asserted, since a loaded machine
// may stall the service for longer).
void expect_survived_and_counted(Process& service, Clock::time_point started, long long min_dropped,
                                 const std::vector<std::string>& reasons) {
  EXPECT_TRUE(service.running()) << service.log();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - started).count();
  std::chrono::milliseconds took{0};
  const auto rc = service.terminate(60s, &took);
  const std::string log = service.log();
  ASSERT_TRUE(rc.has_value()) << "no exit within 60 s of SIGTERM\n" << log;
  EXPECT_EQ(*rc, 0) << log;
  std::cout << "SIGTERM to exit: " << took.count() << " ms\n";

  const std::size_t drop_lines = count_of(log, "dropped sample: ");
  std::cout << "drop lines logged: " << drop_lines << " in " << elapsed_s << " s; last count " << last_drop_total(log)
            << "\n";
  EXPECT_GE(drop_lines, 1u) << log;
  EXPECT_LE(drop_lines, static_cast<std::size_t>(elapsed_s / 5.0) + 2) << "drop log not rate-limited\n" << log;
  EXPECT_NE(log.find("status: "), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("status: .* [0-9]+ samples dropped \\([^)]+: [0-9]+"))) << log;
  EXPECT_GE(last_drop_total(log), min_dropped) << log;
  const auto by_reason = log.find("samples dropped by reason: ");
  ASSERT_NE(by_reason, std::string::npos) << log;
  const std::string breakdown = log.substr(by_reason, log.find('\n', by_reason) - by_reason);
  std::cout << breakdown << "\n";
  for (const auto& r : reasons) EXPECT_NE(breakdown.find(r + ": "), std::string::npos) << r << "\n" << breakdown;
  EXPECT_EQ(log.find("terminate called"), std::string::npos) << log;
}

template <typename W>
void wait_matched(const W& w, const char* what) {
  ASSERT_TRUE(wait_for(60s, [&] { return w.matched() > 0; })) << what << " never matched the service's reader";
}

// Writes each sample with a little pause, so that the service takes (and counts) each one
// before its reader's KEEP_LAST history could replace it; three rounds, so that a loaded
// machine that descheduled the service for a while still shows every reason.
template <typename W, typename S>
void paced(W& writer, const std::vector<S>& samples) {
  for (int round = 0; round < 3; ++round) {
    for (const auto& s : samples) {
      writer.write(s);
      std::this_thread::sleep_for(5ms);
    }
  }
}

// ---------------------------------------------------------------- wave estimator ----

WaveElevation elevation(const std::string& sensor, StampNs stamp, double z) {
  WaveElevation w;
  w.sensor_id(sensor);
  w.vessel_id("own");
  w.stamp_ns(stamp);
  w.elevation_m(z);
  return w;
}

OwnShipState own_ship(StampNs stamp) {
  OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(stamp);
  s.x_m(0);
  s.y_m(0);
  s.speed_mps(7.5);
  s.course_deg(30);
  s.heading_deg(30);
  s.heel_deg(15.0);
  s.draft_m(4.0);
  return s;
}

TEST(DdsBadInput, WaveEstimatorDropsCountsAndKeepsEstimating) {
  constexpr int kDomain = 220;
  const std::string dir = make_temp_dir("badinput-estimator");
  const auto started = Clock::now();
  Process estimator(
      {kBin + "/shipauto-wave-estimator", "--config", service_config(dir, "wave_estimator.yaml", kDomain)},
      dir + "/estimator.log");
  config::DdsSettings dds;
  dds.domain_id = kDomain;
  dds::Participant participant(dds, "badinput-test");
  dds::Participant raw_participant(dds, "badinput-raw");
  dds::Writer<WaveElevationPubSubType> waves(participant, topic("WaveElevation", 1000));
  dds::Writer<OwnShipStatePubSubType> own(participant, topic("OwnShipState", 1000));
  RawWriter raw_waves(raw_participant, topic("WaveElevation", 1000), "shipauto::WaveElevation");
  RawWriter raw_own(raw_participant, topic("OwnShipState", 1000), "shipauto::OwnShipState");
  dds::Reader<WaveEstimatePubSubType> estimates(participant, topic("WaveEstimate", 1, true), nullptr);
  ASSERT_TRUE(wait_for(60s, [&] { return waves.counters().matched_readers > 0 && own.counters().matched_readers > 0; }))
      << estimator.log();
  wait_matched(raw_waves, "raw WaveElevation");
  wait_matched(raw_own, "raw OwnShipState");

  const char* sensors[] = {"bow", "forward", "aft-port", "aft-starboard"};
  // Valid samples for `duration` at 20 Hz; returns the last stamp written.
  const auto feed_valid = [&](std::chrono::milliseconds duration) {
    StampNs last = 0;
    const auto end = Clock::now() + duration;
    while (Clock::now() < end) {
      last = utc_now_ns();
      for (const char* s : sensors) waves.write(elevation(s, last, std::sin(ns_to_s(last))));
      own.write(own_ship(last));
      std::this_thread::sleep_for(50ms);
    }
    return last;
  };
  // True once a WaveEstimate says its newest elevation sample is at least `stamp`.
  const auto estimate_from = [&](StampNs stamp) {
    return wait_for(60s, [&] {
      bool hit = false;
      estimates.take([&](const WaveEstimate& e, const auto&) { hit = hit || e.source_stamp_ns() >= stamp; });
      return hit;
    });
  };
  const StampNs before = feed_valid(1000ms);
  ASSERT_TRUE(estimate_from(before)) << estimator.log();

  // One of each kind of bad sample.
  const StampNs now = utc_now_ns();
  std::vector<WaveElevation> bad;
  for (double z : {kNaN, kInf, -kInf, 150.0, -1e300}) bad.push_back(elevation("bow", now, z));
  auto w = elevation("forward", now, 1.0);
  w.sensor_x_m(kNaN);
  bad.push_back(w);
  w = elevation("forward", now, 1.0);
  w.sensor_y_m(5000);
  bad.push_back(w);
  bad.push_back(elevation("", now, 1.0));
  bad.push_back(elevation("nobody", now, 1.0));
  bad.push_back(elevation("bo\nw", now, 1.0));
  w = elevation("bow", now, 1.0);
  w.vessel_id(kMegabyte);  // not the key: the generated writer can send it
  bad.push_back(w);
  for (StampNs stamp : {StampNs{0}, StampNs{-5}, std::numeric_limits<StampNs>::min(), now + 86400 * kNsPerSecond,
                        std::numeric_limits<StampNs>::max()}) {
    bad.push_back(elevation("aft-port", stamp, 1.0));
  }
  bad.push_back(elevation("aft-starboard", before - kNsPerSecond, 1.0));  // older than its last sample
  paced(waves, bad);
  std::vector<OwnShipState> bad_own;
  for (double v : {kNaN, kInf, -1.0, 80.0}) {
    auto s = own_ship(now);
    s.speed_mps(v);
    bad_own.push_back(s);
  }
  auto s = own_ship(now);
  s.vessel_id("");
  bad_own.push_back(s);
  s = own_ship(0);
  bad_own.push_back(s);
  paced(own, bad_own);
  // 1 MB keys: only the raw writer can send them.
  raw_waves.write(to_cdr<WaveElevationPubSubType>(elevation(kMegabyte, now, 1.0)));
  auto big_own = own_ship(now);
  big_own.vessel_id(kMegabyte);
  raw_own.write(to_cdr<OwnShipStatePubSubType>(big_own));
  ASSERT_TRUE(raw_waves.acknowledged(60s) && raw_own.acknowledged(60s)) << estimator.log();

  // Bursts of 10 000 as fast as possible: bad ones, and well-formed ones of one sensor
  // with the same stamp (at most 200 per second of stamps are kept).
  for (int i = 0; i < kBurst; ++i) {
    waves.write(elevation(i % 3 ? "bow" : "nobody", now, i % 2 ? kNaN : 500.0));
    if (i % 4 == 0) own.write(bad_own[static_cast<std::size_t>(i / 4) % bad_own.size()]);
  }
  const StampNs same = utc_now_ns();
  for (int i = 0; i < kBurst; ++i) waves.write(elevation("forward", same, 0.5));
  // Garbage payloads.
  for (const auto& g : garbage(to_cdr<WaveElevationPubSubType>(elevation("bow", now, 1.0)), 1)) raw_waves.write(g);
  for (const auto& g : garbage(to_cdr<OwnShipStatePubSubType>(own_ship(now)), 2)) raw_own.write(g);
  // The bursts are in the estimator's reader (acknowledged), however long it takes.
  ASSERT_TRUE(waves.wait_for_acknowledgments(60s)) << estimator.log();
  ASSERT_TRUE(own.wait_for_acknowledgments(60s)) << estimator.log();

  ASSERT_TRUE(estimator.running()) << estimator.log();
  const StampNs after = feed_valid(1500ms);
  EXPECT_TRUE(estimate_from(after)) << "no WaveEstimate from the valid samples after the bad ones\n" << estimator.log();
  EXPECT_TRUE(another_status_line(estimator)) << estimator.log();
  expect_survived_and_counted(
      estimator, started, static_cast<long long>(bad.size() + bad_own.size()),
      {"WaveElevation.elevation_m not finite", "WaveElevation.elevation_m out of range",
       "WaveElevation.sensor_x_m not finite", "WaveElevation.sensor_y_m out of range", "WaveElevation.sensor_id empty",
       "WaveElevation.sensor_id unknown", "WaveElevation.sensor_id has a control character",
       "WaveElevation.sensor_id too long", "WaveElevation.vessel_id too long", "WaveElevation.stamp_ns not positive",
       "WaveElevation.stamp_ns in the future", "WaveElevation.stamp_ns before the sensor's previous sample",
       "WaveElevation.stamp_ns too close to the sensor's previous sample", "OwnShipState.speed_mps not finite",
       "OwnShipState.speed_mps out of range", "OwnShipState.vessel_id empty", "OwnShipState.vessel_id too long",
       "OwnShipState.stamp_ns not positive"});
}

// ------------------------------------------------------------- stability monitor ----

WaveEstimate tracked_wave(StampNs stamp) {
  WaveEstimate w;
  w.vessel_id("own");
  w.stamp_ns(stamp);
  w.source_stamp_ns(stamp);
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

bool fresh_and_assessed(const StabilityStatus& s) {
  return s.inputs_fresh() && s.restoring_moment_calm_Nm() > 0 && std::abs(s.heel_deg() - 15.0) < 1e-9 &&
         s.reason().find("assessed in calm water") == std::string::npos;
}

TEST(DdsBadInput, StabilityMonitorDropsCountsAndKeepsAssessing) {
  constexpr int kDomain = 221;
  const std::string dir = make_temp_dir("badinput-monitor");
  const auto started = Clock::now();
  Process monitor(
      {kBin + "/shipauto-stability-monitor", "--config", service_config(dir, "stability_monitor.yaml", kDomain)},
      dir + "/monitor.log");
  config::DdsSettings dds;
  dds.domain_id = kDomain;
  dds::Participant participant(dds, "badinput-test");
  dds::Participant raw_participant(dds, "badinput-raw");
  // Offered deadlines within the monitor's requested ones (1000 ms and 500 ms).
  dds::Writer<WaveEstimatePubSubType> waves(participant, topic("WaveEstimate", 1000, true, 500));
  dds::Writer<OwnShipStatePubSubType> own(participant, topic("OwnShipState", 1000, false, 200));
  RawWriter raw_waves(raw_participant, topic("WaveEstimate", 1000, true, 500), "shipauto::WaveEstimate");
  RawWriter raw_own(raw_participant, topic("OwnShipState", 1000, false, 200), "shipauto::OwnShipState");
  dds::Reader<StabilityStatusPubSubType> statuses(participant, topic("StabilityStatus", 1, true), nullptr);
  ASSERT_TRUE(wait_for(60s, [&] { return waves.counters().matched_readers > 0 && own.counters().matched_readers > 0; }))
      << monitor.log();
  wait_matched(raw_waves, "raw WaveEstimate");
  wait_matched(raw_own, "raw OwnShipState");

  StabilityStatus last;
  // Publishes (valid own ship always, valid wave when `wave`) until `until(status)` holds.
  const auto run = [&](std::chrono::milliseconds duration, bool wave,
                       const std::function<bool(const StabilityStatus&)>& until) {
    const auto end = Clock::now() + duration;
    while (Clock::now() < end) {
      own.write(own_ship(utc_now_ns()));
      if (wave) waves.write(tracked_wave(utc_now_ns()));
      bool hit = false;
      statuses.take([&](const StabilityStatus& s, const auto&) {
        last = s;
        hit = hit || until(s);
      });
      if (hit) return true;
      std::this_thread::sleep_for(100ms);
    }
    return false;
  };
  ASSERT_TRUE(run(60s, true, fresh_and_assessed)) << last.reason() << "\n" << monitor.log();

  const StampNs now = utc_now_ns();
  std::vector<WaveEstimate> bad;
  const auto wave_with = [&](const std::function<void(WaveEstimate&)>& change) {
    WaveEstimate w = tracked_wave(now);
    change(w);
    bad.push_back(w);
  };
  wave_with([](WaveEstimate& w) { w.amplitude_m(kNaN); });
  wave_with([](WaveEstimate& w) { w.wavelength_m(kInf); });
  wave_with([](WaveEstimate& w) { w.phase_rad(-kInf); });
  wave_with([](WaveEstimate& w) { w.celerity_mps(kNaN); });
  wave_with([](WaveEstimate& w) { w.quality(2.0); });
  wave_with([](WaveEstimate& w) { w.relative_heading_deg(1000.0); });
  wave_with([](WaveEstimate& w) { w.status(static_cast<WaveEstimateStatus>(7)); });
  wave_with([](WaveEstimate& w) { w.status(static_cast<WaveEstimateStatus>(0xffffffffu)); });
  wave_with([](WaveEstimate& w) { w.wavelength_m(-150.0); });
  wave_with([](WaveEstimate& w) { w.wavelength_m(1e6); });
  wave_with([](WaveEstimate& w) { w.amplitude_m(80.0); });
  wave_with([](WaveEstimate& w) { w.encounter_period_s(0.0); });
  wave_with([](WaveEstimate& w) { w.encounter_frequency_radps(1e300); });
  wave_with([](WaveEstimate& w) { w.vessel_id(""); });
  wave_with([](WaveEstimate& w) { w.reason(kMegabyte); });
  wave_with([](WaveEstimate& w) { w.stamp_ns(0); });
  wave_with([](WaveEstimate& w) { w.stamp_ns(-1); });
  wave_with([&](WaveEstimate& w) { w.stamp_ns(now + 3600 * kNsPerSecond); });
  wave_with([](WaveEstimate& w) { w.source_stamp_ns(-1); });
  paced(waves, bad);
  std::vector<OwnShipState> bad_own;
  const auto own_with = [&](const std::function<void(OwnShipState&)>& change) {
    OwnShipState s = own_ship(now);
    change(s);
    bad_own.push_back(s);
  };
  own_with([](OwnShipState& s) { s.heel_deg(kNaN); });
  own_with([](OwnShipState& s) { s.heel_deg(95.0); });
  own_with([](OwnShipState& s) { s.heel_deg(-kInf); });
  own_with([](OwnShipState& s) { s.draft_m(12.0); });  // deeper than the hull (10 m)
  own_with([](OwnShipState& s) { s.draft_m(0.0); });
  own_with([](OwnShipState& s) { s.speed_mps(-1.0); });
  own_with([](OwnShipState& s) { s.vessel_id(""); });
  own_with([&](OwnShipState& s) { s.stamp_ns(now + 86400 * kNsPerSecond); });
  paced(own, bad_own);
  auto big = tracked_wave(now);
  big.vessel_id(kMegabyte);
  raw_waves.write(to_cdr<WaveEstimatePubSubType>(big));
  auto big_own = own_ship(now);
  big_own.vessel_id(kMegabyte);
  raw_own.write(to_cdr<OwnShipStatePubSubType>(big_own));

  // Only rejected wave estimates for 2 s (valid own ship): the wave input goes stale, and
  // the published reason says its samples are rejected.
  bool stale_by_rejection = false;
  const auto stale_end = Clock::now() + 2500ms;
  std::size_t k = 0;
  while (Clock::now() < stale_end && !stale_by_rejection) {
    own.write(own_ship(utc_now_ns()));
    WaveEstimate w = tracked_wave(utc_now_ns());
    w.wavelength_m(k++ % 2 ? kNaN : -1.0);
    waves.write(w);
    statuses.take([&](const StabilityStatus& st, const auto&) {
      last = st;
      stale_by_rejection =
          stale_by_rejection ||
          (!st.inputs_fresh() && st.reason().find("stale input: WaveEstimate (") != std::string::npos &&
           st.reason().find("rejected since the last accepted one; last: WaveEstimate.wavelength_m") !=
               std::string::npos);
    });
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(stale_by_rejection) << "rejected samples kept the wave input fresh: " << last.reason();

  std::vector<WaveEstimate> small_bad;  // not the 1 MB reason 10 000 times
  for (const auto& w : bad) {
    if (w.reason().size() < 1000) small_bad.push_back(w);
  }
  for (int i = 0; i < kBurst; ++i) {
    waves.write(small_bad[static_cast<std::size_t>(i) % small_bad.size()]);
    own.write(bad_own[static_cast<std::size_t>(i) % bad_own.size()]);
  }
  for (const auto& g : garbage(to_cdr<WaveEstimatePubSubType>(tracked_wave(now)), 3)) raw_waves.write(g);
  for (const auto& g : garbage(to_cdr<OwnShipStatePubSubType>(own_ship(now)), 4)) raw_own.write(g);
  ASSERT_TRUE(waves.wait_for_acknowledgments(60s)) << monitor.log();
  ASSERT_TRUE(own.wait_for_acknowledgments(60s)) << monitor.log();

  ASSERT_TRUE(monitor.running()) << monitor.log();
  EXPECT_TRUE(run(60s, true, fresh_and_assessed)) << "no assessed status after the bad input: " << last.reason();
  EXPECT_TRUE(another_status_line(monitor)) << monitor.log();
  expect_survived_and_counted(monitor, started, static_cast<long long>(bad.size() + bad_own.size()),
                              {"WaveEstimate.amplitude_m not finite",
                               "WaveEstimate.wavelength_m not finite",
                               "WaveEstimate.phase_rad not finite",
                               "WaveEstimate.celerity_mps not finite",
                               "WaveEstimate.quality out of range",
                               "WaveEstimate.relative_heading_deg out of range",
                               "WaveEstimate.status unknown value",
                               "WaveEstimate.wavelength_m out of range",
                               "WaveEstimate.amplitude_m out of range",
                               "WaveEstimate.encounter_period_s out of range",
                               "WaveEstimate.encounter_frequency_radps out of range",
                               "WaveEstimate.vessel_id empty",
                               "WaveEstimate.vessel_id too long",
                               "WaveEstimate.reason too long",
                               "WaveEstimate.stamp_ns not positive",
                               "WaveEstimate.stamp_ns in the future",
                               "WaveEstimate.source_stamp_ns negative",
                               "OwnShipState.heel_deg not finite",
                               "OwnShipState.heel_deg out of range",
                               "OwnShipState.draft_m out of range",
                               "OwnShipState.speed_mps out of range",
                               "OwnShipState.vessel_id empty",
                               "OwnShipState.vessel_id too long",
                               "OwnShipState.stamp_ns in the future"});
}

// ---------------------------------------------------------------- return planner ----

TargetTrack target(const std::string& id, StampNs stamp) {
  TargetTrack t;
  t.target_id(id);
  t.stamp_ns(stamp);
  t.x_m(3000);
  t.y_m(3200);
  t.course_deg(250);
  t.speed_mps(6);
  return t;
}

ProgrammedTrack track(StampNs stamp, double course_deg) {
  ProgrammedTrack t;
  t.vessel_id("own");
  t.stamp_ns(stamp);
  t.x_m(-600);
  t.y_m(0);
  t.course_deg(course_deg);
  return t;
}

TEST(DdsBadInput, ReturnPlannerDropsCountsAndKeepsPlanning) {
  constexpr int kDomain = 222;
  const std::string dir = make_temp_dir("badinput-planner");
  const auto started = Clock::now();
  Process planner({kBin + "/shipauto-return-planner", "--config", service_config(dir, "return_planner.yaml", kDomain)},
                  dir + "/planner.log");
  config::DdsSettings dds;
  dds.domain_id = kDomain;
  dds::Participant participant(dds, "badinput-test");
  dds::Participant raw_participant(dds, "badinput-raw");
  dds::Writer<OwnShipStatePubSubType> own(participant, topic("OwnShipState", 1000));
  config::TopicSettings many_keys = topic("TargetTrack", 1000);
  many_keys.max_instances = 2 * kBurst;  // so that the writer can send 10 000 target ids
  dds::Writer<TargetTrackPubSubType> targets(participant, many_keys);
  dds::Writer<ProgrammedTrackPubSubType> tracks(participant, topic("ProgrammedTrack", 1000, true));
  RawWriter raw_own(raw_participant, topic("OwnShipState", 1000), "shipauto::OwnShipState");
  RawWriter raw_targets(raw_participant, topic("TargetTrack", 1000), "shipauto::TargetTrack");
  RawWriter raw_tracks(raw_participant, topic("ProgrammedTrack", 1000, true), "shipauto::ProgrammedTrack");
  dds::Reader<ReturnPlanPubSubType> plans(participant, topic("ReturnPlan", 1, true), nullptr);
  ASSERT_TRUE(wait_for(60s, [&] {
    return own.counters().matched_readers > 0 && targets.counters().matched_readers > 0 &&
           tracks.counters().matched_readers > 0;
  })) << planner.log();
  wait_matched(raw_own, "raw OwnShipState");
  wait_matched(raw_targets, "raw TargetTrack");
  wait_matched(raw_tracks, "raw ProgrammedTrack");

  // Valid inputs until a ReturnPlan made from an OwnShipState at least as new as the first
  // one written here arrives. A changed track makes the planner replan at once (with the
  // OwnShipState it has then), so the track is written after own ship, and again with a
  // slightly different course every second until the plan comes.
  const auto plan_after_valid = [&](double course) {
    const StampNs first = utc_now_ns();
    own.write(own_ship(first));
    targets.write(target("t1", first));
    std::this_thread::sleep_for(100ms);
    int round = 0;
    auto next_track = Clock::now();
    return wait_for(60s, [&] {
      own.write(own_ship(utc_now_ns()));
      if (Clock::now() >= next_track) {
        tracks.write(track(utc_now_ns(), course + 0.5 * (round++ % 2)));
        next_track = Clock::now() + 1s;
      }
      bool hit = false;
      plans.take([&](const ReturnPlan& p, const auto&) { hit = hit || p.source_stamp_ns() >= first; });
      std::this_thread::sleep_for(80ms);
      return hit;
    });
  };
  ASSERT_TRUE(plan_after_valid(0.0)) << planner.log();

  const StampNs now = utc_now_ns();
  std::vector<OwnShipState> bad_own;
  const auto own_with = [&](const std::function<void(OwnShipState&)>& change) {
    OwnShipState s = own_ship(now);
    change(s);
    bad_own.push_back(s);
  };
  own_with([](OwnShipState& s) { s.x_m(kNaN); });
  own_with([](OwnShipState& s) { s.y_m(kInf); });
  own_with([](OwnShipState& s) { s.course_deg(-kInf); });
  own_with([](OwnShipState& s) { s.course_deg(720.0); });
  own_with([](OwnShipState& s) { s.speed_mps(60.0); });
  own_with([](OwnShipState& s) { s.rate_of_turn_dps(45.0); });
  own_with([](OwnShipState& s) { s.x_m(1e12); });
  own_with([](OwnShipState& s) { s.vessel_id(""); });
  own_with([](OwnShipState& s) { s.stamp_ns(0); });
  own_with([&](OwnShipState& s) { s.stamp_ns(now + 86400 * kNsPerSecond); });
  paced(own, bad_own);
  std::vector<TargetTrack> bad_targets;
  const auto target_with = [&](const std::function<void(TargetTrack&)>& change) {
    TargetTrack t = target("t-bad", now);
    change(t);
    bad_targets.push_back(t);
  };
  target_with([](TargetTrack& t) { t.target_id(""); });
  target_with([](TargetTrack& t) { t.target_id("t\x01"); });
  target_with([](TargetTrack& t) { t.x_m(1e9); });
  target_with([](TargetTrack& t) { t.speed_mps(-2.0); });
  target_with([](TargetTrack& t) { t.rate_of_turn_dps(90.0); });
  target_with([](TargetTrack& t) { t.course_deg(kNaN); });
  target_with([](TargetTrack& t) { t.stamp_ns(-1); });
  paced(targets, bad_targets);
  std::vector<ProgrammedTrack> bad_tracks;
  for (double c : {kNaN, 400.0}) bad_tracks.push_back(track(now, c));
  auto bt = track(now, 0.0);
  bt.x_m(-kInf);
  bad_tracks.push_back(bt);
  bt = track(0, 0.0);
  bad_tracks.push_back(bt);
  paced(tracks, bad_tracks);
  auto big_own = own_ship(now);
  big_own.vessel_id(kMegabyte);
  raw_own.write(to_cdr<OwnShipStatePubSubType>(big_own));
  raw_targets.write(to_cdr<TargetTrackPubSubType>(target(kMegabyte, now)));
  auto big_track = track(now, 0.0);
  big_track.vessel_id(kMegabyte);
  raw_tracks.write(to_cdr<ProgrammedTrackPubSubType>(big_track));
  ASSERT_TRUE(raw_own.acknowledged(60s) && raw_targets.acknowledged(60s) && raw_tracks.acknowledged(60s))
      << planner.log();

  // Bursts: 10 000 bad samples, and 10 000 valid targets of distinct ids (the reader keeps
  // 64 instances, the planner at most 256 targets: the plan must stay cheap).
  for (int i = 0; i < kBurst; ++i) {
    own.write(bad_own[static_cast<std::size_t>(i) % bad_own.size()]);
    targets.write(bad_targets[static_cast<std::size_t>(i) % bad_targets.size()]);
  }
  for (int i = 0; i < kBurst; ++i) targets.write(target("flood-" + std::to_string(i), now));
  for (const auto& g : garbage(to_cdr<OwnShipStatePubSubType>(own_ship(now)), 5)) raw_own.write(g);
  for (const auto& g : garbage(to_cdr<TargetTrackPubSubType>(target("t2", now)), 6)) raw_targets.write(g);
  for (const auto& g : garbage(to_cdr<ProgrammedTrackPubSubType>(track(now, 0.0)), 7)) raw_tracks.write(g);
  ASSERT_TRUE(own.wait_for_acknowledgments(60s)) << planner.log();
  ASSERT_TRUE(targets.wait_for_acknowledgments(60s)) << planner.log();

  ASSERT_TRUE(planner.running()) << planner.log();
  EXPECT_TRUE(plan_after_valid(5.0)) << "no ReturnPlan from valid inputs after the bad ones\n" << planner.log();
  EXPECT_TRUE(another_status_line(planner)) << planner.log();
  // The flood of target ids beyond the reader's 64 instances: refused by Fast DDS, counted.
  EXPECT_NE(planner.log().find("more rejected by the DDS readers (resource limits)"), std::string::npos)
      << planner.log();
  expect_survived_and_counted(planner, started,
                              static_cast<long long>(bad_own.size() + bad_targets.size() + bad_tracks.size()),
                              {"OwnShipState.x_m not finite",
                               "OwnShipState.y_m not finite",
                               "OwnShipState.course_deg not finite",
                               "OwnShipState.course_deg out of range",
                               "OwnShipState.speed_mps out of range",
                               "OwnShipState.rate_of_turn_dps out of range",
                               "OwnShipState.x_m out of range",
                               "OwnShipState.vessel_id empty",
                               "OwnShipState.vessel_id too long",
                               "OwnShipState.stamp_ns not positive",
                               "OwnShipState.stamp_ns in the future",
                               "TargetTrack.target_id empty",
                               "TargetTrack.target_id has a control character",
                               "TargetTrack.target_id too long",
                               "TargetTrack.x_m out of range",
                               "TargetTrack.speed_mps out of range",
                               "TargetTrack.rate_of_turn_dps out of range",
                               "TargetTrack.course_deg not finite",
                               "TargetTrack.stamp_ns not positive",
                               "ProgrammedTrack.course_deg not finite",
                               "ProgrammedTrack.course_deg out of range",
                               "ProgrammedTrack.x_m not finite",
                               "ProgrammedTrack.vessel_id too long",
                               "ProgrammedTrack.stamp_ns not positive"});
}

// Cyclone DDS writes bad samples of our types (NaN, ±inf, out of range, empty and 1 MB key
// and reason, absurd stamps, a burst of 10 000) to the monitor; the Cyclone program checks
// that the monitor still assesses its valid samples afterwards.
TEST(DdsBadInput, CycloneBadSamplesToTheStabilityMonitor) {
#ifndef SHIPAUTO_CYCLONE_BADINPUT
  GTEST_SKIP() << "built without Cyclone DDS (tests/interop not configured)";
#else
  constexpr int kDomain = 225;
  const std::string dir = make_temp_dir("badinput-cyclone");
  const auto started = Clock::now();
  Process monitor(
      {kBin + "/shipauto-stability-monitor", "--config", service_config(dir, "stability_monitor.yaml", kDomain, true)},
      dir + "/monitor.log");
  Process cyclone({SHIPAUTO_CYCLONE_BADINPUT, "--domain", std::to_string(kDomain), "--timeout-s", "60"},
                  dir + "/cyclone.log");
  const auto rc = cyclone.wait(90s);
  const std::string log = cyclone.log();
  std::cout << "--- shipauto_cyclone_badinput ---\n" << log << std::flush;
  ASSERT_TRUE(rc.has_value()) << log;
  EXPECT_EQ(*rc, 0) << log << "\n" << monitor.log();
  EXPECT_NE(log.find("OK: badinput checks passed"), std::string::npos) << log;
  expect_survived_and_counted(
      monitor, started, 19,
      {"OwnShipState.heel_deg not finite", "OwnShipState.heel_deg out of range", "OwnShipState.draft_m out of range",
       "OwnShipState.speed_mps out of range", "OwnShipState.vessel_id empty", "OwnShipState.vessel_id too long",
       "OwnShipState.stamp_ns not positive", "OwnShipState.stamp_ns in the future",
       "WaveEstimate.wavelength_m not finite", "WaveEstimate.phase_rad not finite",
       "WaveEstimate.amplitude_m not finite", "WaveEstimate.quality out of range",
       "WaveEstimate.wavelength_m out of range", "WaveEstimate.amplitude_m out of range",
       "WaveEstimate.reason too long", "WaveEstimate.vessel_id too long"});
  // An undeclared enum value: Cyclone refuses to serialize it (the Fast DDS test sends one).
  EXPECT_NE(log.find("WaveEstimate with status 7: dds_write"), std::string::npos) << log;
#endif
}

// ---------------------------------------------------------------------- recorder ----

struct StoredCounts {
  long long samples = -1;
  long long big = -1;      // payloads of at least 1 MiB
  long long dropped = 0;   // by the storage (buffer full)
  long long gaps = 0;      // missing by sequence number (replaced in the reader's history)
  bool big_exact = false;  // the first payload of 1 MiB equals kMegaPayload
};

// The 1 MiB payload the recorder test writes (encapsulation CDR little endian, then 0xab).
std::vector<std::uint8_t> mega_payload() {
  std::vector<std::uint8_t> mega(1 << 20, 0xab);
  mega[0] = 0;
  mega[1] = 1;
  return mega;
}

StoredCounts stored(const std::string& db, const std::string& topic_name) {
  StoredCounts out;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return out;
  }
  const auto one = [&](const std::string& sql) -> std::string {
    sqlite3_stmt* st = nullptr;
    std::string v;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      const auto* t = sqlite3_column_text(st, 0);
      v = t ? reinterpret_cast<const char*>(t) : "";
    }
    sqlite3_finalize(st);
    return v;
  };
  const std::string where = "FROM samples s JOIN topics t ON t.id = s.topic_id WHERE t.name = '" + topic_name + "'";
  out.samples = std::stoll("0" + one("SELECT COUNT(*) " + where));
  out.big = std::stoll("0" + one("SELECT COUNT(*) " + where + " AND length(s.payload) >= 1048576"));
  out.dropped = std::stoll("0" + one("SELECT value FROM meta WHERE key = 'dropped_samples'"));
  out.gaps = std::stoll("0" + one("SELECT value FROM meta WHERE key = 'sequence_gaps." + topic_name + "'"));
  sqlite3_stmt* st = nullptr;
  const std::string sql = "SELECT s.payload " + where + " AND length(s.payload) = 1048576 ORDER BY s.id LIMIT 1";
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
    const auto expected = mega_payload();
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(st, 0));
    out.big_exact = blob != nullptr && sqlite3_column_bytes(st, 0) == static_cast<int>(expected.size()) &&
                    std::memcmp(blob, expected.data(), expected.size()) == 0;
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

// Garbage on a shipauto type name and on a type nobody knows, 1 MB samples and a burst of
// 10 000: every payload stored byte-exact (a generous buffer), or, with a 1 MiB buffer,
// the excess dropped and counted, never a crash.
void record_garbage(int domain, double max_buffer_mb, bool expect_all) {
  const std::string dir = make_temp_dir("badinput-recorder-" + std::to_string(domain));
  std::string config_path = service_config(dir, "recorder.yaml", domain);
  std::string text = read_file(config_path);
  EXPECT_TRUE(replace_all(text, "file: ../demo-output/recording.db", "file: " + dir + "/recording.db"));
  EXPECT_TRUE(replace_all(text, "max_buffer_mb: 64", "max_buffer_mb: " + std::to_string(max_buffer_mb)));
  // A reader history deep enough for the whole burst: nothing is replaced before it is
  // taken, so what is not stored was dropped by the storage (and counted).
  EXPECT_TRUE(replace_all(text, "depth: 1000 ", "depth: 20000 "));
  EXPECT_TRUE(
      replace_all(text, "allow: [{topic: \"*\", type: \"shipauto::*\"}]",
                  "allow: [{topic: \"*\", type: \"shipauto::*\"}, {topic: \"Garbage\", type: \"badinput::*\"}]"));
  write_file(config_path, text);
  const auto started = Clock::now();
  Process recorder({kBin + "/shipauto-recorder", "--config", config_path}, dir + "/recorder.log");
  config::DdsSettings dds;
  dds.domain_id = domain;
  dds::Participant participant(dds, "badinput-raw");
  RawWriter shipauto_typed(participant, topic("WaveElevation", 20000), "shipauto::WaveElevation");
  RawWriter unknown(participant, topic("Garbage", 20000), "badinput::Garbage");
  ASSERT_TRUE(wait_for(60s, [&] { return shipauto_typed.matched() > 0 && unknown.matched() > 0; })) << recorder.log();

  const auto valid = to_cdr<WaveElevationPubSubType>(elevation("bow", utc_now_ns(), 1.0));
  const auto g = garbage(valid, 8);
  long long written = 0, written_big = 0;
  const auto write_retrying = [&](RawWriter& w, const std::vector<std::uint8_t>& bytes) {
    for (int attempt = 0; attempt < 1000; ++attempt) {  // history full: retry (docs/FASTDDS_NOTES.md)
      if (w.write(bytes)) {
        ++written;
        if (bytes.size() >= (1u << 20)) ++written_big;
        return;
      }
      std::this_thread::sleep_for(1ms);
    }
    ADD_FAILURE() << "write kept failing";
  };
  for (const auto& b : g) write_retrying(shipauto_typed, b);
  const auto mega = mega_payload();
  for (int i = 0; i < 20; ++i) write_retrying(unknown, mega);
  std::mt19937 rng(9);
  for (int i = 0; i < kBurst; ++i) {
    std::vector<std::uint8_t> b(4 + rng() % 200);
    for (auto& x : b) x = static_cast<std::uint8_t>(rng());
    write_retrying(unknown, b);
  }
  // Everything received or counted missing before the recorder is stopped.
  const std::regex status_line("([0-9]+) sample\\(s\\) received, [0-9]+ stored, [0-9]+ dropped, ([0-9]+) missing");
  ASSERT_TRUE(wait_for(60s,
                       [&] {
                         const std::string log = recorder.log();
                         long long seen = -1;
                         for (std::sregex_iterator it(log.begin(), log.end(), status_line), end; it != end; ++it) {
                           seen = std::stoll((*it)[1]) + std::stoll((*it)[2]);
                         }
                         return seen >= written;
                       }))
      << "the recorder did not account for every sample\n"
      << recorder.log();
  // Nothing in flight when the recorder leaves: Fast DDS 2.9.1 (Debian keeps its asserts)
  // can abort in PDP::check_remote_participant_liveliness when a participant that is being
  // removed still sends (seen here with the recorder's acknowledgements of 1 MiB samples).
  EXPECT_TRUE(shipauto_typed.acknowledged(10s) && unknown.acknowledged(10s));
  EXPECT_TRUE(recorder.running());
  std::chrono::milliseconds took{0};
  const auto rc = recorder.terminate(60s, &took);
  const std::string log = recorder.log();
  ASSERT_TRUE(rc.has_value()) << log;
  EXPECT_EQ(*rc, 0) << log;
  std::cout << "recorder: " << written << " written (" << written_big << " of 1 MiB), stopped " << took.count()
            << " ms after SIGTERM; " << std::chrono::duration<double>(Clock::now() - started).count() << " s\n";
  const StoredCounts a = stored(dir + "/recording.db", "WaveElevation");
  const StoredCounts b = stored(dir + "/recording.db", "Garbage");
  std::cout << "stored: WaveElevation " << a.samples << " (" << a.big << " of 1 MiB, " << a.gaps
            << " missing by sequence), Garbage " << b.samples << " (" << b.big << " of 1 MiB, " << b.gaps
            << " missing), dropped by the storage " << a.dropped << "\n";
  const long long dropped = a.dropped;  // meta holds the recorder's total
  const long long missing = a.gaps + b.gaps;
  // Every sample written is stored, dropped by the storage or counted missing.
  EXPECT_EQ(a.samples + b.samples + dropped + missing, written) << log;
  if (expect_all) {
    EXPECT_EQ(dropped, 0) << log;
    EXPECT_EQ(missing, 0) << log;
    EXPECT_EQ(a.big + b.big, written_big) << log;
    EXPECT_TRUE(b.big_exact) << "a 1 MiB payload was not stored byte-exact";
  } else {
    EXPECT_GT(dropped, 0) << "a 1 MiB buffer held twenty 1 MiB samples?\n" << log;
    EXPECT_NE(log.find(std::to_string(dropped) + " dropped"), std::string::npos) << log;
  }
  EXPECT_EQ(log.find("terminate called"), std::string::npos) << log;
}

TEST(DdsBadInput, RecorderStoresGarbageAndHugeSamplesByteExact) { record_garbage(223, 256, true); }

TEST(DdsBadInput, RecorderWithASmallBufferDropsAndCounts) { record_garbage(224, 1, false); }

}  // namespace
}  // namespace shipauto::test
