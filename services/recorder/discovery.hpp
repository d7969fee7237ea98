#pragma once

#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace shipauto::recorder {

namespace fdds = eprosima::fastdds::dds;

// What the recorder needs of a remote writer, copied out of Fast DDS's discovery data
// (common/dds/discovery_endpoint.hpp, shared with `shipauto topic`) plus its vendor.
struct DiscoveredWriter {
  std::string topic_name;
  std::string type_name;
  bool keyed = false;
  bool reliable = false;
  bool transient_local = false;  // TRANSIENT_LOCAL or stronger offered
  std::string guid;              // "01.0f...|0.0.1.3", as SampleInfo's writer GUID prints
  std::string vendor;            // "eProsima", "Eclipse Cyclone DDS", or the id "xx.yy"
  bool eprosima = false;         // vendor 01.0f: it sends the key hash inline on request
};

// The recorder's participant listener: on_participant_discovery learns each remote
// participant's vendor, on_publisher_discovery queues every new writer (Fast DDS threads;
// nothing else happens there) and wakes the service loop, which takes them with take().
// Given to dds::Participant(settings, name, extra) when common/dds has that constructor
// (its ParticipantWatch forwards the discovery callbacks); until then RecorderNode
// installs it with DomainParticipant::set_listener, replacing the watch, and this class
// also logs authentication results (log_authentication(true)).
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::function<void()> wake) : wake_(std::move(wake)) {}

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;

  void log_authentication(bool on) { log_authentication_ = on; }
  // The writers discovered since the last call, in discovery order.
  std::vector<DiscoveredWriter> take();

 private:
  std::function<void()> wake_;
  bool log_authentication_ = false;
  std::mutex mutex_;
  std::map<std::string, std::string> vendors_;  // participant GUID prefix -> vendor id "01.0f"
  std::vector<DiscoveredWriter> queue_;
};

// "eProsima" for 01.0f, "Eclipse Cyclone DDS" for 01.10, else the id as hex (dds::vendor_name).
std::string vendor_name(const std::string& vendor_id);

}  // namespace shipauto::recorder
