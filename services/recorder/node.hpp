#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/participant.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/service_node.hpp"
#include "services/recorder/config.hpp"
#include "services/recorder/raw_type.hpp"
#include "services/recorder/storage.hpp"

namespace shipauto::recorder {

// Subscribes to every configured topic with raw (byte-exact) readers and hands each
// sample to the storage thread; counts sequence gaps per writer.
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
  struct TopicReader {
    RecordedTopic topic;
    std::int64_t topic_id = 0;
    std::unique_ptr<dds::ReaderListener> listener;
    eprosima::fastdds::dds::DataReader* reader = nullptr;
    std::uint64_t received = 0;
    std::uint64_t gaps = 0;                        // samples missing between sequence numbers
    std::map<std::string, std::int64_t> last_seq;  // per writer GUID
  };
  void take(TopicReader& t);

  RecorderConfig config_;
  runtime::RunLoop& loop_;
  Storage storage_;
  dds::Participant participant_;
  std::vector<std::unique_ptr<TopicReader>> readers_;
  RawSample scratch_;
  bool stopped_ = false;
};

}  // namespace shipauto::recorder
