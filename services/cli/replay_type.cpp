#include "services/cli/replay_type.hpp"

#include <cstring>

namespace shipauto::cli {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

ReplayType::ReplayType(const std::string& type_name, bool keyed) {
  setName(type_name.c_str());
  m_typeSize = 4096;  // a hint: payloads grow by realloc under the default memory policy
  m_isGetKeyDefined = keyed;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool ReplayType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& raw = static_cast<ReplaySample*>(data)->payload;
  if (raw.size() < 4) return false;
  if (payload->max_size < raw.size()) return false;
  std::memcpy(payload->data, raw.data(), raw.size());
  payload->length = static_cast<uint32_t>(raw.size());
  payload->encapsulation = (raw[1] & 1) ? CDR_LE : CDR_BE;
  return true;
}

bool ReplayType::deserialize(SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<ReplaySample*>(data);
  s->payload.assign(payload->data, payload->data + payload->length);
  s->handle = InstanceHandle_t();
  return true;
}

std::function<uint32_t()> ReplayType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<uint32_t>(static_cast<ReplaySample*>(data)->payload.size());
  return [size] { return size; };
}

void* ReplayType::createData() { return new ReplaySample(); }

void ReplayType::deleteData(void* data) { delete static_cast<ReplaySample*>(data); }

bool ReplayType::getKey(void* data, InstanceHandle_t* handle, bool) {
  if (!m_isGetKeyDefined) return false;
  const auto* s = static_cast<ReplaySample*>(data);
  if (s->handle.isDefined()) {
    *handle = s->handle;
  } else {
    *handle = InstanceHandle_t();
    handle->value[0] = 1;  // the recorder's constant handle; never nil (nil aborts Debian's Fast DDS)
  }
  return true;
}

InstanceHandle_t handle_from_bytes(const std::vector<std::uint8_t>& bytes) {
  InstanceHandle_t h;
  if (bytes.size() != 16) return h;
  bool zero = true;
  for (auto b : bytes) zero = zero && b == 0;
  if (zero) return h;  // stays nil (isDefined() false)
  for (std::size_t i = 0; i < 16; ++i) h.value[i] = bytes[i];
  return h;
}

}  // namespace shipauto::cli
