#include "services/recorder/node.hpp"

#include <fmt/format.h>
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <functional>
#include <sstream>
#include <thread>

#include "common/dds/qos.hpp"
#include "idl/idl_texts.hpp"

namespace shipauto::recorder {

namespace fdds = eprosima::fastdds::dds;

namespace {

StorageSettings storage_settings(const RecorderConfig& c) {
  StorageSettings s;
  s.file = c.file;
  s.flush_interval_ms = c.flush_interval_ms;
  s.batch_size = c.batch_size;
  s.max_buffer_bytes = static_cast<std::size_t>(c.max_buffer_mb * 1024 * 1024);
  s.rotate_bytes = static_cast<std::uint64_t>(c.rotate_mb * 1024 * 1024);
  s.rotate_s = c.rotate_s;
  s.on_rotate = [](const std::string& closed, const std::string& opened) {
    spdlog::info("recording rotated: {} closed, now recording into {}", closed, opened);
  };
  return s;
}

// The common listener (matches, liveliness and QoS problems logged; those wake the loop)
// that takes the samples itself, on the thread that delivers them.
class TakingListener : public dds::ReaderListener {
 public:
  TakingListener(std::string topic, std::function<void()> wake, std::function<void(fdds::DataReader*)> on_data)
      : dds::ReaderListener(std::move(topic), std::move(wake)), on_data_(std::move(on_data)) {}
  void on_data_available(fdds::DataReader* reader) override { on_data_(reader); }

