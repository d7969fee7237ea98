#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <string>

#include "common/config/common_sections.hpp"

namespace shipauto::dds {

namespace fdds = eprosima::fastdds::dds;

// The DomainParticipant of one service, built from the YAML `dds:` section: domain id,
// UDP/SHM transports, interface whitelist, initial peers, discovery-server client, a short
// participant lease and DDS Security. Owns one publisher, one subscriber and the topics;
// deletes every entity it made on destruction. Throws std::runtime_error at start-up.
class Participant {
 public:
  Participant(const config::DdsSettings& settings, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers `type` once per type name and returns the topic `topic_name` (created once).
  fdds::Topic* topic(const std::string& topic_name, fdds::TypeSupport type);

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::mutex mutex_;
  int domain_id_ = 0;
};

// The participant QoS the settings describe (exposed for tests and tools).
fdds::DomainParticipantQos participant_qos(const config::DdsSettings& settings, const std::string& name);

}  // namespace shipauto::dds
