#include "services/recorder/raw_type.hpp"

#include <cstring>

namespace shipauto::recorder {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawType::RawType(const std::string& type_name, bool keyed) {
  setName(type_name.c_str());
  m_typeSize = 4096;  // a hint: payloads grow by realloc under the default memory policy
  m_isGetKeyDefined = keyed;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& raw = static_cast<RawSample*>(data)->payload;
  if (raw.size() < 4 || payload->max_size < raw.size()) return false;
  std::memcpy(payload->data, raw.data(), raw.size());
  payload->length = static_cast<uint32_t>(raw.size());
  payload->encapsulation = (raw[1] & 1) ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* raw = static_cast<RawSample*>(data);
  raw->payload.assign(payload->data, payload->data + payload->length);
  raw->handle = InstanceHandle_t();
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<uint32_t>(static_cast<RawSample*>(data)->payload.size());
  return [size] { return size; };
}

void* RawType::createData() { return new RawSample(); }

void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawType::getKey(void* data, InstanceHandle_t* handle, bool) {
  if (!m_isGetKeyDefined) return false;
  const auto* raw = static_cast<RawSample*>(data);
  if (raw->handle.isDefined()) {
    *handle = raw->handle;
  } else {
    *handle = InstanceHandle_t();
    handle->value[0] = 1;  // constant, non-nil
  }
  return true;
}

}  // namespace shipauto::recorder
