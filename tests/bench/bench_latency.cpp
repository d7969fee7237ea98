// End-to-end latency (issue 8), in ONE run on the same machine:
//   a) raw one-hop Fast DDS ping-pong between two processes (this program re-executed with
//      --pong as the other side), RELIABLE, with samples of the serialized size of
//      WaveElevation and of OwnShipState (the generated types themselves, echoed): with Fast
//      DDS's defaults, with our settings as common/dds builds them (the shipped defaults), and
//      (section "levers") with one tuning lever changed at a time. RTT p50/p99/max and
//      one-hop = RTT/2. The RTT is timed by the ping side with the steady clock; both sides
//      answer from the DataReader listener (as ddsperf does); the "handoff" variant answers
//      from an application thread woken by the listener, which is what our services do.
//   b) Cyclone DDS `ddsperf ping`/`pong` (reliable, KS topic of the same payload sizes),
//      both as child processes on a domain of their own; its per-second RTT statistics
//      (after the first second) are combined: p50/p99 count-weighted means, max the max.
//   c) the pipeline: real shipauto-wave-estimator + shipauto-stability-monitor processes in
//      input-driven mode (estimator.publish_on_sample, monitor.publish_on_input): the time
//      from writing a WaveElevation (stamp_ns = CLOCK_REALTIME) to the StabilityStatus whose
//      source_stamp_ns carries that stamp (steady clock, keyed by stamp); and
//      shipauto-return-planner with planner.replan_on_input: OwnShipState -> ReturnPlan
//      (source_stamp_ns), with one TargetTrack and a ProgrammedTrack. 2 000 samples at
//      10 Hz and 10 000 at 100 Hz each. "minus hops" subtracts the one-hop latency of
//      section a (ours, same run) for every transfer on the measured path, against the
//      goal of 200 us of processing at p99. If the services do not know the keys yet
//      (exit code 2 on the config), the part is reported as "pending keys".
//
//   bench_latency [--quick] [--only raw|levers|cyclone|pipeline] [--round-trips N (10000)]
//       [--repeat R (1)] [--variants a,b,...] [--pipeline-scale F (1; fraction of samples)]
//
// Domains: 226 (ping-pong), 227 (ddsperf), 228 (elevation -> status), 229 (own -> plan).
// Exit code 2 on a setup failure; 0 otherwise (a bench reports, the goals are in the table).

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/config/common_sections.hpp"
#include "common/dds/guarded_type.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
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

namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace shipauto;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using shipauto::test::Process;

constexpr int kPingDomain = 226;
constexpr int kCycloneDomain = 227;
constexpr int kWaveDomain = 228;
constexpr int kPlanDomain = 229;
constexpr int kWarmupRoundTrips = 200;
constexpr int kPacedWarmupRoundTrips = 10;

// Children (pong side, ddsperf, services) are killed when the bench is interrupted: their pids
// are registered here and SIGINT/SIGTERM kill them (kill() is async-signal-safe). Normal exits
// end them through ~Process.
constexpr int kMaxChildren = 16;
std::atomic<pid_t> g_children[kMaxChildren];

std::unique_ptr<Process> spawn(std::vector<std::string> argv, const std::string& log) {
  auto p = std::make_unique<Process>(std::move(argv), log);
  for (auto& slot : g_children) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, p->pid())) break;
  }
  return p;
}
void forget(const Process& p) {
  for (auto& slot : g_children) {
    pid_t pid = p.pid();
    slot.compare_exchange_strong(pid, 0);
  }
}
extern "C" void on_fatal_signal(int sig) {
  for (auto& slot : g_children) {
    const pid_t pid = slot.load();
    if (pid > 0) kill(pid, SIGKILL);
  }
  _exit(128 + sig);
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}
std::int64_t utc_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

