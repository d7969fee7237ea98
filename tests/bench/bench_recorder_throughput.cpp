// Throughput of shipauto-recorder (issue 6): samples/s and MB/s of 100 B and 4 KiB payloads
// that the recorder takes with zero loss, against, in the same run on the same machine,
//   a) the recorder's storage path alone (recorder::Storage: SQLite WAL, synchronous=NORMAL,
//      batches of 5 000, the recorder's schema), fed as fast as it takes them, and
//   b) a null reader in another process (this program re-executed with --null-reader: the
//      recorder's reader QoS, receives and drops) fed by the same writer,
//   c) the real shipauto-recorder process (generated YAML, our defaults, its own domain),
//      loss counted from the recording: rows per writer, sequence numbers, and at the end the
//      recorder's own `writers` table (samples, gaps).
// The writer is our dds::Writer (RELIABLE, VOLATILE, KEEP_LAST 20, like WaveElevation) of a
// raw payload type (recorder::RawType: a real topic, "shipauto_bench::Payload", CDR header +
// bytes), in this process, over the shipped transport defaults (common `dds:` section). It
// is paced (a 1 kHz tick): the offered rate is stepped (5 000, 10 000, 20 000, ...
// samples/s, then bisected) to find the highest rate at which every sample arrives, the
// writer keeps the rate, the reader keeps up (no backlog drained after the step) and, for
// the recorder, everything is committed within 600 ms. A failed step is tried once more
// (the machine is shared) unless the writer fell far short of the rate. A fresh DataWriter
// per step keeps the steps apart (by GUID).
// The CPU time of each process per sample is printed too (from /proc/<pid>/stat).
//
// Goal (issue 6): recorder zero-loss rate >= 0.8 x min(null reader, storage) for both
// payload sizes, and zero loss at 20 000 samples/s of 100 B for 5 s. Exit code 1 when not
// met (so `ctest -L bench` reports it), 2 on a setup failure. Takes about 3 minutes.
//
//   bench_recorder_throughput [--domain N (200; uses N and N+1)] [--step-s S (2.5)]
//       [--writer-depth D (20)] [--quick] [--keep]
//   experiments: [--only storage|null|recorder] [--size BYTES] [--rates R1,R2,...]
//       [--shm-segment-mb X] [--shm-queue N] [--udp-buffer-kb K] [--no-shm]
//       [--recorder-key "key: value"]   (added to the recorder's `recorder:` section)

#include <fastcdr/Cdr.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/config/common_sections.hpp"
#include "common/config/document.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/writer.hpp"
#include "services/recorder/raw_type.hpp"
#include "services/recorder/storage.hpp"
#include "tests/integration/process.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace shipauto;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kTopic = "BenchPayload";
constexpr const char* kType = "shipauto_bench::Payload";

// CPU time (user + system) a process has used so far, from /proc/<pid>/stat.
double process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(f);  // utime, stime
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}
double own_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + t.tv_nsec * 1e-9;
}

// "/proc/loadavg": how busy the (shared) machine was.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// The raw type as a "PubSubType" for dds::Writer (which may wrap it in dds::GuardedType:
// the sample then needs a serializeKey, never called for a keyless type).
struct BenchSample : recorder::RawSample {
  void serializeKey(eprosima::fastcdr::Cdr&) const {}
};
struct RawPubSub : recorder::RawType {
  using type = BenchSample;
  RawPubSub() : recorder::RawType(kType, false) {}
};

// CDR little-endian encapsulation header, then bytes; `size` counts the header.
std::vector<std::uint8_t> make_payload(std::size_t size) {
  std::vector<std::uint8_t> p(size);
  p[0] = 0x00;
  p[1] = 0x01;
  for (std::size_t i = 4; i < size; ++i) p[i] = static_cast<std::uint8_t>(i * 7);
  return p;
}

std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

struct Options {
  int domain = 200;
  double step_s = 2.5;
  int writer_depth = 20;
  bool quick = false;
  bool keep = false;
  std::string only;  // "storage", "null", "recorder": run that part alone (tuning)
  std::vector<std::size_t> sizes{100, 4096};
  std::vector<double> rates;  // fixed rates instead of the search (experiments)
  std::string transports;     // extra `dds.transports` keys (tuning experiments)
  std::string recorder_keys;  // extra `recorder:` keys (tuning experiments)
  std::string binary_dir;
};

// The `dds:` section all three processes use: only the domain, so the shipped defaults apply,
// unless a tuning option added transport keys.
std::string dds_yaml(const Options& o, int domain) {
  std::string t = "dds:\n  domain_id: " + std::to_string(domain) + "\n";
  if (!o.transports.empty()) t += "  transports: {" + o.transports + "}\n";
  return t;
}

