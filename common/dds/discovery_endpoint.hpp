#pragma once

// What a tool needs of a writer or reader that Fast DDS's discovery reported, copied out of
// its proxy data: shared by the recorder (which subscribes to every writer it hears of) and
// `shipauto topic list/hz` (which count writers and readers per topic). Header-only, so the
// recorder and the CLI use it without a library of its own.

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/common/Guid.h>

#include <cstdio>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/rtps/common/VendorId_t.hpp>
#include <sstream>
#include <string>

namespace shipauto::dds {

struct DiscoveredEndpoint {
  std::string topic_name;
  std::string type_name;
  bool keyed = false;
  bool reliable = false;
  bool transient_local = false;  // TRANSIENT_LOCAL or stronger (offered by a writer, requested by a reader)
  std::string guid;              // "01.0f...|0.0.1.3", as SampleInfo's writer GUID prints
  std::string participant;       // its participant's GUID prefix, "01.0f.…" (guid before the '|')
};

inline std::string guid_prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream s;
  s << prefix;
  return s.str();
}

// "01.0f" for eProsima: the form vendor_name() takes.
inline std::string vendor_id_text(const eprosima::fastrtps::rtps::VendorId_t& id) {
  char text[8];
  std::snprintf(text, sizeof(text), "%02x.%02x", id[0], id[1]);
  return text;
}

// "eProsima" for 01.0f, "Eclipse Cyclone DDS" for 01.10, else the id as hex.
inline std::string vendor_name(const std::string& vendor_id) {
  if (vendor_id == "01.0f") return "eProsima";
  if (vendor_id == "01.10") return "Eclipse Cyclone DDS";
  return vendor_id;
}

namespace detail {
// WriterProxyData and ReaderProxyData have the same accessors for what we copy.
template <typename ProxyData>
DiscoveredEndpoint endpoint_of(const ProxyData& data) {
  namespace fdds = eprosima::fastdds::dds;
  DiscoveredEndpoint e;
  e.topic_name = data.topicName().to_string();
  e.type_name = data.typeName().to_string();
  e.keyed = data.topicKind() == eprosima::fastrtps::rtps::WITH_KEY;
  e.reliable = data.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  e.transient_local = data.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
  std::ostringstream guid;
  guid << data.guid();
  e.guid = guid.str();
  e.participant = guid_prefix_text(data.guid().guidPrefix);
  return e;
}
}  // namespace detail

inline DiscoveredEndpoint discovered_endpoint(const eprosima::fastrtps::rtps::WriterProxyData& data) {
  return detail::endpoint_of(data);
}
inline DiscoveredEndpoint discovered_endpoint(const eprosima::fastrtps::rtps::ReaderProxyData& data) {
  return detail::endpoint_of(data);
}

}  // namespace shipauto::dds