 private:
  std::function<void(fdds::DataReader*)> on_data_;
};

std::string offered(bool reliable, bool transient_local) {
  return std::string(reliable ? "RELIABLE" : "BEST_EFFORT") + ", " + (transient_local ? "TRANSIENT_LOCAL" : "VOLATILE");
}

}  // namespace

RecorderNode::RecorderNode(const RecorderConfig& config, runtime::RunLoop& loop)
    : config_(config),
      loop_(loop),
      storage_(storage_settings(config)),
      discovery_([&loop] { loop.wake(); }),
      // The participant forwards discovery to discovery_ from its creation on.
      participant_(std::make_unique<dds::Participant>(config.common.dds, config.common.service.name, &discovery_)) {
  // Payloads are allocated on the receive threads and freed a batch at a time on the
  // storage thread; by default glibc then hands the freed heap back to the kernel, and the
  // next samples fault every page in again, on the receive thread (4 KiB samples: losses
  // at a lower rate). Keep up to about the buffer limit: memory stays bounded by it.
  const auto keep = std::min<std::size_t>(2 * static_cast<std::size_t>(config.max_buffer_mb * 1024 * 1024), 1u << 30);
  if (mallopt(M_TRIM_THRESHOLD, static_cast<int>(keep)) != 1) spdlog::debug("mallopt(M_TRIM_THRESHOLD) failed");
  storage_.set_meta("recorder", config.common.service.name);
  storage_.set_meta("domain_id", std::to_string(config.common.dds.domain_id));
  std::string rules;
  for (const auto& a : config.allow) rules += fmt::format("{}{}/{}", rules.empty() ? "" : ", ", a.topic, a.type);
  std::string blocked;
  for (const auto& b : config.block) blocked += fmt::format("{}{}/{}", blocked.empty() ? "" : ", ", b.topic, b.type);
  spdlog::info(
      "recording topic(s) into {} as writers are discovered: topic/type {}{} (flush every {} ms or {} "
      "samples, buffer limit {} MiB{}{})",
      config.file, rules, blocked.empty() ? "" : ", except " + blocked, config.flush_interval_ms, config.batch_size,
      config.max_buffer_mb, config.rotate_mb > 0 ? fmt::format(", rotate at {} MiB", config.rotate_mb) : "",
      config.rotate_s > 0 ? fmt::format(", rotate every {} s", config.rotate_s) : "");
}

RecorderNode::~RecorderNode() {
  for (auto& kv : readers_) {
    if (kv.second->reader != nullptr) participant_->subscriber()->delete_datareader(kv.second->reader);
  }
}

void RecorderNode::on_wake() { handle_discoveries(); }

void RecorderNode::handle_discoveries() {
  for (const auto& w : discovery_.take()) {
    try {
      subscribe(w);
    } catch (const std::exception& e) {
      spdlog::error("cannot record {} ({}): {}", w.topic_name, w.type_name, e.what());
    }
  }
}

void RecorderNode::subscribe(const DiscoveredWriter& w) {
  const std::string key = w.topic_name + "\n" + w.type_name;
  auto existing = readers_.find(key);
  if (existing != readers_.end()) {
    TopicReader& t = *existing->second;
    {
      std::lock_guard<std::mutex> lock(t.mutex);
      auto& ws = t.writers[w.guid];
      ws.stats = {t.topic_id,
                  w.guid,
                  w.vendor,
                  offered(w.reliable, w.transient_local),
                  ws.stats.samples,
                  ws.stats.first_sequence,
                  ws.stats.last_sequence,
                  ws.stats.gaps};
    }
    if (w.keyed != t.keyed) {
      spdlog::error("{}: writer {} is {} but the topic was first seen {}; it cannot match", t.name, w.guid,
                    w.keyed ? "keyed" : "keyless", t.keyed ? "keyed" : "keyless");
    } else if (w.transient_local && !t.transient_local) {
      spdlog::warn("{}: writer {} offers TRANSIENT_LOCAL but the reader is VOLATILE: its history is not recorded",
                   t.name, w.guid);
    } else if (w.reliable && !t.reliable) {
      spdlog::warn("{}: writer {} is RELIABLE but the reader is BEST_EFFORT", t.name, w.guid);
    }
    return;
  }
  const TopicRule* rule = config_.rule_for(w.topic_name, w.type_name);
  if (rule == nullptr) {
    if (skipped_.insert(key).second)
      spdlog::debug("not recording {} ({}): no allow rule or blocked", w.topic_name, w.type_name);
    return;
  }
  for (const auto& kv : readers_) {
    if (kv.second->name == w.topic_name) {
      if (skipped_.insert(key).second) {
        spdlog::error(
            "{}: a writer of type {} is not recorded: the topic is already recorded as {} (one type per "
            "topic name and participant)",
            w.topic_name, w.type_name, kv.second->type_name);
      }
      return;
    }
  }
  auto known = type_keyed_.find(w.type_name);
  if (known != type_keyed_.end() && known->second != w.keyed) {
    if (skipped_.insert(key).second) {
      spdlog::error("{}: type {} is {} here but {} on another topic; not recorded", w.topic_name, w.type_name,
                    w.keyed ? "keyed" : "keyless", known->second ? "keyed" : "keyless");
    }
    return;
  }

  auto t = std::make_unique<TopicReader>();
  t->name = w.topic_name;
  t->type_name = w.type_name;
  t->keyed = w.keyed;
  t->reliable = w.reliable && rule->reliability != "best_effort";
  t->transient_local = w.transient_local && rule->durability != "volatile";
  const int depth = rule->depth > 0 ? rule->depth : config_.depth;
  const bool inline_key = w.keyed && w.eprosima;

  config::TopicSettings settings;
  settings.name = t->name;
  settings.reliability = t->reliable ? config::Reliability::kReliable : config::Reliability::kBestEffort;
  settings.durability = t->transient_local ? config::Durability::kTransientLocal : config::Durability::kVolatile;
  settings.depth = depth;

  fdds::Topic* topic = participant_->topic(t->name, fdds::TypeSupport(new RawType(t->type_name, t->keyed)));
  type_keyed_[t->type_name] = t->keyed;
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = t->reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = t->transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  set_raw_history(qos, depth);
  // The key hash inline gives real instance handles; Cyclone ignores readers asking for it.
  qos.expects_inline_qos(inline_key);

  const auto& idl = idl::idl_texts();
  auto idl_it = idl.find(t->type_name);
  const std::string described = dds::describe(settings);
  t->topic_id =
      storage_.add_topic(t->name, t->type_name, t->keyed, described, idl_it != idl.end() ? idl_it->second : "");
  auto& ws = t->writers[w.guid];
  ws.stats.topic_id = t->topic_id;
  ws.stats.writer_guid = w.guid;
  ws.stats.vendor = w.vendor;
  ws.stats.qos = offered(w.reliable, w.transient_local);
  TopicReader* tr = t.get();  // owned by readers_ until the reader is deleted
  t->listener = std::make_unique<TakingListener>(
      t->name, [this] { loop_.wake(); }, [this, tr](fdds::DataReader* r) { take(*tr, r); });
  t->reader = participant_->subscriber()->create_datareader(topic, qos, t->listener.get(), fdds::StatusMask::all());
  if (t->reader == nullptr) throw std::runtime_error("cannot create a reader on " + t->name);
  spdlog::info("recording {} ({}, {}, {}{}; first writer {} from {} offers {})", t->name, t->type_name,
               t->keyed ? "keyed" : "keyless", described, inline_key ? ", inline key hash" : "", w.guid, w.vendor,
               ws.stats.qos);
  readers_.emplace(key, std::move(t));
}

// Exactly one thread takes from a reader at a time, so batches are accounted and queued in
// the order they were taken: two interleaved batches of one writer would count a false gap
// (and log it) and put rows out of arrival order. Neither side may wait for the other: the
// listener runs with the reader's lock held, which the loop's take needs. So a caller that
// finds the reader busy marks it `missed` and the busy one takes once more before it lets
// go; whichever way the two race, one of them takes what arrived.
void RecorderNode::take(TopicReader& t, fdds::DataReader* reader) {
  const auto acquire = [&t] {
    bool expected = false;
    return t.taking.compare_exchange_strong(expected, true);
  };
  if (!acquire()) {
    t.missed = true;
    if (!acquire()) return;  // still busy: it sees `missed` after letting go
  }
  for (;;) {
    t.missed = false;
    if (!t.closing.load()) take_batch(t, reader);
    t.taking = false;
    if (!t.missed.load() || !acquire()) return;
  }
}

void RecorderNode::take_batch(TopicReader& t, fdds::DataReader* reader) {
  // Taken outside t.mutex (the listener runs with the reader's lock held; the loop must not
  // hold t.mutex while it waits for that lock).
  std::vector<std::pair<eprosima::fastrtps::rtps::GUID_t, RecordedSample>> batch;
  try {
    RawSample raw;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      batch.emplace_back();
      RecordedSample& s = batch.back().second;
      batch.back().first = info.sample_identity.writer_guid();
      s.topic_id = t.topic_id;
      s.sequence_number = info.sample_identity.sequence_number().to64long();
      s.source_timestamp_ns = info.source_timestamp.to_ns();
      s.reception_timestamp_ns = info.reception_timestamp.to_ns();
      if (info.instance_handle.isDefined()) {
        const auto* h = static_cast<const std::uint8_t*>(info.instance_handle.value);
        s.instance_handle.assign(h, h + 16);
      }
      s.payload = std::move(raw.payload);
      raw.payload = std::vector<std::uint8_t>();
    }
    if (!batch.empty()) {
      std::lock_guard<std::mutex> lock(t.mutex);
      // Samples come instance by instance, not in sequence order: gaps are counted over the
      // sorted batch (everything received so far is in it).
      t.seen.clear();
      for (auto& [guid, s] : batch) {
        WriterState& w = writer_state(t, guid);
        s.writer_guid = w.stats.writer_guid;
        t.seen.emplace_back(&w, s.sequence_number);
      }
      std::sort(t.seen.begin(), t.seen.end());
      for (const auto& [wp, seq] : t.seen) {
        WriterState& w = *wp;
        ++w.stats.samples;
        if (!w.seen) {
          w.seen = true;
          w.stats.first_sequence = seq;
          w.stats.last_sequence = seq;
          continue;
        }
        if (seq > w.stats.last_sequence + 1) {
          const auto missing = static_cast<std::uint64_t>(seq - w.stats.last_sequence - 1);
          t.gaps += missing;
          w.stats.gaps += missing;
          spdlog::warn("{}: {} sample(s) missing from writer {} (sequence {} after {})", t.name, missing,
                       w.stats.writer_guid, seq, w.stats.last_sequence);
        } else if (seq < w.stats.last_sequence && w.stats.gaps > 0) {
          // A late sample (best effort, out of order) fills a gap counted before.
          --w.stats.gaps;
          --t.gaps;
        }
        w.stats.last_sequence = std::max(w.stats.last_sequence, seq);
      }
      t.received += batch.size();
      for (auto& entry : batch) storage_.push(std::move(entry.second));
    }
  } catch (const std::exception& e) {
    // Out of memory: what was taken is lost, and counted as missing by sequence later.
    spdlog::error("{}: cannot take samples: {}", t.name, e.what());
  }
}