config::DdsSettings parse_dds(const std::string& yaml, const std::string& name) {
  auto doc = config::Document::parse(yaml, name);
  auto common = config::parse_common(doc.root(), "bench");
  doc.finish();  // throws ConfigError
  return common.dds;
}

// ---------------------------------------------------------------------------------------
// Null reader (child process): the recorder's reader QoS; takes every sample in the
// listener and drops it, counting per writer; prints one line per writer when it leaves.

class NullListener : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t seq = info.sample_identity.sequence_number().to64long();
      auto& w = writers_[guid_text(info.sample_identity.writer_guid())];
      const std::int64_t now = steady_ns();
      if (w.count == 0) {
        w.first_seq = seq;
        w.first_ns = now;
      } else if (seq > w.last_seq + 1) {
        w.gaps += static_cast<std::uint64_t>(seq - w.last_seq - 1);
      }
      w.last_seq = std::max(w.last_seq, seq);
      w.last_ns = now;
      ++w.count;
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change >= 0) return;
    const std::string guid = guid_text(eprosima::fastrtps::rtps::iHandle2GUID(status.last_publication_handle));
    std::lock_guard<std::mutex> lock(mutex_);
    const Stats w = writers_[guid];
    std::printf("done %s %llu %lld %lld %llu %lld %lld\n", guid.c_str(), static_cast<unsigned long long>(w.count),
                static_cast<long long>(w.first_seq), static_cast<long long>(w.last_seq),
                static_cast<unsigned long long>(w.gaps), static_cast<long long>(w.first_ns),
                static_cast<long long>(w.last_ns));
    std::fflush(stdout);
  }

 private:
  struct Stats {
    std::uint64_t count = 0, gaps = 0;
    std::int64_t first_seq = 0, last_seq = 0, first_ns = 0, last_ns = 0;
  };
  std::mutex mutex_;
  recorder::RawSample sample_;
  std::map<std::string, Stats> writers_;
};

int null_reader_main(const std::string& dds_file) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before Fast DDS starts its threads
  spdlog::set_level(spdlog::level::warn);
  auto doc = config::Document::load(dds_file);
  auto common = config::parse_common(doc.root(), "bench-null-reader");
  doc.finish();
  shipauto::dds::Participant participant(common.dds, "bench-null-reader");
  fdds::Topic* topic = participant.topic(kTopic, fdds::TypeSupport(new recorder::RawType(kType, false)));
  // As the recorder's reader of a RELIABLE, VOLATILE keyless writer (services/recorder/node.cpp).
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  recorder::set_raw_history(qos, 1000);
  NullListener listener;
  fdds::DataReader* reader =
      participant.subscriber()->create_datareader(topic, qos, &listener, fdds::StatusMask::all());
  if (reader == nullptr) return 1;
  std::printf("ready\n");
  std::fflush(stdout);
  int sig = 0;
  sigwait(&set, &sig);
  participant.subscriber()->delete_datareader(reader);
  return 0;
}

// ---------------------------------------------------------------------------------------
// Orchestrator.

struct Step {
  std::string consumer;  // "null" or "recorder"
  std::size_t size = 0;
  double offered = 0;  // samples/s; 0: flat out
  std::uint64_t written = 0;
  double write_s = 0;
  std::string guid;
  std::uint64_t received = 0;  // null reader: received; recorder: rows in the file
  std::uint64_t gaps = 0;
  double span_s = 0;          // first to last reception
  double tail_ms = -1;        // recorder: end of writing to everything committed
  double writer_cpu_s = 0;    // CPU time of this process (the writer) during the step
  double consumer_cpu_s = 0;  // ... of the null reader or recorder process
  bool lossless() const { return written > 0 && received == written && gaps == 0; }
  // The writer kept the offered rate: write() was not held back (it shares the two cores
  // with the reader) by more than 3 % of the step.
  bool sustained() const { return offered <= 0 || (write_s > 0 && written / write_s >= 0.97 * offered); }
  // The reader kept up: everything arrived within the step's time (not drained from a queue
  // afterwards), so a longer step would not lose either.
  // For the recorder also its storage: everything committed within 600 ms of the end (one
  // flush interval, 200 ms, and a commit), not drained from its buffer for longer.
  bool kept_up() const {
    return offered <= 0 ||
           (delivered() >= 0.95 * offered && (consumer != "recorder" || (tail_ms >= 0 && tail_ms <= 600)));
  }
  bool passed() const { return lossless() && sustained() && kept_up(); }
  double delivered() const { return span_s > 0 ? (received > 1 ? (received - 1) / span_s : 0) : 0; }
};