struct Stats {
  std::size_t n = 0;
  double p50 = NAN, p99 = NAN, max = NAN;  // microseconds
};
Stats stats_of(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  s.p50 = at(0.50);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

// ---------------------------------------------------------------------------------------
// A keyless, bounded raw type of a fixed serialized size: what WaveElevation / OwnShipState
// would be with bounded strings (`string<N>`), which Fast DDS 2.9 needs for data-sharing.
// The bytes after the 4-byte encapsulation header are opaque; the first 8 carry the stamp.

struct FixedSample {
  std::array<std::uint8_t, 256> bytes{};
  std::int64_t stamp_ns() const {
    std::int64_t v = 0;
    std::memcpy(&v, bytes.data(), sizeof v);
    return v;
  }
  void stamp_ns(std::int64_t v) { std::memcpy(bytes.data(), &v, sizeof v); }
};

class FixedType : public fdds::TopicDataType {
 public:
  using type = FixedSample;
  explicit FixedType(std::uint32_t size) : size_(size) {
    setName(("shipauto_bench::Fixed" + std::to_string(size)).c_str());
    m_typeSize = size + 4;
    m_isGetKeyDefined = false;
    auto_fill_type_information(false);
    auto_fill_type_object(false);
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (payload->max_size < size_ + 4) return false;
    payload->data[0] = 0;
    payload->data[1] = 1;  // CDR little endian
    payload->data[2] = payload->data[3] = 0;
    std::memcpy(payload->data + 4, static_cast<FixedSample*>(data)->bytes.data(), size_);
    payload->length = size_ + 4;
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length < size_ + 4) return false;
    std::memcpy(static_cast<FixedSample*>(data)->bytes.data(), payload->data + 4, size_);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    return [this] { return size_ + 4; };
  }
  void* createData() override { return new FixedSample(); }
  void deleteData(void* data) override { delete static_cast<FixedSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
  bool is_bounded() const override { return true; }

 private:
  std::uint32_t size_;
};

// ---------------------------------------------------------------------------------------
// Variants of the raw hop: one lever changed against "ours" at a time.

struct Variant {
  std::string name;
  std::string what;
  bool fastdds_defaults = false;  // PARTICIPANT/DATAWRITER/DATAREADER_QOS_DEFAULT (+ reliable reader)
  bool udp = true, shm = true;
  bool shm_fastdds_sizes = false;  // SHM segment 0.5 MiB, port queue 512 (Fast DDS's own)
  std::optional<bool> async;       // publish mode forced (unset: what the QoS says)
  int depth = 0;                   // KEEP_LAST depth (0: the topic's)
  bool keep_all = false;
  bool zero_delays = false;  // heartbeat/nack response delays 0
  bool no_intraprocess = false;
  bool handoff = false;              // answer from an application thread (the services' pattern)
  bool fixed_type = false;           // the bounded raw type of the same size
  bool data_sharing = false;         // only with fixed_type (our generated types are unbounded)
  bool zero_blocking = false;        // reliability max_blocking_time 0
  bool no_positive_acks = false;     // disable_positive_acks (both sides)
  std::optional<bool> hb_piggyback;  // forced on/off (unset: what the QoS says)
  double hb_period_ms = 0;           // writer heartbeatPeriod (0: the QoS's)
  bool best_effort = false;          // reference only: the issue asks for RELIABLE
  // The services' output topics (WaveEstimate, StabilityStatus, ReturnPlan) carry a deadline,
  // a liveliness lease and TRANSIENT_LOCAL durability; the inputs measured above do not.
  double deadline_ms = 0;  // both sides (0: none)
  double lease_ms = 0;     // AUTOMATIC liveliness lease, both sides (0: infinite)
  bool transient_local = false;
};

std::vector<Variant> all_variants() {
  std::vector<Variant> v;
  auto add = [&](std::string name, std::string what, auto&& set) {
    Variant x;
    x.name = std::move(name);
    x.what = std::move(what);
    set(x);
    v.push_back(x);
  };
  add("fastdds-defaults", "Fast DDS defaults (SHM+UDP, KEEP_LAST 1, reader made reliable)",
      [](Variant& x) { x.fastdds_defaults = true; });
  add("ours", "common/dds as shipped (participant_qos, writer_qos + apply_writer_settings, reader_qos)",
      [](Variant&) {});
  add("ours-handoff", "ours, answered from an app thread woken by the listener", [](Variant& x) { x.handoff = true; });
  add("shm-only", "ours, UDP off (SHM only)", [](Variant& x) { x.udp = false; });
  add("udp-only", "ours, SHM off (UDP only)", [](Variant& x) { x.shm = false; });
  add("shm-fastdds-sizes", "ours, SHM segment/port queue at Fast DDS's sizes",
      [](Variant& x) { x.shm_fastdds_sizes = true; });
  add("sync", "ours, publish mode SYNCHRONOUS forced", [](Variant& x) { x.async = false; });
  add("async", "ours, publish mode ASYNCHRONOUS", [](Variant& x) { x.async = true; });
  add("depth-1", "ours, KEEP_LAST 1", [](Variant& x) { x.depth = 1; });
  add("keep-all", "ours, KEEP_ALL", [](Variant& x) { x.keep_all = true; });
  add("zero-delays", "ours, heartbeat/nack response delays 0", [](Variant& x) { x.zero_delays = true; });
  add("no-positive-acks", "ours, disable_positive_acks", [](Variant& x) { x.no_positive_acks = true; });
  add("hb-piggyback", "ours, HEARTBEAT piggybacked on DATA, period 3 s (forced; Fast DDS's and our default)",
      [](Variant& x) {
        x.hb_piggyback = true;
        x.hb_period_ms = 3000;
      });
  add("no-hb-piggyback-3s", "ours, no piggybacked HEARTBEAT, period 3 s (dds.heartbeat_piggyback: false)",
      [](Variant& x) {
        x.hb_piggyback = false;
        x.hb_period_ms = 3000;
      });
  add("no-hb-piggyback-100", "ours, no piggybacked HEARTBEAT, period 100 ms (+ dds.heartbeat_period_ms: 100)",
      [](Variant& x) {
        x.hb_piggyback = false;
        x.hb_period_ms = 100;
      });
  add("best-effort", "ours, BEST_EFFORT (reference only: not reliable)", [](Variant& x) { x.best_effort = true; });
  add("no-intraprocess", "ours, library intraprocess delivery off", [](Variant& x) { x.no_intraprocess = true; });
  add("max-blocking-0", "ours, reliability max_blocking_time 0", [](Variant& x) { x.zero_blocking = true; });
  add("deadline", "ours, deadline 1000 ms (as WaveEstimate)", [](Variant& x) { x.deadline_ms = 1000; });
  add("lease", "ours, liveliness lease 2000 ms (as WaveEstimate)", [](Variant& x) { x.lease_ms = 2000; });
  add("transient-local", "ours, TRANSIENT_LOCAL (as WaveEstimate)", [](Variant& x) { x.transient_local = true; });
  add("output-topic", "ours, deadline 1000 ms + lease 2000 ms + TRANSIENT_LOCAL (a service output)", [](Variant& x) {
    x.deadline_ms = 1000;
    x.lease_ms = 2000;
    x.transient_local = true;
  });
  add("bounded", "ours, bounded raw type of the same size, data-sharing off", [](Variant& x) { x.fixed_type = true; });
  add("bounded-datasharing", "ours, bounded raw type, data-sharing AUTO (on)", [](Variant& x) {
    x.fixed_type = true;
    x.data_sharing = true;
  });
  return v;
}

std::optional<Variant> find_variant(const std::string& name) {
  for (const auto& v : all_variants()) {
    if (v.name == name) return v;
  }
  return std::nullopt;
}

// The two sample kinds of the ping-pong: the serialized size of WaveElevation / OwnShipState.
struct Kind {
  const char* label;
  const char* tag;
  config::TopicSettings topic;  // the services' settings of that topic (config/*.yaml)
};
std::vector<Kind> kinds() {
  config::TopicSettings wave;
  wave.reliability = config::Reliability::kReliable;
  wave.depth = 20;
  config::TopicSettings own;
  own.reliability = config::Reliability::kReliable;
  own.depth = 5;
  return {{"WaveElevation", "W", wave}, {"OwnShipState", "O", own}};
}

shipauto::WaveElevation wave_sample() {
  shipauto::WaveElevation s;
  s.sensor_id("bow");
  s.vessel_id("own");
  s.elevation_m(1.25);
  s.sensor_x_m(40);
  return s;
}
shipauto::OwnShipState own_sample() {
  shipauto::OwnShipState s;
  s.vessel_id("own");
  s.speed_mps(7.5);
  s.course_deg(30);
  s.heading_deg(30);
  s.draft_m(4);
  s.heel_deg(15);
  return s;
}

// Serialized size (CDR, without the 4-byte encapsulation header) of a generated sample.
template <typename PubSub>
std::uint32_t cdr_size(typename PubSub::type sample) {
  PubSub t;
  return t.getSerializedSizeProvider(&sample)() - 4;
}

fdds::DomainParticipantQos variant_participant_qos(const Variant& v, const std::string& name) {
  if (v.fastdds_defaults) {
    fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
    qos.name(name);
    return qos;
  }
  config::DdsSettings s;
  s.domain_id = kPingDomain;
  s.udp = v.udp;
  s.shm = v.shm;
  if (v.shm_fastdds_sizes) {
    s.shm_segment_mb = 0.5;
    s.shm_port_queue_capacity = 512;
  }
  return shipauto::dds::participant_qos(s, name);
}

template <typename Qos>
void apply_common(const Variant& v, Qos& qos) {
  if (v.depth > 0) {
    qos.history().depth = v.depth;
    qos.resource_limits().max_samples_per_instance = v.depth;
    qos.resource_limits().max_samples = qos.resource_limits().max_instances * v.depth;
    qos.resource_limits().allocated_samples = std::min(qos.resource_limits().max_samples, 100);
  }
  if (v.keep_all) qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  if (v.zero_blocking) qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 0);
  if (v.fixed_type) {
    if (v.data_sharing) {
      qos.data_sharing().automatic();
    } else {
      qos.data_sharing().off();
    }
  }
}

// The kind's topic settings with the variant's deadline, lease and durability.
config::TopicSettings variant_topic(const Variant& v, const Kind& k) {
  config::TopicSettings t = k.topic;
  if (v.deadline_ms > 0) t.deadline_ms = v.deadline_ms;
  if (v.lease_ms > 0) t.liveliness_lease_ms = v.lease_ms;
  if (v.transient_local) t.durability = config::Durability::kTransientLocal;
  return t;
}

fdds::DataWriterQos variant_writer_qos(const Variant& v, const Kind& k) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  if (!v.fastdds_defaults) {
    qos = shipauto::dds::writer_qos(variant_topic(v, k));
    shipauto::dds::apply_writer_settings(config::DdsSettings{}, qos);  // as dds::Writer does
  }
  qos.reliability().kind = v.best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  if (v.fastdds_defaults) return qos;
  apply_common(v, qos);
  if (v.hb_piggyback) qos.reliable_writer_qos().disable_heartbeat_piggyback = !*v.hb_piggyback;
  if (v.hb_period_ms > 0) {
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(v.hb_period_ms * 1e-3);
  }
  if (v.async) {
    qos.publish_mode().kind = *v.async ? fdds::ASYNCHRONOUS_PUBLISH_MODE : fdds::SYNCHRONOUS_PUBLISH_MODE;
  }
  if (v.zero_delays) {
    qos.reliable_writer_qos().times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
    qos.reliable_writer_qos().times.nackSupressionDuration = eprosima::fastrtps::Duration_t(0, 0);
  }
  if (v.no_positive_acks) {
    qos.reliable_writer_qos().disable_positive_acks.enabled = true;
    qos.reliable_writer_qos().disable_positive_acks.duration = eprosima::fastrtps::Duration_t(1, 0);
  }
  return qos;
}

