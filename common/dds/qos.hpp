#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "common/config/common_sections.hpp"

namespace shipauto::dds {

// QoS of a topic's writer and readers from its settings (docs/ARCHITECTURE.md "QoS"):
// reliability, durability, KEEP_LAST depth, DEADLINE (offered = requested), LIVELINESS
// AUTOMATIC with the lease, bounded instances. The same settings on both sides keep a
// writer's offer compatible with our own readers' requests.
eprosima::fastdds::dds::DataWriterQos writer_qos(const config::TopicSettings& topic);
eprosima::fastdds::dds::DataReaderQos reader_qos(const config::TopicSettings& topic);

// The participant-wide settings of reliable writers (`dds.heartbeat_piggyback`,
// `dds.heartbeat_period_ms`) applied to a writer's QoS; dds::Writer does it for every writer.
void apply_writer_settings(const config::DdsSettings& dds, eprosima::fastdds::dds::DataWriterQos& qos);

// "RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1, deadline 1000 ms" for logs and READMEs.
std::string describe(const config::TopicSettings& topic);

}  // namespace shipauto::dds
