#pragma once
// Shared by the sample-validation fuzz targets (fuzz_validate_<service>.cpp): the input is
// the serialized payload of one sample as it comes off the wire (4-byte encapsulation header,
// then CDR). It goes through what a service's reader does with it — the type support of
// common/dds/reader.hpp deserializes it and computes its key (readers get no key hash from
// the writer) — and then through the service's validate(). Neither may throw, crash or hang;
// a rejection must name its reason; an accepted sample must survive a serialize/deserialize
// round trip and be accepted again (validate is a pure function of the sample).

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "common/core/sample_check.hpp"
#include "common/dds/guarded_type.hpp"
#include "tests/fuzz/fuzz_target.hpp"

namespace shipauto::fuzz {

// A fixed "now" (2023-11-14): the stamps of the seed corpus are around it.
inline constexpr StampNs kFuzzNow = 1'700'000'000'000'000'000LL;

// `validate(sample)` returns a check::Verdict; `invariant(sample)` is true for every
// accepted sample (the guarantees the node relies on).
template <typename PubSubType, typename Validate, typename Invariant>
int fuzz_sample(const std::uint8_t* data, std::size_t size, Validate&& validate, Invariant&& invariant) {
  using Sample = typename PubSubType::type;
  static dds::GuardedType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  Sample sample;
  if (!type.deserialize(&payload, &sample)) return 0;  // Fast DDS drops such a sample
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  if (!type.getKey(&sample, &handle, false)) __builtin_trap();  // `false` aborts Debian's Fast DDS
  const check::Verdict verdict = validate(sample);
  if (verdict) {
    if (verdict->reason.empty() || verdict->text().size() > 4096) __builtin_trap();
    return 0;
  }
  if (!invariant(sample)) __builtin_trap();
  eprosima::fastrtps::rtps::SerializedPayload_t again(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &again)) __builtin_trap();
  Sample copy;
  if (!type.deserialize(&again, &copy) || validate(copy)) __builtin_trap();
  return 0;
}

}  // namespace shipauto::fuzz