fdds::DataReaderQos variant_reader_qos(const Variant& v, const Kind& k) {
  fdds::DataReaderQos qos =
      v.fastdds_defaults ? fdds::DATAREADER_QOS_DEFAULT : shipauto::dds::reader_qos(variant_topic(v, k));
  qos.reliability().kind = v.best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
  if (v.fastdds_defaults) return qos;
  apply_common(v, qos);
  if (v.zero_delays) {
    qos.reliable_reader_qos().times.heartbeatResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
    qos.reliable_reader_qos().times.initialAcknackDelay = eprosima::fastrtps::Duration_t(0, 0);
  }
  if (v.no_positive_acks) qos.reliable_reader_qos().disable_positive_ACKs.enabled = true;
  return qos;
}

void set_intraprocess(bool on) {
  eprosima::fastrtps::LibrarySettingsAttributes att;
  att.intraprocess_delivery = on ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(att);
}

// One direction pair of the ping-pong for one sample kind: a writer on `out`, a reader on
// `in`. The role's `on_sample` runs for every valid sample, in the listener or (handoff) on
// an application thread woken by it.
class Endpoint : public fdds::DataReaderListener {
 public:
  using OnSample = std::function<void(Endpoint&, void* sample)>;

  Endpoint(fdds::DomainParticipant* p, fdds::Publisher* pub, fdds::Subscriber* sub, fdds::TypeSupport type,
           const std::string& out, const std::string& in, const fdds::DataWriterQos& wq, const fdds::DataReaderQos& rq,
           bool handoff, OnSample on_sample)
      : participant_(p), pub_(pub), sub_(sub), type_(type), handoff_(handoff), on_sample_(std::move(on_sample)) {
    if (p->find_type(type.get_type_name()).empty()) type_.register_type(p);
    auto topic = [&](const std::string& name) {
      fdds::TopicDescription* d = p->lookup_topicdescription(name);
      return d != nullptr ? static_cast<fdds::Topic*>(d)
                          : p->create_topic(name, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    };
    out_topic_ = topic(out);
    in_topic_ = topic(in);
    sample_ = type_->createData();
    writer_ = pub->create_datawriter(out_topic_, wq, nullptr, fdds::StatusMask::none());
    reader_ = sub->create_datareader(in_topic_, rq, this, fdds::StatusMask::data_available());
    if (writer_ == nullptr || reader_ == nullptr)
      throw std::runtime_error("cannot create the ping-pong endpoints on " + out);
    if (handoff_) worker_ = std::thread([this] { work(); });
  }
  ~Endpoint() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
    pub_->delete_datawriter(writer_);
    type_->deleteData(sample_);
  }

  bool matched() const {
    fdds::PublicationMatchedStatus ps;
    fdds::SubscriptionMatchedStatus ss;
    writer_->get_publication_matched_status(ps);
    reader_->get_subscription_matched_status(ss);
    return ps.current_count > 0 && ss.current_count > 0;
  }
  bool write(void* sample) { return writer_->write(sample) == ReturnCode_t::RETCODE_OK; }
  // Whether the writer uses data-sharing with a matched reader: it then has a segment in /dev/shm.
  fdds::DataWriter* writer() const { return writer_; }

  void on_data_available(fdds::DataReader*) override {
    if (!handoff_) return drain();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = true;
    }
    cv_.notify_one();
  }

 private:
  void drain() {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(*this, sample_);
    }
  }
  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      cv_.wait_for(lock, 100ms, [this] { return pending_ || stop_; });
      if (stop_) break;
      pending_ = false;
      lock.unlock();
      drain();
      lock.lock();
    }
  }

  fdds::DomainParticipant* participant_;
  fdds::Publisher* pub_;
  fdds::Subscriber* sub_;
  fdds::TypeSupport type_;
  fdds::Topic* out_topic_ = nullptr;
  fdds::Topic* in_topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  void* sample_ = nullptr;
  bool handoff_;
  OnSample on_sample_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false, stop_ = false;
  std::thread worker_;
};

fdds::TypeSupport type_for(const Variant& v, const Kind& k) {
  const bool wave = std::string(k.tag) == "W";
  if (v.fixed_type) {
    return fdds::TypeSupport(new FixedType(wave ? cdr_size<shipauto::WaveElevationPubSubType>(wave_sample())
                                                : cdr_size<shipauto::OwnShipStatePubSubType>(own_sample())));
  }
  if (v.fastdds_defaults) {
    return wave ? fdds::TypeSupport(new shipauto::WaveElevationPubSubType())
                : fdds::TypeSupport(new shipauto::OwnShipStatePubSubType());
  }
  return wave ? fdds::TypeSupport(new shipauto::dds::GuardedType<shipauto::WaveElevationPubSubType>())
              : fdds::TypeSupport(new shipauto::dds::GuardedType<shipauto::OwnShipStatePubSubType>());
}

// The stamp field of whichever sample type the endpoint carries.
std::int64_t get_stamp(const Variant& v, const Kind& k, void* s) {
  if (v.fixed_type) return static_cast<FixedSample*>(s)->stamp_ns();
  return std::string(k.tag) == "W" ? static_cast<shipauto::WaveElevation*>(s)->stamp_ns()
                                   : static_cast<shipauto::OwnShipState*>(s)->stamp_ns();
}

struct PingParticipant {
  fdds::DomainParticipant* p = nullptr;
  fdds::Publisher* pub = nullptr;
  fdds::Subscriber* sub = nullptr;
  PingParticipant(const Variant& v, const std::string& name) {
    set_intraprocess(!v.no_intraprocess);
    p = fdds::DomainParticipantFactory::get_instance()->create_participant(kPingDomain,
                                                                           variant_participant_qos(v, name));
    if (p == nullptr) throw std::runtime_error("cannot create the participant");
    pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  }
  ~PingParticipant() {
    p->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    set_intraprocess(true);
  }
};

// ---- pong side (child process): echoes every sample of both kinds until SIGTERM (or 300 s).
int pong_main(const std::string& variant_name) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGALRM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before Fast DDS starts its threads
  alarm(300);                                 // never outlive a stuck parent
  prctl(PR_SET_PDEATHSIG, SIGTERM);           // nor a dead one
  spdlog::set_level(spdlog::level::warn);
  const auto v = find_variant(variant_name);
  if (!v) return 2;
  PingParticipant part(*v, "bench-latency-pong");
  std::vector<std::unique_ptr<Endpoint>> endpoints;
  for (const auto& k : kinds()) {
    endpoints.push_back(std::make_unique<Endpoint>(part.p, part.pub, part.sub, type_for(*v, k),
                                                   std::string("LatPong") + k.tag, std::string("LatPing") + k.tag,
                                                   variant_writer_qos(*v, k), variant_reader_qos(*v, k), v->handoff,
                                                   [](Endpoint& e, void* sample) { e.write(sample); }));
  }
  std::printf("ready\n");
  std::fflush(stdout);
  int sig = 0;
  sigwait(&set, &sig);
  endpoints.clear();
  return 0;
}

// ---- ping side.
struct HopResult {
  std::string variant, kind;
  std::uint32_t bytes = 0;
  Stats rtt;
  int resends = 0;
  bool data_sharing_seen = false;
  double paced_hz = 0;  // 0: back to back
  std::string error;
};

int count_datasharing_segments() {
  int n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    if (e.path().filename().string().find("datasharing") != std::string::npos) ++n;
  }
  return n;
}

