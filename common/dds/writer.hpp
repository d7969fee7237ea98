#pragma once

#include <chrono>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <stdexcept>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/guarded_type.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"

namespace shipauto::dds {

// RAII DataWriter of a generated type with the topic's QoS from YAML.
template <typename PubSubType>
class Writer {
 public:
  using Sample = typename PubSubType::type;

  Writer(Participant& participant, const config::TopicSettings& settings)
      : participant_(participant), name_(settings.name), listener_(settings.name) {
    // GuardedType: a 1 MB key or a garbage payload must not throw out of Fast DDS (guarded_type.hpp).
    fdds::Topic* topic = participant.topic(settings.name, fdds::TypeSupport(new GuardedType<PubSubType>()));
    fdds::DataWriterQos qos = writer_qos(settings);
    apply_writer_settings(participant.settings(), qos);
    writer_ = participant.publisher()->create_datawriter(topic, qos, &listener_, fdds::StatusMask::all());
    if (writer_ == nullptr) throw std::runtime_error("dds: cannot create a writer on " + settings.name);
  }

  ~Writer() {
    if (writer_ != nullptr) participant_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the sample could not be written (history full, entity gone).
  bool write(const Sample& sample) {
    const bool ok = writer_->write(const_cast<Sample*>(&sample));
    ok ? ++written_ : ++failed_;
    return ok;
  }

  // Disposes the sample's instance (its key fields): readers see NOT_ALIVE_DISPOSED.
  bool dispose(const Sample& key_sample) {
    return writer_->dispose(const_cast<Sample*>(&key_sample), fdds::HANDLE_NIL) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  // Reliable writers: blocks until every matched reader has acknowledged every sample written,
  // or `timeout` passes (false). Tests wait on it instead of sleeping after a burst.
  [[nodiscard]] bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t limit(static_cast<std::int32_t>(ns / 1'000'000'000),
                                               static_cast<std::uint32_t>(ns % 1'000'000'000));
    return writer_->wait_for_acknowledgments(limit) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  std::uint64_t written() const { return written_; }
  std::uint64_t failed() const { return failed_; }
  const WriterCounters& counters() const { return listener_.counters(); }
  const std::string& topic_name() const { return name_; }

 private:
  Participant& participant_;
  std::string name_;
  WriterListener listener_;
  fdds::DataWriter* writer_ = nullptr;
  std::uint64_t written_ = 0;
  std::uint64_t failed_ = 0;
};

}  // namespace shipauto::dds
