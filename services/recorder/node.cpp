#include "services/recorder/node.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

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
  storage_.set_meta("recorder", config.common.service.name);
  storage_.set_meta("domain_id", std::to_string(config.common.dds.domain_id));
  std::string rules;
  for (const auto& a : config.allow) rules += fmt::format("{}{}/{}", rules.empty() ? "" : ", ", a.topic, a.type);
  std::string blocked;
  for (const auto& b : config.block) blocked += fmt::format("{}{}/{}", blocked.empty() ? "" : ", ", b.topic, b.type);
  spdlog::info("recording topic(s) into {} as writers are discovered: topic/type {}{} (flush every {} ms or {} "
               "samples, buffer limit {} MiB{}{})", config.file, rules, blocked.empty() ? "" : ", except " + blocked,
               config.flush_interval_ms, config.batch_size,
               config.max_buffer_mb, config.rotate_mb > 0 ? fmt::format(", rotate at {} MiB", config.rotate_mb) : "",
               config.rotate_s > 0 ? fmt::format(", rotate every {} s", config.rotate_s) : "");
}

RecorderNode::~RecorderNode() {
  for (auto& kv : readers_) {
    if (kv.second->reader != nullptr) participant_->subscriber()->delete_datareader(kv.second->reader);
  }
}

void RecorderNode::on_wake() {
  handle_discoveries();
  for (auto& kv : readers_) take(*kv.second);
}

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
    auto& ws = t.writers[w.guid];
    ws.stats = {t.topic_id, w.guid, w.vendor, offered(w.reliable, w.transient_local), ws.stats.samples,
                ws.stats.first_sequence, ws.stats.last_sequence, ws.stats.gaps};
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
    if (skipped_.insert(key).second) spdlog::debug("not recording {} ({}): no allow rule or blocked", w.topic_name, w.type_name);
    return;
  }
  for (const auto& kv : readers_) {
    if (kv.second->name == w.topic_name) {
      if (skipped_.insert(key).second) {
        spdlog::error("{}: a writer of type {} is not recorded: the topic is already recorded as {} (one type per "
                      "topic name and participant)", w.topic_name, w.type_name, kv.second->type_name);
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
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // Unlimited together (FASTDDS_NOTES: a bounded max_instances loses samples for good).
  qos.resource_limits().max_instances = 0;
  qos.resource_limits().max_samples_per_instance = 0;
  qos.resource_limits().max_samples = 0;
  qos.resource_limits().allocated_samples = std::min(depth, 100);
  qos.data_sharing().off();  // never slow a writer down (ARCHITECTURE.md "QoS")
  // The key hash inline gives real instance handles; Cyclone ignores readers asking for it.
  qos.expects_inline_qos(inline_key);

  const auto& idl = idl::idl_texts();
  auto idl_it = idl.find(t->type_name);
  const std::string described = dds::describe(settings);
  t->topic_id = storage_.add_topic(t->name, t->type_name, t->keyed, described,
                                   idl_it != idl.end() ? idl_it->second : "");
  auto& ws = t->writers[w.guid];
  ws.stats.topic_id = t->topic_id;
  ws.stats.writer_guid = w.guid;
  ws.stats.vendor = w.vendor;
  ws.stats.qos = offered(w.reliable, w.transient_local);
  t->listener = std::make_unique<dds::ReaderListener>(t->name, [this] { loop_.wake(); });
  t->reader = participant_->subscriber()->create_datareader(topic, qos, t->listener.get(), fdds::StatusMask::all());
  if (t->reader == nullptr) throw std::runtime_error("cannot create a reader on " + t->name);
  spdlog::info("recording {} ({}, {}, {}{}; first writer {} from {} offers {})", t->name, t->type_name,
               t->keyed ? "keyed" : "keyless", described, inline_key ? ", inline key hash" : "", w.guid, w.vendor,
               ws.stats.qos);
  readers_.emplace(key, std::move(t));
}

void RecorderNode::take(TopicReader& t) {
  fdds::SampleInfo info;
  // Samples come instance by instance, not in sequence order: gaps are counted over the
  // sorted batch (everything received so far is in it).
  std::vector<std::pair<std::string, std::int64_t>> seen;
  while (t.reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    RecordedSample s;
    s.topic_id = t.topic_id;
    std::ostringstream guid;
    guid << info.sample_identity.writer_guid();
    s.writer_guid = guid.str();
    s.sequence_number = info.sample_identity.sequence_number().to64long();
    s.source_timestamp_ns = info.source_timestamp.to_ns();
    s.reception_timestamp_ns = info.reception_timestamp.to_ns();
    if (info.instance_handle.isDefined()) {
      const auto* h = static_cast<const std::uint8_t*>(info.instance_handle.value);
      s.instance_handle.assign(h, h + 16);
    }
    s.payload = std::move(scratch_.payload);
    scratch_.payload.clear();
    seen.emplace_back(s.writer_guid, s.sequence_number);
    ++t.received;
    storage_.push(std::move(s));
  }
  std::sort(seen.begin(), seen.end());
  for (const auto& [guid, seq] : seen) {
    auto& w = t.writers[guid];
    if (w.stats.writer_guid.empty()) {
      w.stats.topic_id = t.topic_id;
      w.stats.writer_guid = guid;
    }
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
      spdlog::warn("{}: {} sample(s) missing from writer {} (sequence {} after {})", t.name, missing, guid, seq,
                   w.stats.last_sequence);
    } else if (seq < w.stats.last_sequence && w.stats.gaps > 0) {
      // A late sample (best effort, out of order) fills a gap counted before.
      --w.stats.gaps;
      --t.gaps;
    }
    w.stats.last_sequence = std::max(w.stats.last_sequence, seq);
  }
}

void RecorderNode::on_tick() {
  const std::string failure = storage_.failure();
  if (!failure.empty()) {
    spdlog::critical("recording failed: {}", failure);
    loop_.request_stop("storage failure", true);
  }
}

void RecorderNode::on_stop() {
  if (stopped_) return;
  stopped_ = true;
  on_wake();  // what is already in the readers' histories
  std::vector<WriterStats> writers;
  std::uint64_t gaps = 0;
  for (const auto& kv : readers_) {
    const auto& t = *kv.second;
    storage_.set_meta("sequence_gaps." + t.name, std::to_string(t.gaps));
    gaps += t.gaps;
    std::size_t with_samples = 0;
    for (const auto& w : t.writers) {
      writers.push_back(w.second.stats);
      if (w.second.seen) ++with_samples;
    }
    spdlog::info("{}: {} sample(s) from {} writer(s), {} missing by sequence number", t.name, t.received,
                 with_samples, t.gaps);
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
  return fmt::format("{} topic(s), {} sample(s) received, {} stored, {} dropped, {} missing by sequence; {:.1f} KiB buffered",
                     readers_.size(), received, storage_.stored(), storage_.dropped(), gaps,
                     storage_.buffered_bytes() / 1024.0);
}

}  // namespace shipauto::recorder