class PingRun {
 public:
  // paced_hz > 0: one ping per period (as the pipeline's inputs come) instead of the next
  // ping on each pong; a hop then includes waking an idle process, as in the pipeline.
  PingRun(const Variant& v, const Kind& k, PingParticipant& part, int round_trips, double paced_hz = 0)
      : v_(v),
        k_(k),
        total_(round_trips + (paced_hz > 0 ? kPacedWarmupRoundTrips : kWarmupRoundTrips)),
        warmup_(paced_hz > 0 ? kPacedWarmupRoundTrips : kWarmupRoundTrips),
        paced_hz_(paced_hz) {
    rtts_.reserve(static_cast<std::size_t>(total_));
    type_ = type_for(v, k);
    endpoint_ =
        std::make_unique<Endpoint>(part.p, part.pub, part.sub, type_, std::string("LatPing") + k.tag,
                                   std::string("LatPong") + k.tag, variant_writer_qos(v, k), variant_reader_qos(v, k),
                                   v.handoff, [this](Endpoint& e, void* sample) { on_reply(e, sample); });
    if (v.fixed_type) {
      fixed_ = std::make_unique<FixedSample>();
    } else if (std::string(k.tag) == "W") {
      wave_ = std::make_unique<shipauto::WaveElevation>(wave_sample());
    } else {
      own_ = std::make_unique<shipauto::OwnShipState>(own_sample());
    }
  }

  HopResult run() {
    HopResult r;
    r.variant = v_.name;
    r.kind = k_.label;
    r.bytes = std::string(k_.tag) == "W" ? cdr_size<shipauto::WaveElevationPubSubType>(wave_sample())
                                         : cdr_size<shipauto::OwnShipStatePubSubType>(own_sample());
    const auto t0 = Clock::now();
    while (!endpoint_->matched() && seconds_since(t0) < 20) std::this_thread::sleep_for(10ms);
    if (!endpoint_->matched()) {
      r.error = "no match within 20 s";
      return r;
    }
    std::this_thread::sleep_for(300ms);  // "matched" here is not yet "matched" on the pong side
    const int ds_before = count_datasharing_segments();
    if (paced_hz_ > 0) {
      const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / paced_hz_));
      auto next = Clock::now();
      for (int i = 0; i < total_; ++i) {
        next += period;
        std::this_thread::sleep_until(next);
        std::unique_lock<std::mutex> lock(mutex_);
        const std::size_t before = rtts_.size();
        send_locked();
        if (!done_.wait_for(lock, 500ms, [&] { return rtts_.size() != before; }) && ++r.resends > 20) {
          r.error = "stalled (" + std::to_string(rtts_.size()) + " round trips)";
          break;
        }
      }
    } else {
      std::lock_guard<std::mutex> lock(mutex_);
      send_locked();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    const auto start = Clock::now();
    while (paced_hz_ <= 0 && static_cast<int>(rtts_.size()) < total_) {
      const std::size_t before = rtts_.size();
      done_.wait_for(lock, 500ms, [&] { return static_cast<int>(rtts_.size()) >= total_ || rtts_.size() != before; });
      if (rtts_.size() == before && static_cast<int>(rtts_.size()) < total_) {
        ++r.resends;  // a lost ping (or pong): send a new one
        send_locked();
      }
      if (std::chrono::duration<double>(Clock::now() - start).count() > 120 || r.resends > 20) {
        r.error = "stalled (" + std::to_string(rtts_.size()) + " round trips)";
        break;
      }
    }
    r.data_sharing_seen = count_datasharing_segments() > ds_before || (v_.data_sharing && ds_before > 0);
    std::vector<double> measured(rtts_.begin() + std::min<std::ptrdiff_t>(warmup_, rtts_.size()), rtts_.end());
    r.rtt = stats_of(std::move(measured));
    stopped_ = true;
    return r;
  }

 private:
  void send_locked() {
    outstanding_ = steady_ns();
    void* s = nullptr;
    if (fixed_) {
      fixed_->stamp_ns(outstanding_);
      s = fixed_.get();
    } else if (wave_) {
      wave_->stamp_ns(outstanding_);
      s = wave_.get();
    } else {
      own_->stamp_ns(outstanding_);
      s = own_.get();
    }
    endpoint_->write(s);
  }
  void on_reply(Endpoint&, void* sample) {
    const std::int64_t now = steady_ns();
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_ || get_stamp(v_, k_, sample) != outstanding_) return;  // a late answer to a resent ping
    rtts_.push_back(static_cast<double>(now - outstanding_) * 1e-3);
    if (paced_hz_ <= 0 && static_cast<int>(rtts_.size()) < total_) send_locked();
    done_.notify_one();
  }

  Variant v_;
  Kind k_;
  int total_;
  int warmup_;
  double paced_hz_;
  fdds::TypeSupport type_;
  std::unique_ptr<Endpoint> endpoint_;
  std::unique_ptr<FixedSample> fixed_;
  std::unique_ptr<shipauto::WaveElevation> wave_;
  std::unique_ptr<shipauto::OwnShipState> own_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::vector<double> rtts_;
  std::int64_t outstanding_ = 0;
  bool stopped_ = false;

 public:
  ~PingRun() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
    }
    endpoint_.reset();
  }
};

struct Options {
  bool quick = false;
  std::string only;
  int round_trips = 10000;
  int repeat = 1;
  std::vector<std::string> variants;
  double pipeline_scale = 1.0;
  std::string self;
  std::string dir;
};

// Each sample kind back to back, or (paces non-empty) at each (rate, round trips) of paces.
std::vector<HopResult> measure_variant(const Options& o, const Variant& v,
                                       const std::vector<std::pair<double, int>>& paces = {}) {
  std::vector<HopResult> out;
  const std::string log = o.dir + "/pong-" + v.name + ".log";
  auto pong_process = spawn({o.self, "--pong", v.name}, log);
  Process& pong = *pong_process;
  try {
    PingParticipant part(v, "bench-latency-ping");
    for (const auto& k : kinds()) {
      if (paces.empty()) {
        PingRun run(v, k, part, o.round_trips);
        out.push_back(run.run());
      }
      for (const auto& [hz, n] : paces) {
        PingRun run(v, k, part, n, hz);
        HopResult r = run.run();
        r.paced_hz = hz;
        out.push_back(r);
      }
    }
  } catch (const std::exception& e) {
    HopResult r;
    r.variant = v.name;
    r.error = e.what();
    out.push_back(r);
  }
  if (!pong.terminate(5s)) pong.kill_hard();
  forget(pong);
  return out;
}

void print_hops(const std::vector<HopResult>& results) {
  std::printf("  %-20s %-14s %5s %9s %9s %9s %10s %10s %s\n", "variant", "sample", "bytes", "RTT p50", "RTT p99",
              "RTT max", "hop p50", "hop p99", "notes");
  for (const auto& r : results) {
    if (!r.error.empty()) {
      std::printf("  %-20s %-14s  FAILED: %s\n", r.variant.c_str(), r.kind.c_str(), r.error.c_str());
      continue;
    }
    std::string notes;
    if (r.resends > 0) notes += std::to_string(r.resends) + " resent ";
    if (r.data_sharing_seen) notes += "data-sharing segment seen";
    if (r.paced_hz > 0) notes += fmt::format("paced {:g} Hz, {} round trips ", r.paced_hz, r.rtt.n);
    std::printf("  %-20s %-14s %5u %7.1f us %7.1f us %7.0f us %8.1f us %8.1f us %s\n", r.variant.c_str(),
                r.kind.c_str(), r.bytes, r.rtt.p50, r.rtt.p99, r.rtt.max, r.rtt.p50 / 2, r.rtt.p99 / 2, notes.c_str());
  }
  std::fflush(stdout);
}

// ---------------------------------------------------------------------------------------
// b) Cyclone ddsperf.

struct CycloneResult {
  std::uint32_t size = 0;
  double rate_hz = 0;  // 0: back to back
  Stats rtt;
  std::string error;
};

