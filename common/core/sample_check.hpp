#pragma once

// Checks of single fields of an incoming sample, the building blocks of each service's
// validate() functions (docs/ARCHITECTURE.md "Runtime": a bad sample is dropped, counted and
// logged at a rate limit). Pure: no DDS, no YAML, no clock (the caller passes "now").

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "common/core/time.hpp"

namespace shipauto::check {

// Why a sample is rejected. `reason` names the type, the field and the rule broken
// ("WaveElevation.elevation_m out of range") and comes from a small fixed set, so it can
// key a counter; `value` says what was received and what is allowed.
struct Rejection {
  std::string reason;
  std::string value;
  std::string text() const { return value.empty() ? reason : reason + ": " + value; }
};
using Verdict = std::optional<Rejection>;

// Identifiers (keys, vessel ids): at most this many bytes. Longer keys also exceed the
// generated key buffer of Fast DDS (255 characters), see common/dds/guarded_type.hpp.
inline constexpr std::size_t kMaxIdBytes = 256;
// Free text passed on (WaveEstimate.reason ends up in StabilityStatus.reason).
inline constexpr std::size_t kMaxTextBytes = 16384;
// A stamp may be at most this far ahead of the receiving host's UTC clock; more is a
// broken clock or a bad sample (every consumer compares stamps with its own clock).
inline constexpr StampNs kMaxFutureNs = 60 * kNsPerSecond;

inline std::string describe(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

inline std::string field_name(const char* type, const char* field) { return std::string(type) + "." + field; }

// v finite (no NaN, no ±inf).
inline Verdict finite(const char* type, const char* field, double v) {
  if (std::isfinite(v)) return std::nullopt;
  return Rejection{field_name(type, field) + " not finite", describe(v)};
}

enum class Bound { kClosed, kOpen };

// v finite and within [lo, hi]; either end may be open. `unit` for the message.
inline Verdict in_range(const char* type, const char* field, double v, double lo, double hi, const char* unit,
                        Bound lo_kind = Bound::kClosed, Bound hi_kind = Bound::kClosed) {
  if (auto r = finite(type, field, v)) return r;
  const bool lo_ok = lo_kind == Bound::kClosed ? v >= lo : v > lo;
  const bool hi_ok = hi_kind == Bound::kClosed ? v <= hi : v < hi;
  if (lo_ok && hi_ok) return std::nullopt;
  const std::string u = *unit ? std::string(" ") + unit : "";
  return Rejection{field_name(type, field) + " out of range",
                   describe(v) + u + " (allowed " + (lo_kind == Bound::kClosed ? "[" : "(") + describe(lo) + ", " +
                       describe(hi) + (hi_kind == Bound::kClosed ? "]" : ")") + u + ")"};
}

// An identifier: not empty when `required`, at most kMaxIdBytes, no control characters
// (they would end up in log lines and file names).
inline Verdict id(const char* type, const char* field, const std::string& s, bool required) {
  if (s.empty()) {
    if (!required) return std::nullopt;
    return Rejection{field_name(type, field) + " empty", ""};
  }
  if (s.size() > kMaxIdBytes) {
    return Rejection{field_name(type, field) + " too long",
                     std::to_string(s.size()) + " bytes (at most " + std::to_string(kMaxIdBytes) + ")"};
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "byte 0x%02x at offset %zu", c, i);
      return Rejection{field_name(type, field) + " has a control character", buf};
    }
  }
  return std::nullopt;
}

// Free text: at most `max_bytes`.
inline Verdict text(const char* type, const char* field, const std::string& s, std::size_t max_bytes = kMaxTextBytes) {
  if (s.size() <= max_bytes) return std::nullopt;
  return Rejection{field_name(type, field) + " too long",
                   std::to_string(s.size()) + " bytes (at most " + std::to_string(max_bytes) + ")"};
}

// A stamp: > 0 (or >= 0 with `zero_allowed`: "none") and at most kMaxFutureNs after now_ns.
// Past stamps are fine (replayed recordings).
inline Verdict stamp(const char* type, const char* field, StampNs v, StampNs now_ns, bool zero_allowed = false) {
  if (v < 0 || (v == 0 && !zero_allowed)) {
    return Rejection{field_name(type, field) + (zero_allowed ? " negative" : " not positive"),
                     std::to_string(v) + " ns"};
  }
  const StampNs limit = now_ns > INT64_MAX - kMaxFutureNs ? INT64_MAX : now_ns + kMaxFutureNs;
  if (v > limit) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%lld ns, %.3g s ahead of this host's clock (at most %g s)",
                  static_cast<long long>(v), (static_cast<double>(v) - static_cast<double>(now_ns)) * 1e-9,
                  ns_to_s(kMaxFutureNs));
    return Rejection{field_name(type, field) + " in the future", buf};
  }
  return std::nullopt;
}

// An enum received as its raw integer (a reader of an @final enum gets whatever was sent):
// one of 0..max_value.
inline Verdict enumerator(const char* type, const char* field, std::uint32_t raw, std::uint32_t max_value) {
  if (raw <= max_value) return std::nullopt;
  return Rejection{field_name(type, field) + " unknown value",
                   std::to_string(raw) + " (declared 0.." + std::to_string(max_value) + ")"};
}

}  // namespace shipauto::check
