#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/participant.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/service_node.hpp"
#include "services/recorder/config.hpp"
#include "services/recorder/discovery.hpp"
#include "services/recorder/raw_type.hpp"
#include "services/recorder/storage.hpp"

namespace shipauto::recorder {

// Learns the writers of the domain from discovery, subscribes with one raw (byte-exact)
// reader per allowed (topic, type) with a QoS every such writer can match, hands each
// sample to the storage thread, and counts sequence gaps per writer.
class RecorderNode : public runtime::ServiceNode {
 public:
  RecorderNode(const RecorderConfig& config, runtime::RunLoop& loop);
  ~RecorderNode() override;

  void on_wake() override;
  void on_tick() override;
  std::chrono::nanoseconds tick_period() const override { return std::chrono::milliseconds(500); }
  void on_stop() override;
  std::string status() const override;

 private:
  struct WriterState {
    WriterStats stats;
    bool seen = false;  // a sample arrived (stats.first/last_sequence valid)
  };
  struct TopicReader {
    std::string name, type_name;
    bool keyed = false;
    bool reliable = false;
    bool transient_local = false;
    std::int64_t topic_id = 0;
    std::unique_ptr<dds::ReaderListener> listener;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::uint64_t received = 0;
    std::uint64_t gaps = 0;                   // samples missing between sequence numbers
    std::map<std::string, WriterState> writers;  // by writer GUID
  };
  void handle_discoveries();
  void subscribe(const DiscoveredWriter& w);
  void take(TopicReader& t);

  RecorderConfig config_;
  runtime::RunLoop& loop_;
  Storage storage_;
  DiscoveryListener discovery_;      // outlives participant_
  std::unique_ptr<dds::Participant> participant_;
  std::map<std::string, std::unique_ptr<TopicReader>> readers_;  // by "topic\ntype"
  std::map<std::string, bool> type_keyed_;                       // registered type names
  std::set<std::string> skipped_;                                 // logged once
  RawSample scratch_;
  bool stopped_ = false;
};

}  // namespace shipauto::recorder