// rate_hz > 0: "ping R Hz" (one ping per period) instead of a ping per pong.
CycloneResult run_ddsperf(const Options& o, std::uint32_t size, int seconds, double rate_hz = 0) {
  CycloneResult r;
  r.size = size;
  r.rate_hz = rate_hz;
  const std::string ddsperf = "/usr/bin/ddsperf";
  if (access(ddsperf.c_str(), X_OK) != 0) {
    r.error = "/usr/bin/ddsperf missing (apt-get install cyclonedds-tools)";
    return r;
  }
  const std::string dom = std::to_string(kCycloneDomain);
  const std::string pong_log = o.dir + "/ddsperf-pong.log",
                    ping_log = o.dir + "/ddsperf-ping-" + std::to_string(size) + ".log";
  auto pong_process = spawn({ddsperf, "-i", dom, "-D", std::to_string(seconds + 10), "pong"}, pong_log);
  Process& pong = *pong_process;
  std::this_thread::sleep_for(300ms);
  std::vector<std::string> ping_args{ddsperf, "-i", dom, "-D", std::to_string(seconds), "ping"};
  if (rate_hz > 0) ping_args.push_back(fmt::format("{:g}Hz", rate_hz));
  ping_args.push_back("size");
  ping_args.push_back(std::to_string(size));
  auto ping_process = spawn(ping_args, ping_log);
  Process& ping = *ping_process;
  if (!ping.wait(std::chrono::seconds(seconds + 15))) {
    ping.kill_hard();
    r.error = "ddsperf ping did not finish";
  }
  if (!pong.terminate(3s)) pong.kill_hard();
  forget(pong);
  forget(ping);
  // "[pid] 2.005  host:pid size 48 mean 21.8us min 10.9us 50% 12.1us 90% 17.1us 99% 63.7us max 4118.6us cnt 22901"
  const std::regex line(
      R"(^\[\d+\]\s+([0-9.]+)\s+\S+\s+size\s+(\d+)\s+mean\s+([0-9.]+)us\s+min\s+([0-9.]+)us\s+50%\s+([0-9.]+)us\s+90%\s+([0-9.]+)us\s+99%\s+([0-9.]+)us\s+max\s+([0-9.]+)us\s+cnt\s+(\d+))");
  std::istringstream in(test::read_file(ping_log));
  std::string text;
  double w = 0, p50 = 0, p99 = 0, mx = 0;
  std::size_t n = 0;
  int seen = 0;
  while (std::getline(in, text)) {
    std::smatch m;
    if (!std::regex_search(text, m, line)) continue;
    if (++seen == 1) continue;  // the first second: matching and warm-up
    const double cnt = std::stod(m[9]);
    w += cnt;
    p50 += cnt * std::stod(m[5]);
    p99 += cnt * std::stod(m[7]);
    mx = std::max(mx, std::stod(m[8]));
    n += static_cast<std::size_t>(cnt);
  }
  if (w > 0) {
    r.rtt.n = n;
    r.rtt.p50 = p50 / w;
    r.rtt.p99 = p99 / w;
    r.rtt.max = mx;
  } else if (r.error.empty()) {
    r.error = "no statistics in " + ping_log;
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// c) the pipeline.

struct PipelineResult {
  std::string path;  // "WaveElevation -> StabilityStatus"
  double rate_hz = 0;
  int written = 0;
  Stats latency;
  int transfers = 0;   // DDS transfers on the measured path (bench -> ... -> bench)
  int brief_hops = 0;  // the issue's count (service-to-service hops)
  std::string note;    // "pending keys", failures
};

std::string service_config(const std::string& file, int domain, const std::string& section,
                           const std::string& extra_key, const std::string& dir) {
  std::string text = test::read_file(SHIPAUTO_SOURCE_DIR "/config/" + file);
  if (!test::replace_all(text, "domain_id: 42", "domain_id: " + std::to_string(domain))) {
    throw std::runtime_error("config/" + file + " has no 'domain_id: 42'");
  }
  if (!test::replace_all(text, "\n" + section + ":\n", "\n" + section + ":\n  " + extra_key + "\n")) {
    throw std::runtime_error("config/" + file + " has no '" + section + ":' section");
  }
  const std::string path = dir + "/" + file;
  test::write_file(path, text);
  return path;
}

// Starts a service; nullopt-like (note set) if it refuses its config (exit code 2: the
// input-driven key is not known yet).
std::unique_ptr<Process> start_service(const std::string& binary, const std::string& config, const std::string& log,
                                       const std::string& key, std::string& note) {
  auto p = spawn({binary, "--config", config}, log);
  std::this_thread::sleep_for(1500ms);
  if (!p->running()) {
    const auto rc = p->wait(0ms);
    const std::string text = p->log();
    if (rc && *rc == 2 && text.find(key) != std::string::npos) {
      note = "pending keys (" + key + " not known to " + std::filesystem::path(binary).filename().string() + ")";
    } else {
      note = std::filesystem::path(binary).filename().string() + " exited with " + std::to_string(rc.value_or(-1)) +
             ": " + text.substr(0, 300);
    }
    forget(*p);
    return nullptr;
  }
  return p;
}

// Arrival times (steady ns) keyed by the source stamp; the first arrival counts.
class Arrivals {
 public:
  void write(std::int64_t stamp, std::int64_t t) {
    std::lock_guard<std::mutex> lock(mutex_);
    sent_[stamp] = t;
  }
  void arrive(std::int64_t stamp) {
    const std::int64_t t = steady_ns();
    std::lock_guard<std::mutex> lock(mutex_);
    arrived_.emplace(stamp, t);
  }
  std::vector<double> latencies_us() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<double> v;
    for (const auto& [stamp, t] : sent_) {
      auto it = arrived_.find(stamp);
      if (it != arrived_.end()) v.push_back(static_cast<double>(it->second - t) * 1e-3);
    }
    return v;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    sent_.clear();
    arrived_.clear();
  }

 private:
  std::mutex mutex_;
  std::map<std::int64_t, std::int64_t> sent_, arrived_;
};

config::TopicSettings topic(const std::string& name, bool transient_local, int depth) {
  config::TopicSettings t;
  t.name = name;
  t.reliability = config::Reliability::kReliable;
  t.durability = transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  t.depth = depth;
  return t;
}

config::DdsSettings bench_dds(int domain) {
  config::DdsSettings s;
  s.domain_id = domain;
  return s;
}

// The demo's wave (config/simulator.yaml) on a ship at rest with heading 0: in the hull
// frame zeta = A sin(omega t + k cos(q) xi + k sin(q) eta), q = 60 deg (wave_field.hpp).
struct Sensor {
  const char* id;
  double x_m, y_m;
};
constexpr Sensor kSensors[] = {{"bow", 40, 0}, {"forward", 30, 0}, {"aft-port", -40, -6}, {"aft-starboard", -40, 6}};
double elevation(const Sensor& s, double t_s) {
  const double k = 2 * M_PI / 150.0, omega = std::sqrt(9.81 * k), q = 60.0 * M_PI / 180.0;
  return 3.0 * std::sin(omega * t_s + k * std::cos(q) * s.x_m + k * std::sin(q) * s.y_m);
}

shipauto::OwnShipState own_at(std::int64_t stamp) {
  shipauto::OwnShipState s;
  s.vessel_id("own");
  s.stamp_ns(stamp);
  s.x_m(0);
  s.y_m(0);
  s.course_deg(30);
  s.heading_deg(30);
  s.speed_mps(7.5);
  s.heel_deg(15);
  s.draft_m(4);
  return s;
}

// The services' own share (runtime::ProcessingTime, their stop lines), over a whole section.
std::vector<std::string> g_processing_lines;
void keep_processing_lines(const std::string& service, const Process& p) {
  std::istringstream in(p.log());
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("input-driven ");
    if (at != std::string::npos && line.find("received ->") != std::string::npos) {
      g_processing_lines.push_back(service + ": " + line.substr(at));
    }
  }
}

// A measured path: its name, the DDS transfers it crosses (bench -> ... -> bench) and the
// issue's count of service-to-service hops, and what a sample without an output is called.
struct PathSpec {
  const char* path;
  int transfers;
  int brief_hops;
  const char* missing;  // "a status"
};
constexpr PathSpec kWavePath{"WaveElevation -> StabilityStatus", 3, 2, "a status"};
constexpr PathSpec kEstimateStage{"  of which WaveElevation -> WaveEstimate", 2, 1, "an estimate"};
constexpr PathSpec kPlanPath{"OwnShipState -> ReturnPlan", 2, 1, "a plan"};

