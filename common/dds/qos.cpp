#include "common/dds/qos.hpp"

#include <fmt/format.h>

namespace shipauto::dds {

namespace fdds = eprosima::fastdds::dds;

namespace {

template <typename Qos>
void apply(const config::TopicSettings& t, Qos& qos) {
  qos.reliability().kind = t.reliability == config::Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                                           : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = t.durability == config::Durability::kTransientLocal ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                                                                              : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = t.depth;
  qos.resource_limits().max_instances = t.max_instances;
  qos.resource_limits().max_samples_per_instance = t.depth;
  qos.resource_limits().max_samples = t.max_instances * t.depth;
  qos.resource_limits().allocated_samples = std::min(t.max_instances * t.depth, 100);
  if (t.deadline_ms > 0) qos.deadline().period = eprosima::fastrtps::Duration_t(t.deadline_ms * 1e-3);
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  if (t.liveliness_lease_ms > 0) {
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(t.liveliness_lease_ms * 1e-3);
  }
}

}  // namespace

fdds::DataWriterQos writer_qos(const config::TopicSettings& topic) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  apply(topic, qos);
  if (topic.liveliness_lease_ms > 0) {
    // Assert liveliness well inside the lease (a third of it).
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(topic.liveliness_lease_ms * 1e-3 / 3.0);
  }
  return qos;
}

void apply_writer_settings(const config::DdsSettings& dds, fdds::DataWriterQos& qos) {
  qos.reliable_writer_qos().disable_heartbeat_piggyback = !dds.heartbeat_piggyback;
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(dds.heartbeat_period_ms * 1e-3);
}

fdds::DataReaderQos reader_qos(const config::TopicSettings& topic) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  apply(topic, qos);
  return qos;
}

std::string describe(const config::TopicSettings& t) {
  std::string text =
      fmt::format("{}, {}, KEEP_LAST {}", config::to_string(t.reliability), config::to_string(t.durability), t.depth);
  if (t.deadline_ms > 0) text += fmt::format(", deadline {} ms", t.deadline_ms);
  if (t.liveliness_lease_ms > 0) text += fmt::format(", liveliness lease {} ms", t.liveliness_lease_ms);
  return text;
}

}  // namespace shipauto::dds
