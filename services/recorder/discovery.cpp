#include "services/recorder/discovery.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

namespace shipauto::recorder {

namespace rtps = eprosima::fastrtps::rtps;

namespace {
std::string prefix_text(const rtps::GuidPrefix_t& prefix) {
  std::ostringstream s;
  s << prefix;
  return s.str();
}
}  // namespace

std::string vendor_name(const std::string& vendor_id) {
  if (vendor_id == "01.0f") return "eProsima";
  if (vendor_id == "01.10") return "Eclipse Cyclone DDS";
  return vendor_id;
}

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  try {
    using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status != Status::DISCOVERED_PARTICIPANT && info.status != Status::CHANGED_QOS_PARTICIPANT) return;
    char vendor[8];
    std::snprintf(vendor, sizeof(vendor), "%02x.%02x", info.info.m_VendorId[0], info.info.m_VendorId[1]);
    std::lock_guard<std::mutex> lock(mutex_);
    vendors_[prefix_text(info.info.m_guid.guidPrefix)] = vendor;
  } catch (...) {
    // Never let an exception into Fast DDS's thread.
  }
}

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  try {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    DiscoveredWriter w;
    w.topic_name = info.info.topicName().to_string();
    w.type_name = info.info.typeName().to_string();
    w.keyed = info.info.topicKind() == rtps::WITH_KEY;
    w.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
    w.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
    std::ostringstream guid;
    guid << info.info.guid();
    w.guid = guid.str();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = vendors_.find(prefix_text(info.info.guid().guidPrefix));
      const std::string id = it != vendors_.end() ? it->second : "";
      w.vendor = id.empty() ? "unknown" : vendor_name(id);
      w.eprosima = id == "01.0f";
      queue_.push_back(std::move(w));
    }
    if (wake_) wake_();
  } catch (...) {
  }
}

void DiscoveryListener::onParticipantAuthentication(fdds::DomainParticipant*,
                                                    rtps::ParticipantAuthenticationInfo&& info) {
  if (!log_authentication_) return;
  try {
    std::ostringstream guid;
    guid << info.guid;
    if (info.status == rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT) {
      spdlog::warn("DDS Security: refused participant {} (authentication failed)", guid.str());
    } else {
      spdlog::info("DDS Security: participant {} authenticated", guid.str());
    }
  } catch (...) {
  }
}

std::vector<DiscoveredWriter> DiscoveryListener::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<DiscoveredWriter> out;
  out.swap(queue_);
  return out;
}

}  // namespace shipauto::recorder