PipelineResult result_of(const PathSpec& spec, double rate_hz, int written, const std::vector<double>& latencies_us) {
  PipelineResult r;
  r.path = spec.path;
  r.rate_hz = rate_hz;
  r.written = written;
  r.transfers = spec.transfers;
  r.brief_hops = spec.brief_hops;
  r.latency = stats_of(latencies_us);
  if (static_cast<int>(r.latency.n) < written) {
    r.note = std::to_string(written - static_cast<int>(r.latency.n)) + " without " + spec.missing;
  }
  return r;
}

// Every run of `spec` as failed with `note` (the services did not start, match or warm up).
std::vector<PipelineResult> failed_runs(const PathSpec& spec, const std::vector<std::pair<double, int>>& runs,
                                        const std::string& note) {
  std::vector<PipelineResult> out;
  for (const auto& [rate, n] : runs) {
    PipelineResult r = result_of(spec, rate, n, {});
    r.note = note;
    out.push_back(r);
  }
  return out;
}

// n inputs, one per period of rate_hz: write(i, stamp) with a UTC stamp strictly after
// `last_stamp` (updated); then 1 s for the last outputs to arrive.
void paced_inputs(double rate_hz, int n, std::int64_t& last_stamp,
                  const std::function<void(int i, std::int64_t stamp)>& write) {
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = Clock::now();
  for (int i = 0; i < n; ++i) {
    next += period;
    std::this_thread::sleep_until(next);
    std::int64_t stamp = utc_ns();
    if (stamp <= last_stamp) stamp = last_stamp + 1;
    last_stamp = stamp;
    write(i, stamp);
  }
  std::this_thread::sleep_for(1s);
}