// A read-only view of the recording while the recorder writes it (WAL: readers never block it).
class RecordingProbe {
 public:
  explicit RecordingProbe(const std::string& file) : file_(file) {}
  ~RecordingProbe() { sqlite3_close(db_); }
  bool open() {
    if (db_ != nullptr) return true;
    if (!std::filesystem::exists(file_)) return false;
    if (sqlite3_open_v2(file_.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      sqlite3_close(db_);
      db_ = nullptr;
      return false;
    }
    sqlite3_busy_timeout(db_, 1000);
    return true;
  }
  std::int64_t max_id() {
    std::int64_t v = 0;
    query("SELECT IFNULL(MAX(id), 0) FROM samples", 0, [&](sqlite3_stmt* s) { v = sqlite3_column_int64(s, 0); });
    return v;
  }
  // This writer's rows with id > after (a previous step's rows committed late are not
  // counted): count, sequence range, reception span.
  std::int64_t count_after(std::int64_t after, const std::string& guid) {
    std::int64_t v = 0;
    query("SELECT COUNT(*) FROM samples WHERE id > ? AND writer_guid = ?", after, guid,
          [&](sqlite3_stmt* s) { v = sqlite3_column_int64(s, 0); });
    return v;
  }
  void rows_after(std::int64_t after, Step& step) {
    query(
        "SELECT COUNT(*), IFNULL(MIN(sequence_number), 0), IFNULL(MAX(sequence_number), 0), "
        "IFNULL(MIN(reception_timestamp_ns), 0), IFNULL(MAX(reception_timestamp_ns), 0) FROM samples "
        "WHERE id > ? AND writer_guid = ?",
        after, step.guid, [&](sqlite3_stmt* s) {
          const auto n = sqlite3_column_int64(s, 0);
          const auto lo = sqlite3_column_int64(s, 1), hi = sqlite3_column_int64(s, 2);
          step.received = static_cast<std::uint64_t>(n);
          step.gaps = n > 0 ? static_cast<std::uint64_t>(hi - lo + 1 - n) : 0;
          step.span_s = static_cast<double>(sqlite3_column_int64(s, 4) - sqlite3_column_int64(s, 3)) * 1e-9;
        });
  }

 private:
  template <typename F>
  void query(const char* sql, std::int64_t arg, F&& row) {
    query(sql, arg, std::string(), std::forward<F>(row));
  }
  template <typename F>
  void query(const char* sql, std::int64_t arg, const std::string& text, F&& row) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) return;
    if (std::strchr(sql, '?')) sqlite3_bind_int64(s, 1, arg);
    if (sqlite3_bind_parameter_count(s) >= 2) sqlite3_bind_text(s, 2, text.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s) == SQLITE_ROW) row(s);
    sqlite3_finalize(s);
  }
  std::string file_;
  sqlite3* db_ = nullptr;
};

class Bench {
 public:
  explicit Bench(Options o) : o_(std::move(o)) {}

  // Writes `seconds` of samples at `rate` (0: as fast as write() returns) with a new writer,
  // once a reader matched; returns what was written.
  Step stream(shipauto::dds::Participant& participant, const std::string& consumer, std::size_t size, double rate,
              double seconds) {
    Step step;
    step.consumer = consumer;
    step.size = size;
    step.offered = rate;
    config::TopicSettings settings;
    settings.name = kTopic;
    settings.reliability = config::Reliability::kReliable;
    settings.durability = config::Durability::kVolatile;
    settings.depth = o_.writer_depth;
    shipauto::dds::Writer<RawPubSub> writer(participant, settings);
    fdds::DataWriter* dw = participant.publisher()->lookup_datawriter(kTopic);
    step.guid = guid_text(dw->guid());
    const auto t_match = Clock::now();
    while (writer.counters().matched_readers.load() < 1 && seconds_since(t_match) < 15)
      std::this_thread::sleep_for(5ms);
    if (writer.counters().matched_readers.load() < 1) {
      std::printf("  %s: no reader matched within 15 s\n", consumer.c_str());
      return step;
    }
    std::this_thread::sleep_for(400ms);  // the reader side matches the writer too ("matched" is one side)
    BenchSample sample;
    sample.payload = make_payload(size);
    const std::uint64_t total = rate > 0 ? static_cast<std::uint64_t>(rate * seconds) : ~0ull;
    std::uint64_t i = 0;
    const double cpu0 = own_cpu_s(), consumer0 = consumer_pid_ > 0 ? process_cpu_s(consumer_pid_) : 0;
    const auto t0 = Clock::now();
    while (i < total) {
      const double elapsed = seconds_since(t0);
      if (rate <= 0 && elapsed >= seconds) break;
      if (rate > 0 && elapsed >= 1.5 * seconds) break;  // held back far below the rate: failed anyway
      const std::uint64_t due =
          rate > 0 ? std::min<std::uint64_t>(total, static_cast<std::uint64_t>(elapsed * rate) + 1) : i + 256;
      if (i >= due) {
        // A 1 kHz tick: writes come in bursts of rate/1000 samples. A finer tick costs the
        // writer more CPU (a sleep is a system call, expensive on this VM) than it smooths.
        std::this_thread::sleep_for(1ms);
        continue;
      }
      bool stuck = false;
      for (; i < due && !stuck; ++i) {
        std::memcpy(sample.payload.data() + 4, &i, sizeof(i));
        // false: history full (not with KEEP_LAST) or the entity is gone; give up after 1 s.
        const auto t_write = Clock::now();
        while (!writer.write(sample) && !(stuck = seconds_since(t_write) > 1.0)) std::this_thread::yield();
      }
      if (stuck) {
        std::printf("  write() keeps failing; step stopped\n");
        --i;
        break;
      }
    }
    step.write_s = seconds_since(t0);
    step.written = i;
    dw->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    step.writer_cpu_s = own_cpu_s() - cpu0;
    step.consumer_cpu_s = -consumer0;  // completed by the caller once the consumer is done
    return step;
  }

