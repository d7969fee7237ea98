#pragma once

#include <atomic>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <functional>
#include <string>

namespace shipauto::dds {

namespace fdds = eprosima::fastdds::dds;

// What a reader has seen, counted from its listener (Fast DDS threads) and read by the
// service's loop.
struct ReaderCounters {
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> samples_lost{0};
  std::atomic<std::uint64_t> samples_rejected{0};
  std::atomic<int> matched_writers{0};
  std::atomic<int> alive_writers{0};
  std::atomic<std::uint64_t> liveliness_lost{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
};

// A reader's listener: it only counts and wakes the loop (docs/ARCHITECTURE.md "Runtime":
// listener callbacks only hand work to the loop), and logs matches and QoS problems.
class ReaderListener : public fdds::DataReaderListener {
 public:
  ReaderListener(std::string topic, std::function<void()> wake) : topic_(std::move(topic)), wake_(std::move(wake)) {}

  const ReaderCounters& counters() const { return counters_; }

  void on_data_available(fdds::DataReader*) override;
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override;
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) override;
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) override;
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& status) override;
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override;
  void on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& status) override;

 private:
  void wake() const {
    if (wake_) wake_();
  }
  std::string topic_;
  std::function<void()> wake_;
  ReaderCounters counters_;
};

struct WriterCounters {
  std::atomic<int> matched_readers{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
};

class WriterListener : public fdds::DataWriterListener {
 public:
  explicit WriterListener(std::string topic) : topic_(std::move(topic)) {}
  const WriterCounters& counters() const { return counters_; }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override;
  void on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& status) override;
  void on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& status) override;

 private:
  std::string topic_;
  WriterCounters counters_;
};

// Name of a QoS policy id, for incompatible-QoS log lines.
std::string qos_policy_name(std::uint32_t policy_id);

}  // namespace shipauto::dds
