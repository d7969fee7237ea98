#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <memory>
#include <stdexcept>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/guarded_type.hpp"
#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"

namespace shipauto::dds {

// When Fast DDS's receive thread got the sample (system clock, ns since the epoch, as
// utc_now_ns()): the start of a service's processing time (runtime::ProcessingTime).
inline std::int64_t reception_ns(const fdds::SampleInfo& info) { return info.reception_timestamp.to_ns(); }

// RAII DataReader of a generated type. The listener wakes the service loop; the loop
// calls take() to process the samples on its own thread.
template <typename PubSubType>
class Reader {
 public:
  using Sample = typename PubSubType::type;

  Reader(Participant& participant, const config::TopicSettings& settings, std::function<void()> wake)
      : Reader(participant, settings, std::move(wake), reader_qos(settings)) {}

  Reader(Participant& participant, const config::TopicSettings& settings, std::function<void()> wake,
         const fdds::DataReaderQos& qos)
      : participant_(participant), name_(settings.name), listener_(settings.name, std::move(wake)) {
    // GuardedType: a 1 MB key or a garbage payload must not throw out of Fast DDS (guarded_type.hpp).
    fdds::Topic* topic = participant.topic(settings.name, fdds::TypeSupport(new GuardedType<PubSubType>()));
    reader_ = participant.subscriber()->create_datareader(topic, qos, &listener_, fdds::StatusMask::all());
    if (reader_ == nullptr) throw std::runtime_error("dds: cannot create a reader on " + settings.name);
  }

  ~Reader() {
    if (reader_ != nullptr) participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Calls on_sample(const Sample&, const fdds::SampleInfo&) for every valid sample
  // available now; returns how many.
  template <typename F>
  std::size_t take(F&& on_sample) {
    std::size_t n = 0;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      on_sample(static_cast<const Sample&>(sample_), info);
      ++n;
    }
    return n;
  }

  // As take(on_sample), and calls on_not_alive(const fdds::SampleInfo&) for every
  // instance-state notification (disposed, or no writers left); its instance_handle is the one
  // of that instance's samples (Fast DDS 2.9.1 does not support get_key_value()).
  template <typename F, typename G>
  std::size_t take(F&& on_sample, G&& on_not_alive) {
    std::size_t n = 0;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        on_not_alive(static_cast<const fdds::SampleInfo&>(info));
        continue;
      }
      on_sample(static_cast<const Sample&>(sample_), info);
      ++n;
    }
    return n;
  }

  const ReaderCounters& counters() const { return listener_.counters(); }
  const std::string& topic_name() const { return name_; }

 private:
  Participant& participant_;
  std::string name_;
  ReaderListener listener_;
  fdds::DataReader* reader_ = nullptr;
  Sample sample_;
};

}  // namespace shipauto::dds
