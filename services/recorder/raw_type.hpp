#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstdint>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace shipauto::recorder {

// A sample of any type, as its serialized payload (encapsulation header included), and
// the instance handle to write it with (replay; nil: the constant handle below).
struct RawSample {
  std::vector<std::uint8_t> payload;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
};

// A TopicDataType that knows only a type name and whether it is keyed, so the recorder
// can subscribe to types it was not compiled with and keep the bytes exactly as received
// (docs/FASTDDS_NOTES.md, "Recording topics of unknown types"). Type object and type
// information are off, as for our generated types.
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawType(const std::string& type_name, bool keyed);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  // Without the key fields we cannot hash: a sample's own handle when it has one (replay of
  // a recorded handle), otherwise one constant handle (a `false` or a nil handle here aborts
  // Debian's Fast DDS). The recorder's reader is KEEP_LAST with a deep history, so nothing
  // is replaced by instance.
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

// The history of a reader of RawType: every sample of the raw type has one constant instance
// (keys are not decoded), so max_instances, max_samples_per_instance and max_samples must be
// unlimited together (docs/FASTDDS_NOTES.md: a bounded max_instances loses samples for good);
// KEEP_LAST `depth`, at most 100 samples allocated up front, and no data sharing (never slow a
// writer down, docs/ARCHITECTURE.md "QoS"). The recorder, `shipauto echo`, `topic hz` and the
// recorder bench read with it.
inline void set_raw_history(eprosima::fastdds::dds::DataReaderQos& qos, int depth) {
  qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  qos.resource_limits().max_instances = 0;
  qos.resource_limits().max_samples_per_instance = 0;
  qos.resource_limits().max_samples = 0;
  qos.resource_limits().allocated_samples = depth < 100 ? depth : 100;
  qos.data_sharing().off();
}

}  // namespace shipauto::recorder