  // ---- a) storage path alone
  struct StorageResult {
    std::size_t size;
    std::uint64_t rows;
    double seconds;
    double rate() const { return rows / seconds; }
  };
  StorageResult storage_rate(std::size_t size, double seconds) {
    const std::string file = dir_ + "/storage-" + std::to_string(size) + ".db";
    recorder::StorageSettings s;  // the recorder's defaults: 200 ms / 5 000 samples / 64 MiB
    s.file = file;
    std::uint64_t n = 0;
    double took = 0;
    {
      recorder::Storage storage(s);
      const auto topic = storage.add_topic(kTopic, kType, false, "RELIABLE, VOLATILE, KEEP_LAST 1000", "");
      const auto payload = make_payload(size);
      const std::string guid = "01.0f.a2.5e.c1.33.7a.42.01.00.00.00|0.0.1.3";
      const auto t0 = Clock::now();
      while (seconds_since(t0) < seconds) {
        for (int k = 0; k < 1000; ++k, ++n) {
          // What RecorderNode::take() builds per sample.
          recorder::RecordedSample r;
          r.topic_id = topic;
          r.writer_guid = guid;
          r.sequence_number = static_cast<std::int64_t>(n + 1);
          r.source_timestamp_ns = r.reception_timestamp_ns = steady_ns();
          r.payload = payload;
          std::memcpy(r.payload.data() + 4, &n, sizeof(n));
          storage.push(std::move(r));
        }
        // Stay under the buffer limit (beyond it the recorder drops): back-pressure.
        while (storage.buffered_bytes() > s.max_buffer_bytes / 2) std::this_thread::sleep_for(100us);
      }
      storage.flush();
      took = seconds_since(t0);
      if (storage.dropped() != 0 || storage.stored() != n) {
        std::printf("  storage: %llu of %llu stored, %llu dropped\n", static_cast<unsigned long long>(storage.stored()),
                    static_cast<unsigned long long>(n), static_cast<unsigned long long>(storage.dropped()));
      }
      storage.close();
    }
    std::error_code ec;
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(file + ext, ec);
    return {size, n, took};
  }

  // ---- b) null reader
  std::optional<Step> null_step(shipauto::dds::Participant& p, test::Process& reader, const std::string& log,
                                std::size_t size, double rate, double seconds) {
    Step step = stream(p, "null", size, rate, seconds);
    if (step.guid.empty() || step.written == 0) return std::nullopt;
    // The writer is gone now (end of stream()): the reader prints its line.
    const std::string key = "done " + step.guid + " ";
    const auto t0 = Clock::now();
    while (seconds_since(t0) < 10) {
      const std::string text = test::read_file(log);
      const auto pos = text.find(key);
      if (pos != std::string::npos && text.find('\n', pos) != std::string::npos) {
        std::istringstream in(text.substr(pos + key.size()));
        unsigned long long count = 0, gaps = 0;
        long long first = 0, last = 0, first_ns = 0, last_ns = 0;
        in >> count >> first >> last >> gaps >> first_ns >> last_ns;
        step.received = count;
        step.gaps = gaps;
        step.span_s = static_cast<double>(last_ns - first_ns) * 1e-9;
        step.consumer_cpu_s += process_cpu_s(consumer_pid_);
        return step;
      }
      if (!reader.running()) break;
      std::this_thread::sleep_for(20ms);
    }
    std::printf("  null reader did not report writer %s\n", step.guid.c_str());
    return step;
  }

