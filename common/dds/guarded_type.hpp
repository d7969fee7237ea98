#pragma once

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/utils/md5.h>

#include <exception>

namespace shipauto::dds {

// A generated PubSubType (fastddsgen 2.3.0) that survives whatever a remote writer sends.
// The generated code can throw out of Fast DDS's receive thread, which ends the process
// (std::terminate):
//  - getKey() serializes the key into a fixed buffer sized for strings of 255 characters,
//    so a longer key (a 1 MB vessel_id) throws NotEnoughMemoryException. A reader calls it
//    for every keyed sample that arrives without a key hash, which is every sample here:
//    our readers do not ask for inline QoS (Cyclone DDS ignores readers that do), and a
//    writer then sends none.
//  - deserialize() catches NotEnoughMemoryException only; other fastcdr exceptions (e.g.
//    BadParamException for a boolean byte other than 0 and 1) escape.
// Here getKey() hashes an oversized key with MD5 into a growing buffer: the handle the
// generated code computes for every key longer than 16 bytes, had its buffer been large
// enough (such samples are then rejected by validation, not by a crash). deserialize()
// returns false for any exception, and Fast DDS drops the sample.
template <typename Generated>
class GuardedType : public Generated {
 public:
  using type = typename Generated::type;

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const std::exception&) {
      return false;
    }
  }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    if (!this->m_isGetKeyDefined) return false;
    try {
      return Generated::getKey(data, handle, force_md5);
    } catch (const std::exception&) {
    }
    try {
      eprosima::fastcdr::FastBuffer buffer;  // grows as needed
      eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
      static_cast<type*>(data)->serializeKey(ser);
      MD5 md5;
      md5.init();
      md5.update(buffer.getBuffer(), static_cast<unsigned int>(ser.getSerializedDataLength()));
      md5.finalize();
      for (int i = 0; i < 16; ++i) handle->value[i] = md5.digest[i];
    } catch (const std::exception&) {
      // Out of memory for the key: one constant handle rather than `false`, which aborts
      // Debian's Fast DDS (docs/FASTDDS_NOTES.md).
      for (int i = 0; i < 16; ++i) handle->value[i] = 0xff;
    }
    return true;
  }
};

}  // namespace shipauto::dds
