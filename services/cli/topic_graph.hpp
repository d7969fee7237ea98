#pragma once

#include <chrono>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/discovery_endpoint.hpp"

namespace shipauto::cli {

namespace fdds = eprosima::fastdds::dds;

// One line of `shipauto topic list`: a topic name with one type and how many writers and
// readers of the domain use that pair (a name used with two types gives two lines).
struct TopicSummary {
  std::string name;
  std::string type;
  int writers = 0;
  int readers = 0;
};

// The endpoints of a domain as Fast DDS's discovery reports them to a participant's listener
// (on_publisher_discovery / on_subscriber_discovery, added, changed and removed; a removed or
// dropped participant takes its endpoints with it). Callbacks come on Fast DDS's threads:
// everything is under one mutex. Given to dds::Participant(settings, name, &graph).
class TopicGraph : public fdds::DomainParticipantListener {
 public:
  // `on_change` (optional) is called on Fast DDS's thread after every change (to wake a loop).
  explicit TopicGraph(std::function<void()> on_change = {});

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

  // Endpoints of this participant (our own, a GUID prefix as dds::guid_prefix_text prints
  // it) are never counted; set once the participant exists (callbacks may come earlier:
  // the filter applies when reading).
  void ignore_participant(const std::string& guid_prefix);

  // Waits until nothing has changed (no endpoint or participant added, changed or removed)
  // for `quiet`, or `max_wait` passed since the call, or interrupt() was called. True when
  // it settled (quiet reached), false on timeout or interrupt.
  bool wait_settled(std::chrono::steady_clock::duration quiet, std::chrono::steady_clock::duration max_wait);
  // Ends a wait_settled() at once (from a signal thread).
  void interrupt();

  // Per (topic, type), sorted by name then type; remote endpoints only.
  std::vector<TopicSummary> summary() const;
  // A remote writer of `topic` (the first discovered that is still there), if any.
  std::optional<dds::DiscoveredEndpoint> writer_of(const std::string& topic) const;

 private:
  void changed();  // under mutex_

  std::function<void()> on_change_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::chrono::steady_clock::time_point last_change_;
  bool interrupted_ = false;
  std::string own_prefix_;
  std::uint64_t order_ = 0;  // discovery order, for writer_of()
  struct Entry {
    dds::DiscoveredEndpoint endpoint;
    bool writer = false;
    std::uint64_t order = 0;
  };
  std::map<std::string, Entry> endpoints_;  // by GUID
};

// `topic list` output: one line per entry, columns aligned,
// `StabilityStatus  shipauto::StabilityStatus  writers 1  readers 2`; empty for none.
std::string format_topic_list(const std::vector<TopicSummary>& topics);
// `topic list --json`: [{"name", "type", "writers", "readers"}, ...] on one line.
std::string format_topic_list_json(const std::vector<TopicSummary>& topics);

}  // namespace shipauto::cli