std::vector<PipelineResult> run_wave_pipeline(const Options& o, const std::vector<std::pair<double, int>>& runs) {
  std::vector<PipelineResult> out;
  auto fail = [&](const std::string& note) { return failed_runs(kWavePath, runs, note); };
  std::string note;
  std::unique_ptr<Process> estimator, monitor;
  try {
    const std::string est_cfg =
        service_config("wave_estimator.yaml", kWaveDomain, "estimator", "publish_on_sample: true", o.dir);
    const std::string mon_cfg =
        service_config("stability_monitor.yaml", kWaveDomain, "monitor", "publish_on_input: true", o.dir);
    estimator = start_service(SHIPAUTO_BINARY_DIR "/bin/shipauto-wave-estimator", est_cfg, o.dir + "/estimator.log",
                              "publish_on_sample", note);
    if (!estimator) return fail(note);
    monitor = start_service(SHIPAUTO_BINARY_DIR "/bin/shipauto-stability-monitor", mon_cfg, o.dir + "/monitor.log",
                            "publish_on_input", note);
    if (!monitor) return fail(note);
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  shipauto::dds::Participant participant(bench_dds(kWaveDomain), "bench-latency-wave");
  shipauto::dds::Writer<shipauto::WaveElevationPubSubType> elevation_writer(participant,
                                                                            topic("WaveElevation", false, 20));
  // The monitor requests a 500 ms deadline on OwnShipState: offer it (written at 10 Hz).
  config::TopicSettings own_topic = topic("OwnShipState", false, 5);
  own_topic.deadline_ms = 500;
  shipauto::dds::Writer<shipauto::OwnShipStatePubSubType> own_writer(participant, own_topic);
  Arrivals arrivals, estimate_arrivals;  // StabilityStatus and, the first stage, WaveEstimate
  std::atomic<int> tracking{0};
  std::unique_ptr<shipauto::dds::Reader<shipauto::StabilityStatusPubSubType>> status_reader;
  std::unique_ptr<shipauto::dds::Reader<shipauto::WaveEstimatePubSubType>> estimate_reader;
  std::atomic<bool> readers_ready{false};
  // Taken in the listener (the wake callback runs on Fast DDS's thread): no hand-off delay.
  status_reader = std::make_unique<shipauto::dds::Reader<shipauto::StabilityStatusPubSubType>>(
      participant, topic("StabilityStatus", false, 100), [&] {
        if (!readers_ready) return;
        status_reader->take(
            [&](const shipauto::StabilityStatus& s, const auto&) { arrivals.arrive(s.source_stamp_ns()); });
      });
  estimate_reader = std::make_unique<shipauto::dds::Reader<shipauto::WaveEstimatePubSubType>>(
      participant, topic("WaveEstimate", false, 100), [&] {
        if (!readers_ready) return;
        estimate_reader->take([&](const shipauto::WaveEstimate& e, const auto&) {
          tracking = e.status() == shipauto::WAVE_TRACKING ? 1 : 0;
          estimate_arrivals.arrive(e.source_stamp_ns());
        });
      });
  readers_ready = true;
  const auto t_match = Clock::now();
  while ((elevation_writer.counters().matched_readers.load() < 1 ||
          status_reader->counters().matched_writers.load() < 1) &&
         seconds_since(t_match) < 20) {
    std::this_thread::sleep_for(20ms);
  }
  if (elevation_writer.counters().matched_readers.load() < 1 || status_reader->counters().matched_writers.load() < 1) {
    return fail("the services did not match within 20 s");
  }
  std::this_thread::sleep_for(500ms);

  const std::int64_t t0 = utc_ns();
  std::int64_t last_stamp = 0;
  std::size_t next_sensor = 0;
  auto write_elevation = [&](std::int64_t stamp, bool timed) {
    const Sensor& s = kSensors[next_sensor++ % 4];
    shipauto::WaveElevation e;
    e.sensor_id(s.id);
    e.vessel_id("own");
    e.stamp_ns(stamp);
    e.elevation_m(elevation(s, static_cast<double>(stamp - t0) * 1e-9));
    e.sensor_x_m(s.x_m);
    e.sensor_y_m(s.y_m);
    if (timed) {
      const std::int64_t t = steady_ns();
      arrivals.write(stamp, t);
      estimate_arrivals.write(stamp, t);
    }
    elevation_writer.write(e);
    last_stamp = stamp;
  };
  // Warm-up: 45 s of history (4 sensors at 10 Hz each, stamped in the past, written at
  // ~800 samples/s), then live samples at 40 Hz until the estimator reports TRACKING.
  const std::int64_t history_ns = 45'000'000'000;
  for (std::int64_t st = t0 - history_ns; st < t0; st += 25'000'000) {
    write_elevation(st, false);
    if (next_sensor % 8 == 0) {
      own_writer.write(own_at(utc_ns()));
      std::this_thread::sleep_for(10ms);
    }
  }
  const auto t_warm = Clock::now();
  while (!tracking && seconds_since(t_warm) < 60) {
    write_elevation(utc_ns(), false);
    if (next_sensor % 4 == 0) own_writer.write(own_at(utc_ns()));
    std::this_thread::sleep_for(25ms);
  }
  if (!tracking) return fail("the estimator did not report TRACKING within 60 s of warm-up");

  for (const auto& [rate, n] : runs) {
    arrivals.clear();
    estimate_arrivals.clear();
    const int own_every =
        std::max(1, static_cast<int>(rate / 10));  // OwnShipState at 10 Hz (the monitor's deadline is 500 ms)
    paced_inputs(rate, n, last_stamp, [&](int i, std::int64_t stamp) {
      write_elevation(stamp, true);
      if (i % own_every == own_every - 1) own_writer.write(own_at(utc_ns()));
    });
    PipelineResult r = result_of(kWavePath, rate, n, arrivals.latencies_us());
    if (!monitor->running() || !estimator->running()) r.note += " (a service died)";
    out.push_back(r);
    out.push_back(result_of(kEstimateStage, rate, n, estimate_arrivals.latencies_us()));  // bench -> estimator -> bench
  }
  status_reader.reset();
  estimate_reader.reset();
  for (auto* p : {monitor.get(), estimator.get()}) {
    if (!p->terminate(5s)) p->kill_hard();
    forget(*p);
  }
  keep_processing_lines("estimator", *estimator);
  keep_processing_lines("monitor", *monitor);
  return out;
}

std::vector<PipelineResult> run_plan_pipeline(const Options& o, const std::vector<std::pair<double, int>>& runs) {
  std::vector<PipelineResult> out;
  auto fail = [&](const std::string& note) { return failed_runs(kPlanPath, runs, note); };
  std::string note;
  std::unique_ptr<Process> planner;
  try {
    const std::string cfg =
        service_config("return_planner.yaml", kPlanDomain, "planner", "replan_on_input: true", o.dir);
    planner = start_service(SHIPAUTO_BINARY_DIR "/bin/shipauto-return-planner", cfg, o.dir + "/planner.log",
                            "replan_on_input", note);
    if (!planner) return fail(note);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  shipauto::dds::Participant participant(bench_dds(kPlanDomain), "bench-latency-plan");
  shipauto::dds::Writer<shipauto::OwnShipStatePubSubType> own_writer(participant, topic("OwnShipState", false, 5));
  shipauto::dds::Writer<shipauto::TargetTrackPubSubType> target_writer(participant, topic("TargetTrack", false, 5));
  shipauto::dds::Writer<shipauto::ProgrammedTrackPubSubType> track_writer(participant,
                                                                          topic("ProgrammedTrack", true, 1));
  Arrivals arrivals;
  std::unique_ptr<shipauto::dds::Reader<shipauto::ReturnPlanPubSubType>> plan_reader;
  std::atomic<bool> ready{false};
  plan_reader = std::make_unique<shipauto::dds::Reader<shipauto::ReturnPlanPubSubType>>(
      participant, topic("ReturnPlan", false, 100), [&] {
        if (!ready) return;
        plan_reader->take([&](const shipauto::ReturnPlan& p, const auto&) { arrivals.arrive(p.source_stamp_ns()); });
      });
  ready = true;
  const auto t_match = Clock::now();
  while ((own_writer.counters().matched_readers.load() < 1 || plan_reader->counters().matched_writers.load() < 1 ||
          track_writer.counters().matched_readers.load() < 1) &&
         seconds_since(t_match) < 20) {
    std::this_thread::sleep_for(20ms);
  }
  if (own_writer.counters().matched_readers.load() < 1 || plan_reader->counters().matched_writers.load() < 1) {
    return fail("the planner did not match within 20 s");
  }
  std::this_thread::sleep_for(500ms);
  // The demo's scene (config/simulator.yaml): own ship at the origin on course 30 at 7.5 m/s,
  // 600 m to starboard of the track, one target.
  auto send_scene = [&] {
    shipauto::ProgrammedTrack track;
    track.vessel_id("own");
    track.stamp_ns(utc_ns());
    track.x_m(-600);
    track.y_m(0);
    track.course_deg(0);
    track_writer.write(track);
    shipauto::TargetTrack target;
    target.target_id("target-1");
    target.stamp_ns(utc_ns());
    target.x_m(3000);
    target.y_m(3200);
    target.course_deg(250);
    target.speed_mps(6);
    target_writer.write(target);
  };
  send_scene();
  std::int64_t last_stamp = 0;
  for (int i = 0; i < 20; ++i) {  // warm-up: one plan per sample once the scene is known
    own_writer.write(own_at(utc_ns()));
    std::this_thread::sleep_for(50ms);
  }
  for (const auto& [rate, n] : runs) {
    arrivals.clear();
    auto last_scene = Clock::now();
    paced_inputs(rate, n, last_stamp, [&](int, std::int64_t stamp) {
      if (seconds_since(last_scene) > 1.0) {  // the target stays fresh (max_target_age_s 30)
        send_scene();
        last_scene = Clock::now();
      }
      arrivals.write(stamp, steady_ns());
      own_writer.write(own_at(stamp));
    });
    PipelineResult r = result_of(kPlanPath, rate, n, arrivals.latencies_us());
    if (!planner->running()) r.note += " (the planner died)";
    out.push_back(r);
  }
  plan_reader.reset();
  if (!planner->terminate(5s)) planner->kill_hard();
  forget(*planner);
  keep_processing_lines("planner", *planner);
  return out;
}

// `hop`: sample kind -> RTT of the raw hop back to back (section a); `paced`: "kind@rate" ->
// RTT of the raw hop paced at the pipeline's input rate (section a2), which the verdict uses.
void print_pipeline(const std::vector<PipelineResult>& results, const std::map<std::string, Stats>& hop,
                    const std::map<std::string, Stats>& paced) {
  std::printf("  %-40s %6s %6s %9s %9s %9s %5s %13s %13s %13s\n", "path", "rate", "n", "p50", "p99", "max", "hops",
              "p99-hops(b2b)", "p99-hops", "p99-hops(br)");
  auto hop99 = [](const std::map<std::string, Stats>& m, const std::string& k) {
    const auto it = m.find(k);
    return it != m.end() ? it->second.p99 / 2 : NAN;
  };
  for (const auto& r : results) {
    if (r.latency.n == 0) {
      std::printf("  %-40s %4.0f Hz %6d  %s\n", r.path.c_str(), r.rate_hz, r.written,
                  r.note.empty() ? "no data" : r.note.c_str());
      continue;
    }
    const std::string input = r.path.find("WaveElevation") != std::string::npos ? "WaveElevation" : "OwnShipState";
    const std::string at_rate = fmt::format("{}@{:g}", input, r.rate_hz);
    const double minus_b2b = r.latency.p99 - r.transfers * hop99(hop, input);
    const double minus = r.latency.p99 - r.transfers * hop99(paced, at_rate);
    const double minus_brief = r.latency.p99 - r.brief_hops * hop99(paced, at_rate);
    std::printf("  %-40s %4.0f Hz %6zu %7.0f us %7.0f us %7.0f us %5d %10.0f us %10.0f us %10.0f us  %s %s\n",
                r.path.c_str(), r.rate_hz, r.latency.n, r.latency.p50, r.latency.p99, r.latency.max, r.transfers,
                minus_b2b, minus, minus_brief,
                std::isnan(minus) ? "(no hop figure)" : (minus <= 200 ? "goal met" : "goal NOT met"), r.note.c_str());
  }
  std::printf(
      "  hops: DDS transfers on the measured path, bench -> service(s) -> bench; p99-hops charges each at the\n"
      "  one-hop p99 of 'ours' paced at the same rate (a2), (b2b) at the back-to-back one (a), (br) charges\n"
      "  only the brief's count (2 and 1) at the paced one. Goal: p99-hops <= 200 us.\n");
  std::printf(
      "  the services' own time, from Fast DDS receiving the input to the output written (both rates and\n"
      "  the warm-up; their stop lines):\n");
  for (const auto& line : g_processing_lines) std::printf("    %s\n", line.c_str());
  std::fflush(stdout);
}

int usage() {
  std::fprintf(stderr,
               "bench_latency [--quick] [--only raw|levers|cyclone|pipeline] [--round-trips N] [--repeat R]\n"
               "              [--variants a,b,...] [--pipeline-scale F]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--pong") return pong_main(argv[2]);
  Options o;
  o.self = std::filesystem::canonical("/proc/self/exe").string();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) std::exit(usage());
      return argv[++i];
    };
    if (a == "--quick") {
      o.quick = true;
    } else if (a == "--only") {
      o.only = next();
    } else if (a == "--round-trips") {
      o.round_trips = std::stoi(next());
    } else if (a == "--repeat") {
      o.repeat = std::stoi(next());
    } else if (a == "--variants") {
      std::stringstream s(next());
      std::string name;
      while (std::getline(s, name, ',')) o.variants.push_back(name);
    } else if (a == "--pipeline-scale") {
      o.pipeline_scale = std::stod(next());
    } else {
      return usage();
    }
  }
  if (!o.only.empty() && o.only != "raw" && o.only != "levers" && o.only != "cyclone" && o.only != "pipeline")
    return usage();
  if (o.quick) {
    o.round_trips = std::min(o.round_trips, 2000);
    o.pipeline_scale = std::min(o.pipeline_scale, 0.1);
  }
  signal(SIGPIPE, SIG_IGN);
  signal(SIGINT, on_fatal_signal);
  signal(SIGTERM, on_fatal_signal);
  spdlog::set_level(spdlog::level::warn);
  o.dir = test::make_temp_dir("bench_latency");
  const auto t_start = Clock::now();
  auto want = [&](const char* part) { return o.only.empty() || o.only == part; };
  std::printf("bench_latency: %s, load %s, %d round trips per case (+%d warm-up)\n", o.quick ? "quick" : "full",
              load_average().c_str(), o.round_trips, kWarmupRoundTrips);

  // a) raw hop
  std::vector<std::string> names = o.variants;
  // The full run measures every lever; --only raw|pipeline only the headline variants.
  if (names.empty()) {
    if (o.only.empty() || o.only == "levers") {
      for (const auto& v : all_variants()) names.push_back(v.name);
    } else {
      names = {"fastdds-defaults", "ours", "ours-handoff"};
    }
  }
  std::map<std::string, Stats> ours_hop, handoff_hop;  // sample kind -> RTT (for the pipeline)
  std::vector<HopResult> hops;
  if (want("raw") || want("levers") || want("pipeline") || !o.variants.empty()) {
    std::printf("\na) raw Fast DDS ping-pong, 2 processes, RELIABLE, domain %d (one hop = RTT/2)\n", kPingDomain);
    for (int rep = 0; rep < o.repeat; ++rep) {
      if (o.repeat > 1) std::printf(" run %d of %d\n", rep + 1, o.repeat);
      std::vector<HopResult> round;
      for (const auto& name : names) {
        const auto v = find_variant(name);
        if (!v) {
          std::fprintf(stderr, "unknown variant %s\n", name.c_str());
          return 2;
        }
        for (auto& r : measure_variant(o, *v)) round.push_back(r);
      }
      print_hops(round);
      for (const auto& r : round) {
        if (r.variant == "ours" && r.error.empty()) ours_hop[r.kind] = r.rtt;
        if (r.variant == "ours-handoff" && r.error.empty()) handoff_hop[r.kind] = r.rtt;
      }
      hops.insert(hops.end(), round.begin(), round.end());
    }
    std::printf("  variants:\n");
    for (const auto& name : names) {
      if (auto v = find_variant(name)) std::printf("    %-20s %s\n", v->name.c_str(), v->what.c_str());
    }
  }

  // b) Cyclone
  std::vector<CycloneResult> cyclone;
  if (want("cyclone") || want("raw")) {
    std::printf("\nb) Cyclone DDS ddsperf ping/pong (untuned, reliable, KS topic), domain %d\n", kCycloneDomain);
    const int seconds = o.quick ? 4 : 8;
    for (std::uint32_t size : {cdr_size<shipauto::WaveElevationPubSubType>(wave_sample()),
                               cdr_size<shipauto::OwnShipStatePubSubType>(own_sample())}) {
      cyclone.push_back(run_ddsperf(o, size, seconds));
    }
    std::printf("  %-20s %5s %9s %9s %9s %10s %10s %s\n", "ddsperf", "bytes", "RTT p50", "RTT p99", "RTT max",
                "hop p50", "hop p99", "round trips");
    for (const auto& c : cyclone) {
      if (!c.error.empty()) {
        std::printf("  %-20s %5u  FAILED: %s\n", "ping/pong", c.size, c.error.c_str());
        continue;
      }
      std::printf("  %-20s %5u %7.1f us %7.1f us %7.0f us %8.1f us %8.1f us %zu\n", "ping/pong", c.size, c.rtt.p50,
                  c.rtt.p99, c.rtt.max, c.rtt.p50 / 2, c.rtt.p99 / 2, c.rtt.n);
    }
    // The goal: our one hop within 1.5x of Cyclone's.
    if (!ours_hop.empty()) {
      std::printf("  goal: ours one hop <= 1.5 x Cyclone's (median RTT, same sizes)\n");
      const auto ks = kinds();
      for (std::size_t i = 0; i < cyclone.size() && i < ks.size(); ++i) {
        const auto it = ours_hop.find(ks[i].label);
        if (it == ours_hop.end() || !cyclone[i].error.empty()) continue;
        const double ratio = it->second.p50 / cyclone[i].rtt.p50;
        std::printf("    %-14s ours %.1f us / Cyclone %.1f us = %.2fx (p99 %.2fx): %s\n", ks[i].label,
                    it->second.p50 / 2, cyclone[i].rtt.p50 / 2, ratio, it->second.p99 / cyclone[i].rtt.p99,
                    ratio <= 1.5 ? "met" : "NOT met");
      }
    }
  }

  // a2) one hop at the pipeline's input rates: an idle process woken per sample, as in c).
  std::map<std::string, Stats> paced_hop;  // "kind@rate" -> RTT
  if (want("pipeline") || want("raw")) {
    const int n10 = o.quick ? 50 : 300, n100 = o.quick ? 300 : 2000;
    std::printf("\na2) one hop paced at the pipeline's input rates (ours, Fast DDS; Cyclone ddsperf ping R Hz)\n");
    std::vector<HopResult> paced = measure_variant(o, *find_variant("ours"), {{10.0, n10}, {100.0, n100}});
    print_hops(paced);
    for (const auto& r : paced) {
      if (r.error.empty()) paced_hop[fmt::format("{}@{:g}", r.kind, r.paced_hz)] = r.rtt;
    }
    std::printf("  %-20s %5s %9s %9s %9s %10s %10s %s\n", "ddsperf", "bytes", "RTT p50", "RTT p99", "RTT max",
                "hop p50", "hop p99", "round trips (per-second statistics, count-weighted)");
    for (const double hz : {10.0, 100.0}) {
      for (std::uint32_t size : {cdr_size<shipauto::WaveElevationPubSubType>(wave_sample()),
                                 cdr_size<shipauto::OwnShipStatePubSubType>(own_sample())}) {
        const CycloneResult c = run_ddsperf(o, size, hz < 50 ? (o.quick ? 6 : 31) : (o.quick ? 4 : 21), hz);
        if (!c.error.empty()) {
          std::printf("  ping %-4g Hz %9u  FAILED: %s\n", hz, c.size, c.error.c_str());
          continue;
        }
        std::printf("  ping %4g Hz %9u %7.1f us %7.1f us %7.0f us %8.1f us %8.1f us %zu\n", hz, c.size, c.rtt.p50,
                    c.rtt.p99, c.rtt.max, c.rtt.p50 / 2, c.rtt.p99 / 2, c.rtt.n);
      }
    }
    std::fflush(stdout);
  }

  // c) pipeline
  if (want("pipeline")) {
    std::printf("\nc) pipeline, real services in input-driven mode (domains %d, %d)\n", kWaveDomain, kPlanDomain);
    const std::vector<std::pair<double, int>> runs = {
        {10.0, std::max(20, static_cast<int>(2000 * o.pipeline_scale))},
        {100.0, std::max(100, static_cast<int>(10000 * o.pipeline_scale))}};
    std::vector<PipelineResult> results = run_wave_pipeline(o, runs);
    for (auto& r : run_plan_pipeline(o, runs)) results.push_back(r);
    print_pipeline(results, ours_hop, paced_hop);
  }
  std::printf("\nwall time %.0f s, load %s\n", seconds_since(t_start), load_average().c_str());
  return 0;
}
