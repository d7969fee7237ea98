#include "common/dds/endpoint_status.hpp"

#include <spdlog/spdlog.h>

namespace shipauto::dds {

std::string qos_policy_name(std::uint32_t id) {
  switch (id) {
    case 2: return "DURABILITY";
    case 4: return "DEADLINE";
    case 5: return "LATENCYBUDGET";
    case 6: return "OWNERSHIP";
    case 8: return "LIVELINESS";
    case 11: return "RELIABILITY";
    case 12: return "DESTINATIONORDER";
    case 23: return "DATAREPRESENTATION";
    default: return "policy " + std::to_string(id);
  }
}

void ReaderListener::on_data_available(fdds::DataReader*) { wake(); }

void ReaderListener::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) {
  counters_.matched_writers = status.current_count;
  if (status.current_count_change > 0) {
    spdlog::info("{}: writer matched ({} now)", topic_, status.current_count);
  } else if (status.current_count_change < 0) {
    spdlog::warn("{}: writer gone ({} left)", topic_, status.current_count);
  }
  wake();
}

void ReaderListener::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& s) {
  counters_.deadline_missed = static_cast<std::uint64_t>(s.total_count);
  wake();
}

void ReaderListener::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) {
  counters_.alive_writers = s.alive_count;
  if (s.not_alive_count_change > 0) {
    counters_.liveliness_lost += static_cast<std::uint64_t>(s.not_alive_count_change);
    spdlog::warn("{}: a writer lost liveliness ({} alive)", topic_, s.alive_count);
  }
  wake();
}

void ReaderListener::on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) {
  counters_.incompatible_qos = static_cast<std::uint64_t>(s.total_count);
  spdlog::error("{}: a writer offers incompatible QoS ({}); not matched", topic_, qos_policy_name(s.last_policy_id));
}

void ReaderListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  counters_.samples_lost = static_cast<std::uint64_t>(s.total_count);
}

void ReaderListener::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& s) {
  counters_.samples_rejected = static_cast<std::uint64_t>(s.total_count);
}

void WriterListener::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  counters_.matched_readers = status.current_count;
  if (status.current_count_change > 0) {
    spdlog::info("{}: reader matched ({} now)", topic_, status.current_count);
  } else if (status.current_count_change < 0) {
    spdlog::info("{}: reader gone ({} left)", topic_, status.current_count);
  }
}

void WriterListener::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& s) {
  counters_.deadline_missed = static_cast<std::uint64_t>(s.total_count);
}

void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& s) {
  counters_.incompatible_qos = static_cast<std::uint64_t>(s.total_count);
  spdlog::error("{}: a reader requests incompatible QoS ({}); not matched", topic_, qos_policy_name(s.last_policy_id));
}

}  // namespace shipauto::dds