RecorderNode::WriterState& RecorderNode::writer_state(TopicReader& t, const eprosima::fastrtps::rtps::GUID_t& guid) {
  auto known = t.by_guid.find(guid);
  if (known != t.by_guid.end()) return *known->second;
  std::ostringstream text;
  text << guid;
  WriterState& w = t.writers[text.str()];
  if (w.stats.writer_guid.empty()) {
    w.stats.topic_id = t.topic_id;
    w.stats.writer_guid = text.str();
  }
  t.by_guid.emplace(guid, &w);
  return w;
}

void RecorderNode::on_tick() {
  // The listeners take every sample; this only catches one a listener might have left.
  for (auto& kv : readers_) take(*kv.second, kv.second->reader);
  const std::string failure = storage_.failure();
  if (!failure.empty()) {
    spdlog::critical("recording failed: {}", failure);
    loop_.request_stop("storage failure", true);
  }
}

void RecorderNode::on_stop() {
  if (stopped_) return;
  stopped_ = true;
  handle_discoveries();
  // What is already in the readers' histories; then no listener queues anything more, so
  // the totals below match the rows.
  for (auto& kv : readers_) {
    TopicReader& t = *kv.second;
    take(t, t.reader);  // if a listener is taking, it takes once more for us
    t.closing = true;
    // A listener inside take() (on a receive thread) finishes queuing what it took.
    const auto t0 = std::chrono::steady_clock::now();
    while (t.taking.load() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2)) {
      std::this_thread::yield();
    }
  }
  std::vector<WriterStats> writers;
  std::uint64_t gaps = 0;
  for (const auto& kv : readers_) {
    auto& t = *kv.second;
    std::lock_guard<std::mutex> lock(t.mutex);
    storage_.set_meta("sequence_gaps." + t.name, std::to_string(t.gaps.load()));
    gaps += t.gaps;
    std::size_t with_samples = 0;
    for (const auto& w : t.writers) {
      writers.push_back(w.second.stats);
      if (w.second.seen) ++with_samples;
    }
    spdlog::info("{}: {} sample(s) from {} writer(s), {} missing by sequence number", t.name, t.received.load(),
                 with_samples, t.gaps.load());
  }
  storage_.set_writer_stats(writers);
  storage_.set_meta("dropped_samples", std::to_string(storage_.dropped()));
  storage_.close();  // throws the storage failure: exit code 1
  spdlog::info("recording closed: {} sample(s) stored, {} dropped by the storage, {} missing by sequence, in {}{}",
               storage_.stored(), storage_.dropped(), gaps, storage_.current_file(),
               storage_.files() > 1 ? fmt::format(" ({} files)", storage_.files()) : "");
}

std::string RecorderNode::status() const {
  std::uint64_t received = 0, gaps = 0;
  for (const auto& kv : readers_) {
    received += kv.second->received;
    gaps += kv.second->gaps;
  }
  return fmt::format(
      "{} topic(s), {} sample(s) received, {} stored, {} dropped, {} missing by sequence; {:.1f} KiB buffered",
      readers_.size(), received, storage_.stored(), storage_.dropped(), gaps, storage_.buffered_bytes() / 1024.0);
}

}  // namespace shipauto::recorder
