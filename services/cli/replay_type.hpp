#pragma once

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <cstdint>
#include <string>
#include <vector>

namespace shipauto::cli {

// A recorded sample to republish: the payload bytes (encapsulation header included) and
// the instance handle the recording holds for it.
struct ReplaySample {
  std::vector<std::uint8_t> payload;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;  // nil: use the constant handle
};

// The writer side of the recorder's RawType: it serializes the recorded bytes unchanged
// and, for keyed types, `getKey` returns the sample's recorded instance handle (the
// recorder's constant 01 00 .. 00 handle when the recording has none). Written with
// `write(&sample)` (FASTDDS_NOTES.md "Recording topics of unknown types": replay).
class ReplayType : public eprosima::fastdds::dds::TopicDataType {
 public:
  ReplayType(const std::string& type_name, bool keyed);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

// The handle for a recorded `instance_handle` column: its 16 bytes, or nil when it is
// empty, has another size or is all zeros.
eprosima::fastrtps::rtps::InstanceHandle_t handle_from_bytes(const std::vector<std::uint8_t>& bytes);

}  // namespace shipauto::cli
