#include "services/recorder/discovery.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "common/dds/discovery_endpoint.hpp"

namespace shipauto::recorder {

namespace rtps = eprosima::fastrtps::rtps;

std::string vendor_name(const std::string& vendor_id) { return dds::vendor_name(vendor_id); }

void DiscoveryListener::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  try {
    using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    if (info.status != Status::DISCOVERED_PARTICIPANT && info.status != Status::CHANGED_QOS_PARTICIPANT) return;
    const std::string vendor = dds::vendor_id_text(info.info.m_VendorId);
    std::lock_guard<std::mutex> lock(mutex_);
    vendors_[dds::guid_prefix_text(info.info.m_guid.guidPrefix)] = vendor;
  } catch (...) {
    // Never let an exception into Fast DDS's thread.
  }
}

void DiscoveryListener::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  try {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    const dds::DiscoveredEndpoint e = dds::discovered_endpoint(info.info);
    DiscoveredWriter w;
    w.topic_name = e.topic_name;
    w.type_name = e.type_name;
    w.keyed = e.keyed;
    w.reliable = e.reliable;
    w.transient_local = e.transient_local;
    w.guid = e.guid;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = vendors_.find(e.participant);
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
