#pragma once

#include <atomic>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "common/config/common_sections.hpp"

namespace shipauto::dds {

namespace fdds = eprosima::fastdds::dds;

// DDS Security refused the configured files (bad signature, wrong CA, subject not in the
// permissions): a configuration problem, exit code 2.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParticipantWatch;

// The DomainParticipant of one service, built from the YAML `dds:` section: domain id,
// UDP/SHM transports, interface whitelist, initial peers, discovery-server client, a short
// participant lease and DDS Security. Owns one publisher, one subscriber and the topics;
// deletes every entity it made on destruction. Throws std::runtime_error at start-up.
class Participant {
 public:
  // `extra` (optional, not owned, must outlive the participant) also gets the discovery and
  // authentication callbacks (the recorder learns topics from discovery); such a participant
  // is a SUPER_CLIENT of a discovery server, so that it hears of every writer.
  Participant(const config::DdsSettings& settings, const std::string& name,
              fdds::DomainParticipantListener* extra = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers `type` once per type name and returns the topic `topic_name` (created once).
  fdds::Topic* topic(const std::string& topic_name, fdds::TypeSupport type);

  fdds::DomainParticipant* get() const { return participant_; }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const config::DdsSettings& settings() const { return settings_; }
  // Remote participants that failed DDS Security authentication (Fast DDS logs nothing).
  std::uint64_t refused_participants() const;

 private:
  std::unique_ptr<ParticipantWatch> watch_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::mutex mutex_;
  int domain_id_ = 0;
  config::DdsSettings settings_;
};

// Problems with the security files that can be seen before Fast DDS reads them (missing,
// unreadable); empty when none.
std::string check_security_files(const config::SecuritySettings& security);

// The participant QoS the settings describe (exposed for tests and tools).
// `all_discovery`: with a discovery server, be a SUPER_CLIENT, to which the server forwards
// every endpoint of the domain, not only those matching our own (a recorder learning topics).
fdds::DomainParticipantQos participant_qos(const config::DdsSettings& settings, const std::string& name,
                                           bool all_discovery = false);

}  // namespace shipauto::dds