  // ---- c) recorder
  Step recorder_step(shipauto::dds::Participant& p, RecordingProbe& probe, std::size_t size, double rate,
                     double seconds) {
    probe.open();
    const std::int64_t before = probe.max_id();
    Step step = stream(p, "recorder", size, rate, seconds);
    const auto t_end = Clock::now();
    // Until every row is committed, or nothing more comes for 1 s (flush interval 200 ms).
    std::int64_t last = 0;
    auto last_change = Clock::now();
    while (probe.open()) {
      const std::int64_t now = probe.count_after(before, step.guid);
      if (now != last) {
        last = now;
        last_change = Clock::now();
      }
      if (static_cast<std::uint64_t>(now) >= step.written) {
        step.tail_ms = seconds_since(t_end) * 1e3;
        break;
      }
      if (seconds_since(last_change) > 1.0) break;
      std::this_thread::sleep_for(10ms);
    }
    probe.rows_after(before, step);
    step.consumer_cpu_s += process_cpu_s(consumer_pid_);
    return step;
  }

  // Highest rate with zero loss: doubling from `start`, then bisection; a failed rate is
  // tried once more unless the writer fell far short of it. `run(rate)` returns the step.
  template <typename Run>
  double zero_loss_rate(const std::string& what, Run&& run, double start, double max_rate) {
    auto passes = [&](double rate) {
      for (int attempt = 0; attempt < 2; ++attempt) {
        std::optional<Step> s = run(rate);
        if (!s) return false;
        report_step(*s, attempt);
        steps_.push_back(*s);
        if (s->passed()) {
          if (!best_.count(what) || best_[what].offered <= rate) best_[what] = *s;
          return true;
        }
        // Far below the rate is the machine's limit, not noise: no second try.
        if (s->write_s > 0 && s->written / s->write_s < 0.85 * rate) return false;
      }
      return false;
    };
    double pass = 0, fail = 0;
    if (!o_.rates.empty()) {
      for (double r : o_.rates) {
        if (passes(r)) pass = std::max(pass, r);
      }
      return pass;
    }
    for (double r = start; r <= max_rate; r *= 2) {
      if (passes(r)) {
        pass = r;
      } else {
        fail = r;
        break;
      }
    }
    if (pass == 0) {
      for (double r = start / 2; r >= 500; r /= 2) {
        if (passes(r)) {
          pass = r;
          break;
        }
        fail = r;
      }
    }
    if (pass > 0 && fail > 0) {
      for (int k = 0; k < (o_.quick ? 1 : 3); ++k) {
        const double mid = std::round((pass + fail) / 2 / 500) * 500;
        if (mid <= pass || mid >= fail) break;
        (passes(mid) ? pass : fail) = mid;
      }
    }
    std::printf("  => %s: highest zero-loss rate %.0f samples/s%s\n", what.c_str(), pass,
                fail == 0 ? " (the highest rate tried)" : "");
    return pass;
  }

