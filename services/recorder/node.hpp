#pragma once

#include <fastdds/rtps/common/Guid.h>

#include <atomic>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <map>
#include <memory>
#include <mutex>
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
// Samples are taken in the reader's listener, on Fast DDS's receive thread (as a null
// reader would): no wake of the service loop and no hand-over of the reader's lock
// between two threads per sample, which cost more CPU than everything else the recorder
// does per sample. The loop only creates readers, and takes what a listener might have
// left (every tick) and what is left at stop.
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
    // Set before the reader exists, then constant.
    std::string name, type_name;
    bool keyed = false;
    bool reliable = false;
    bool transient_local = false;
    std::int64_t topic_id = 0;
    std::unique_ptr<dds::ReaderListener> listener;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> gaps{0};  // samples missing between sequence numbers
    // The listener (receive threads) and the loop: a leaf lock, never held while calling
    // into the DataReader (Fast DDS calls the listener with the reader's own lock held).
    std::mutex mutex;
    std::atomic<bool> closing{false};  // at stop: take() queues nothing more
    // One thread at a time takes from the reader (see take()); `missed`: another one wanted to.
    std::atomic<bool> taking{false};
    std::atomic<bool> missed{false};
    std::map<std::string, WriterState> writers;  // by writer GUID text
    // The GUID formatted once per writer, not per sample: GUID -> writers entry.
    std::map<eprosima::fastrtps::rtps::GUID_t, WriterState*> by_guid;
    std::vector<std::pair<WriterState*, std::int64_t>> seen;  // scratch of account()
  };
  void handle_discoveries();
  void subscribe(const DiscoveredWriter& w);
  // Takes everything in t's reader and queues it for the storage (any thread; the caller
  // holds no lock of t). Never blocks on another taker: if one is busy it takes again for
  // this caller before it lets go.
  void take(TopicReader& t, eprosima::fastdds::dds::DataReader* reader);
  void take_batch(TopicReader& t, eprosima::fastdds::dds::DataReader* reader);              // t.taking held
  WriterState& writer_state(TopicReader& t, const eprosima::fastrtps::rtps::GUID_t& guid);  // t.mutex held

  RecorderConfig config_;
  runtime::RunLoop& loop_;
  Storage storage_;
  DiscoveryListener discovery_;  // outlives participant_
  std::unique_ptr<dds::Participant> participant_;
  std::map<std::string, std::unique_ptr<TopicReader>> readers_;  // by "topic\ntype"
  std::map<std::string, bool> type_keyed_;                       // registered type names
  std::set<std::string> skipped_;                                // logged once
  bool stopped_ = false;
};

}  // namespace shipauto::recorder
