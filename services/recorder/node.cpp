#include "services/recorder/node.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "common/dds/qos.hpp"
#include "idl/idl_texts.hpp"

namespace shipauto::recorder {

namespace fdds = eprosima::fastdds::dds;

RecorderNode::RecorderNode(const RecorderConfig& config, runtime::RunLoop& loop)
    : config_(config),
      loop_(loop),
      storage_(StorageSettings{config.file, config.flush_interval_ms, config.batch_size,
                               static_cast<std::size_t>(config.max_buffer_mb * 1024 * 1024)}),
      participant_(config.common.dds, config.common.service.name) {
  storage_.set_meta("recorder", config.common.service.name);
  storage_.set_meta("domain_id", std::to_string(config.common.dds.domain_id));
  for (const auto& topic : config.topics) {
    auto t = std::make_unique<TopicReader>();
    t->topic = topic;
    const auto& idl = idl::idl_texts();
    auto idl_it = idl.find(topic.type_name);
    t->topic_id = storage_.add_topic(topic.settings.name, topic.type_name, topic.keyed,
                                     dds::describe(topic.settings), idl_it != idl.end() ? idl_it->second : "");
    fdds::Topic* dds_topic =
        participant_.topic(topic.settings.name, fdds::TypeSupport(new RawType(topic.type_name, topic.keyed)));
    fdds::DataReaderQos qos = dds::reader_qos(topic.settings);
    qos.data_sharing().off();  // never slow a writer down (ARCHITECTURE.md "QoS")
    t->listener = std::make_unique<dds::ReaderListener>(topic.settings.name, [&loop] { loop.wake(); });
    t->reader = participant_.subscriber()->create_datareader(dds_topic, qos, t->listener.get(),
                                                            fdds::StatusMask::all());
    if (t->reader == nullptr) throw std::runtime_error("cannot create a reader on " + topic.settings.name);
    spdlog::info("recording {} ({}, {})", topic.settings.name, topic.type_name, dds::describe(topic.settings));
    readers_.push_back(std::move(t));
  }
  spdlog::info("recording {} topic(s) into {} (flush every {} ms or {} samples, buffer limit {} MiB)",
               readers_.size(), config.file, config.flush_interval_ms, config.batch_size, config.max_buffer_mb);
}

RecorderNode::~RecorderNode() {
  for (auto& t : readers_) {
    if (t->reader != nullptr) participant_.subscriber()->delete_datareader(t->reader);
  }
}

void RecorderNode::on_wake() {
  for (auto& t : readers_) take(*t);
}

void RecorderNode::take(TopicReader& t) {
  fdds::SampleInfo info;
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
    auto [it, inserted] = t.last_seq.emplace(s.writer_guid, s.sequence_number);
    if (!inserted) {
      if (s.sequence_number > it->second + 1) {
        const auto missing = static_cast<std::uint64_t>(s.sequence_number - it->second - 1);
        t.gaps += missing;
        spdlog::warn("{}: {} sample(s) missing from writer {} (sequence {} after {})", t.topic.settings.name, missing,
                     s.writer_guid, s.sequence_number, it->second);
      }
      it->second = std::max(it->second, s.sequence_number);
    }
    ++t.received;
    storage_.push(std::move(s));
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
  for (const auto& t : readers_) {
    storage_.set_meta("sequence_gaps." + t->topic.settings.name, std::to_string(t->gaps));
    spdlog::info("{}: {} sample(s) from {} writer(s), {} missing by sequence number", t->topic.settings.name,
                 t->received, t->last_seq.size(), t->gaps);
  }
  storage_.close();
  spdlog::info("recording closed: {} sample(s) stored, {} dropped, in {}", storage_.stored(), storage_.dropped(),
               config_.file);
}

std::string RecorderNode::status() const {
  std::uint64_t received = 0, gaps = 0;
  for (const auto& t : readers_) {
    received += t->received;
    gaps += t->gaps;
  }
  return fmt::format("{} sample(s) received, {} stored, {} dropped, {} missing by sequence; {:.1f} KiB buffered",
                     received, storage_.stored(), storage_.dropped(), gaps, storage_.buffered_bytes() / 1024.0);
}

}  // namespace shipauto::recorder