  void report_step(const Step& s, int attempt) {
    std::printf(
        "  %-8s %5zu B  offered %7.0f/s  written %8llu in %5.2f s  %s %8llu  gaps %6llu  lost %7lld"
        "  delivered %7.0f/s  cpu/sample: writer %4.1f us, %s %4.1f us%s%s%s\n",
        s.consumer.c_str(), s.size, s.offered > 0 ? s.offered : s.written / std::max(s.write_s, 1e-9),
        static_cast<unsigned long long>(s.written), s.write_s, s.consumer == "null" ? "received" : "stored  ",
        static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.gaps),
        static_cast<long long>(s.written) - static_cast<long long>(s.received), s.delivered(),
        s.written ? s.writer_cpu_s / s.written * 1e6 : 0.0, s.consumer.c_str(),
        s.written ? s.consumer_cpu_s / s.written * 1e6 : 0.0,
        s.tail_ms >= 0 ? ("  committed " + std::to_string(static_cast<int>(s.tail_ms)) + " ms after").c_str() : "",
        s.sustained() ? (s.kept_up()                         ? ""
                         : s.delivered() >= 0.95 * s.offered ? "  (storage fell behind)"
                                                             : "  (reader fell behind)")
                      : "  (writer held back)",
        attempt > 0 ? "  (second try)" : "");
    std::fflush(stdout);
  }

  int run() {
    const unsigned hc = std::thread::hardware_concurrency();
    int processors = 0;
    std::string model;
    {
      std::ifstream in("/proc/cpuinfo");
      std::string line;
      while (std::getline(in, line)) {
        if (line.rfind("processor", 0) == 0) ++processors;
        if (model.empty() && line.rfind("model name", 0) == 0) model = line.substr(line.find(':') + 2);
      }
    }
    char tmpl[] = "/tmp/bench_recorder_throughput-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) return 2;
    dir_ = tmpl;
    const config::DdsSettings shipped = parse_dds(dds_yaml(o_, o_.domain), "dds");
    std::printf(
        "bench_recorder_throughput: %u cores (std::thread::hardware_concurrency), %d processors in "
        "/proc/cpuinfo (%s); load average %s\n",
        hc, processors, model.c_str(), load_average().c_str());
    std::printf(
        "transports: UDP %s (buffers %d/%d KiB), SHM %s (segment %g MiB, port queue %d); writer RELIABLE, "
        "VOLATILE, KEEP_LAST %d; steps of %.1f s; files in %s\n",
        shipped.udp ? "on" : "off", shipped.udp_send_buffer_kb, shipped.udp_receive_buffer_kb,
        shipped.shm ? "on" : "off", shipped.shm_segment_mb, shipped.shm_port_queue_capacity, o_.writer_depth, o_.step_s,
        dir_.c_str());
    const std::vector<std::size_t>& sizes = o_.sizes;
    auto part = [&](const char* name) { return o_.only.empty() || o_.only == name; };

    // a) storage
    std::map<std::size_t, StorageResult> storage;
    std::printf("\na) storage path alone (recorder::Storage, SQLite WAL, synchronous=NORMAL, batches of 5000)\n");
    for (std::size_t size : sizes) {
      if (!part("storage")) break;
      storage.emplace(size, storage_rate(size, o_.quick ? 1.0 : 2.0));
      const auto& r = storage.at(size);
      std::printf("  %5zu B: %llu rows in %.2f s = %.0f rows/s, %.1f MB/s\n", size,
                  static_cast<unsigned long long>(r.rows), r.seconds, r.rate(), r.rate() * size / 1e6);
    }

    // b) null reader
    std::map<std::size_t, double> null_rate;
    std::map<std::size_t, Step> null_flat;
    if (part("null")) {
      const int domain = o_.domain;
      const std::string dds_file = dir_ + "/null_reader_dds.yaml";
      test::write_file(dds_file, dds_yaml(o_, domain));
      const std::string log = dir_ + "/null_reader.log";
      test::Process reader({self_, "--null-reader", dds_file}, log);
      consumer_pid_ = reader.pid();
      shipauto::dds::Participant p(parse_dds(dds_yaml(o_, domain), dds_file), "bench-writer");
      std::printf("\nb) null reader (another process, domain %d)\n", domain);
      for (std::size_t size : sizes) {
        null_rate[size] = zero_loss_rate(
            "null reader " + std::to_string(size) + " B",
            [&](double rate) { return null_step(p, reader, log, size, rate, o_.step_s); }, 5000, 320000);
        if (auto s = null_step(p, reader, log, size, 0, 2.0)) {
          report_step(*s, 0);
          null_flat[size] = *s;
        }
      }
      reader.terminate(5s);
    }

    // c) recorder
    std::map<std::size_t, double> rec_rate;
    std::map<std::size_t, Step> rec_flat;
    std::optional<Step> at20k;
    std::string recorder_log;
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> writers_table;  // guid -> samples, gaps
    std::uint64_t storage_dropped = 0;  // the recorder's meta dropped_samples (buffer full)
    if (part("recorder")) {
      const int domain = o_.domain + 1;
      const std::string config = dir_ + "/recorder.yaml";
      test::write_file(config, "service: {name: bench-recorder, log_level: info}\n" + dds_yaml(o_, domain) +
                                   "recorder:\n  file: recording.db\n  allow: [{topic: " + kTopic +
                                   ", type: \"*\"}]\n" +
                                   (o_.recorder_keys.empty() ? "" : "  " + o_.recorder_keys + "\n"));
      recorder_log = dir_ + "/recorder.log";
      test::Process rec({o_.binary_dir + "/shipauto-recorder", "--config", config}, recorder_log);
      consumer_pid_ = rec.pid();
      RecordingProbe probe(dir_ + "/recording.db");
      const auto t0 = Clock::now();
      while (!probe.open() && rec.running() && seconds_since(t0) < 10) std::this_thread::sleep_for(20ms);
      if (!rec.running()) {
        std::printf("shipauto-recorder did not start:\n%s\n", rec.log().c_str());
        return 2;
      }
      shipauto::dds::Participant p(parse_dds(dds_yaml(o_, domain), config), "bench-writer");
      std::printf("\nc) shipauto-recorder (another process, domain %d, %s)\n", domain, config.c_str());
      for (std::size_t size : sizes) {
        rec_rate[size] = zero_loss_rate(
            "recorder " + std::to_string(size) + " B",
            [&](double rate) -> std::optional<Step> { return recorder_step(p, probe, size, rate, o_.step_s); }, 5000,
            320000);
        if (size == 100) {
          std::printf("  check: 20 000 samples/s of 100 B for 5 s\n");
          Step s = recorder_step(p, probe, 100, 20000, o_.quick ? 3.0 : 5.0);
          report_step(s, 0);
          steps_.push_back(s);
          at20k = s;
        }
        Step flat = recorder_step(p, probe, size, 0, 2.0);
        report_step(flat, 0);
        rec_flat[size] = flat;
      }
      const auto rc = rec.terminate(30s);
      if (rc != 0) std::printf("shipauto-recorder exited with %d\n", rc ? *rc : -1);
      // The recorder's own accounting, written at stop.
      sqlite3* db = nullptr;
      if (sqlite3_open_v2((dir_ + "/recording.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_stmt* st = nullptr;
        sqlite3_prepare_v2(db, "SELECT writer_guid, samples, gaps FROM writers", -1, &st, nullptr);
        while (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
          writers_table[reinterpret_cast<const char*>(sqlite3_column_text(st, 0))] = {
              static_cast<std::uint64_t>(sqlite3_column_int64(st, 1)),
              static_cast<std::uint64_t>(sqlite3_column_int64(st, 2))};
        }
        sqlite3_finalize(st);
        st = nullptr;
        sqlite3_prepare_v2(db, "SELECT value FROM meta WHERE key = 'dropped_samples'", -1, &st, nullptr);
        if (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
          storage_dropped = static_cast<std::uint64_t>(
              std::strtoull(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), nullptr, 10));
        }
        sqlite3_finalize(st);
      }
      sqlite3_close(db);
    }

    // Cross-check the per-step counts against the recorder's `writers` table.
    // A sample the recorder received but its storage dropped (buffer full, counted in
    // meta dropped_samples) is in the writers table's count but not in the file, and shows
    // in the file as a gap, or not at all when it was at either end of the writer's run.
    // So: a step whose rows and gaps match the table agrees; one with fewer rows than the
    // table received is explained by storage drops, and all such differences must add up to
    // dropped_samples exactly (those steps lost samples: they failed anyway); anything else
    // (more rows than received, or a lossless step that disagrees) is a mismatch.
    int mismatches = 0;
    std::uint64_t explained = 0;
    std::vector<std::string> explained_steps;
    std::vector<Step> checked = steps_;
    for (const auto& kv : rec_flat) checked.push_back(kv.second);  // the flat-out steps too
    for (auto& s : checked) {
      if (s.consumer != "recorder" || s.guid.empty()) continue;
      auto it = writers_table.find(s.guid);
      const std::uint64_t samples = it == writers_table.end() ? 0 : it->second.first;
      const std::uint64_t gaps = it == writers_table.end() ? 0 : it->second.second;
      if (samples == s.received && gaps == s.gaps) continue;
      if (samples > s.received && !s.lossless()) {
        explained += samples - s.received;
        explained_steps.push_back(s.guid + " (" + std::to_string(samples - s.received) + ")");
        continue;
      }
      ++mismatches;
      std::printf("  writers table disagrees for %s: %llu samples, %llu gaps (file rows: %llu, %llu)\n", s.guid.c_str(),
                  static_cast<unsigned long long>(samples), static_cast<unsigned long long>(gaps),
                  static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.gaps));
    }
    if (explained > 0) {
      std::string list;
      for (const auto& e : explained_steps) list += (list.empty() ? "" : ", ") + e;
      if (explained == storage_dropped) {
        std::printf(
            "  writers table: %llu received sample(s) not in the file, all dropped by the recorder's storage "
            "(dropped_samples %llu): %s\n",
            static_cast<unsigned long long>(explained), static_cast<unsigned long long>(storage_dropped), list.c_str());
      } else {
        ++mismatches;
        std::printf(
            "  writers table disagrees: %llu received sample(s) not in the file, but dropped_samples is %llu: "
            "%s\n",
            static_cast<unsigned long long>(explained), static_cast<unsigned long long>(storage_dropped), list.c_str());
      }
    }

    std::printf(
        "\nResult (%u cores, load average now %s; zero-loss rates found by stepping the offered rate, %.1f s "
        "per step)\n\n",
        hc, load_average().c_str(), o_.step_s);
    std::printf(
        "| payload | storage alone | null reader, zero loss | recorder, zero loss | recorder / min(null, "
        "storage) | flat out: null reader / recorder delivered (lost) |\n");
    std::printf("|---|---|---|---|---|---|\n");
    bool ratio_ok = true;
    for (std::size_t size : sizes) {
      const double st = storage.count(size) ? storage.at(size).rate() : 0;
      const double ref = st > 0 && null_rate[size] > 0 ? std::min(st, null_rate[size]) : std::max(st, null_rate[size]);
      const double ratio = ref > 0 ? rec_rate[size] / ref : 0;
      ratio_ok = ratio_ok && ratio >= 0.8;
      const Step& nf = null_flat[size];
      const Step& rf = rec_flat[size];
      std::printf(
          "| %zu B | %.0f/s, %.1f MB/s | %.0f/s, %.1f MB/s | %.0f/s, %.1f MB/s | %.2f | %.0f/s (%lld) / %.0f/s "
          "(%lld) |\n",
          size, st, st * size / 1e6, null_rate[size], null_rate[size] * size / 1e6, rec_rate[size],
          rec_rate[size] * size / 1e6, ratio, nf.delivered(),
          static_cast<long long>(nf.written) - static_cast<long long>(nf.received), rf.delivered(),
          static_cast<long long>(rf.written) - static_cast<long long>(rf.received));
    }
    // Where the CPU goes (user + system time of each process over the step / samples written).
    for (std::size_t size : sizes) {
      auto cpu = [&](const std::string& what, double Step::*field) {
        auto it = best_.find(what + " " + std::to_string(size) + " B");
        return it == best_.end() || it->second.written == 0 ? 0.0 : it->second.*field / it->second.written * 1e6;
      };
      std::printf(
          "%sCPU per sample at the highest zero-loss step, %zu B: null reader %.1f us (writer %.1f us), "
          "recorder %.1f us (writer %.1f us)\n",
          size == sizes.front() ? "\n" : "", size, cpu("null reader", &Step::consumer_cpu_s),
          cpu("null reader", &Step::writer_cpu_s), cpu("recorder", &Step::consumer_cpu_s),
          cpu("recorder", &Step::writer_cpu_s));
    }
    const bool at20k_ok = at20k && at20k->passed() && mismatches == 0;
    const char* verdict = at20k_ok                   ? "zero loss"
                          : at20k && at20k->passed() ? "zero loss in the step, but the writers table disagrees (above)"
                          : at20k && at20k->lossless() ? "nothing lost, but the rate was not held (see the step)"
                                                       : "LOSS";
    std::printf("\nrecorder at 20 000 samples/s of 100 B: %s (%llu written, %llu stored, %llu gaps)\n", verdict,
                at20k ? static_cast<unsigned long long>(at20k->written) : 0ull,
                at20k ? static_cast<unsigned long long>(at20k->received) : 0ull,
                at20k ? static_cast<unsigned long long>(at20k->gaps) : 0ull);
    std::printf("recorder's writers table: %zu writers, %s the counts from the file's rows\n", writers_table.size(),
                mismatches == 0 ? "agrees with" : "DISAGREES with");
    const bool ok = ratio_ok && at20k_ok;
    std::printf(
        "goal (recorder >= 0.8 x min(null reader, storage) for 100 B and 4 KiB; zero loss at 20 000/s of "
        "100 B): %s\n",
        ok ? "met" : "NOT met");
    if (!o_.keep) {
      std::error_code ec;
      std::filesystem::remove_all(dir_, ec);
    } else {
      std::printf("kept %s\n", dir_.c_str());
    }
    return ok ? 0 : 1;
  }

  std::string self_;

 private:
  Options o_;
  std::string dir_;
  std::vector<Step> steps_;
  std::map<std::string, Step> best_;  // per search: the passing step at the highest rate
  pid_t consumer_pid_ = -1;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--null-reader") return null_reader_main(argv[2]);
  Options o;
  std::vector<std::string> transports;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--domain") {
      o.domain = std::stoi(value());
    } else if (a == "--step-s") {
      o.step_s = std::stod(value());
    } else if (a == "--writer-depth") {
      o.writer_depth = std::stoi(value());
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--recorder-key") {
      o.recorder_keys += (o.recorder_keys.empty() ? "" : "\n  ") + value();
    } else if (a == "--rates") {
      std::istringstream in(value());
      std::string r;
      while (std::getline(in, r, ',')) o.rates.push_back(std::stod(r));
    } else if (a == "--only") {
      o.only = value();
    } else if (a == "--size") {
      o.sizes = {static_cast<std::size_t>(std::stoul(value()))};
    } else if (a == "--keep") {
      o.keep = true;
    } else if (a == "--shm-segment-mb") {
      transports.push_back("shm_segment_mb: " + value());
    } else if (a == "--shm-queue") {
      transports.push_back("shm_port_queue_capacity: " + value());
    } else if (a == "--udp-buffer-kb") {
      const std::string v = value();
      transports.push_back("udp_send_buffer_kb: " + v);
      transports.push_back("udp_receive_buffer_kb: " + v);
    } else if (a == "--no-shm") {
      transports.push_back("shm: false");
    } else {
      std::fprintf(stderr,
                   "usage: %s [--domain N] [--step-s S] [--writer-depth D] [--quick] [--keep] [--only PART] "
                   "[--size BYTES] [--rates R1,R2] [--shm-segment-mb X] [--shm-queue N] [--udp-buffer-kb K] "
                   "[--no-shm] [--recorder-key 'key: value']\n",
                   argv[0]);
      return 2;
    }
  }
  for (const auto& t : transports) o.transports += (o.transports.empty() ? "" : ", ") + t;
  spdlog::set_level(spdlog::level::warn);
  o.binary_dir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  Bench bench(o);
  bench.self_ = std::filesystem::canonical("/proc/self/exe").string();
  try {
    return bench.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_recorder_throughput: %s\n", e.what());
    return 2;
  }
}
