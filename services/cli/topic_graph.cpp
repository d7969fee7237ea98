#include "services/cli/topic_graph.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

namespace shipauto::cli {

namespace rtps = eprosima::fastrtps::rtps;

TopicGraph::TopicGraph(std::function<void()> on_change)
    : on_change_(std::move(on_change)), last_change_(std::chrono::steady_clock::now()) {}

void TopicGraph::changed() {
  last_change_ = std::chrono::steady_clock::now();
  cv_.notify_all();
}

void TopicGraph::on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) {
  try {
    using Status = rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
        const std::string prefix = dds::guid_prefix_text(info.info.m_guid.guidPrefix);
        for (auto it = endpoints_.begin(); it != endpoints_.end();) {
          it = it->second.endpoint.participant == prefix ? endpoints_.erase(it) : std::next(it);
        }
      }
      // A new participant's endpoints follow (EDP): its discovery restarts the quiet time too.
      changed();
    }
    if (on_change_) on_change_();
  } catch (...) {
    // Never let an exception into Fast DDS's thread.
  }
}

void TopicGraph::on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) {
  try {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dds::DiscoveredEndpoint e = dds::discovered_endpoint(info.info);
      if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
        endpoints_.erase(e.guid);
      } else {
        auto& entry = endpoints_[e.guid];
        if (entry.order == 0) entry.order = ++order_;
        entry.writer = true;
        entry.endpoint = std::move(e);
      }
      changed();
    }
    if (on_change_) on_change_();
  } catch (...) {
  }
}

void TopicGraph::on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) {
  try {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      dds::DiscoveredEndpoint e = dds::discovered_endpoint(info.info);
      if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
        endpoints_.erase(e.guid);
      } else {
        auto& entry = endpoints_[e.guid];
        if (entry.order == 0) entry.order = ++order_;
        entry.writer = false;
        entry.endpoint = std::move(e);
      }
      changed();
    }
    if (on_change_) on_change_();
  } catch (...) {
  }
}

void TopicGraph::ignore_participant(const std::string& guid_prefix) {
  std::lock_guard<std::mutex> lock(mutex_);
  own_prefix_ = guid_prefix;
}

bool TopicGraph::wait_settled(std::chrono::steady_clock::duration quiet, std::chrono::steady_clock::duration max_wait) {
  const auto deadline = std::chrono::steady_clock::now() + max_wait;
  std::unique_lock<std::mutex> lock(mutex_);
  while (!interrupted_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_change_ >= quiet) return true;
    if (now >= deadline) return false;
    cv_.wait_until(lock, std::min(last_change_ + quiet, deadline));
  }
  return false;
}

void TopicGraph::interrupt() {
  std::lock_guard<std::mutex> lock(mutex_);
  interrupted_ = true;
  cv_.notify_all();
}

std::vector<TopicSummary> TopicGraph::summary() const {
  std::map<std::pair<std::string, std::string>, TopicSummary> topics;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [guid, entry] : endpoints_) {
      const auto& e = entry.endpoint;
      if (!own_prefix_.empty() && e.participant == own_prefix_) continue;
      auto& t = topics[{e.topic_name, e.type_name}];
      t.name = e.topic_name;
      t.type = e.type_name;
      ++(entry.writer ? t.writers : t.readers);
    }
  }
  std::vector<TopicSummary> out;
  out.reserve(topics.size());
  for (auto& [key, t] : topics) out.push_back(std::move(t));
  return out;
}

std::optional<dds::DiscoveredEndpoint> TopicGraph::writer_of(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Entry* first = nullptr;
  for (const auto& [guid, entry] : endpoints_) {
    if (!entry.writer || entry.endpoint.topic_name != topic) continue;
    if (!own_prefix_.empty() && entry.endpoint.participant == own_prefix_) continue;
    if (first == nullptr || entry.order < first->order) first = &entry;
  }
  if (first == nullptr) return std::nullopt;
  return first->endpoint;
}

std::string format_topic_list(const std::vector<TopicSummary>& topics) {
  std::size_t name_width = 0, type_width = 0;
  for (const auto& t : topics) {
    name_width = std::max(name_width, t.name.size());
    type_width = std::max(type_width, t.type.size());
  }
  std::ostringstream out;
  for (const auto& t : topics) {
    out << t.name << std::string(name_width - t.name.size() + 2, ' ') << t.type
        << std::string(type_width - t.type.size() + 2, ' ') << "writers " << t.writers << "  readers " << t.readers
        << '\n';
  }
  return out.str();
}

std::string format_topic_list_json(const std::vector<TopicSummary>& topics) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& t : topics) {
    j.push_back({{"name", t.name}, {"type", t.type}, {"writers", t.writers}, {"readers", t.readers}});
  }
  return j.dump();
}

}  // namespace shipauto::cli
