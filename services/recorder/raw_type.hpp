#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstdint>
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

}  // namespace shipauto::recorder
