#pragma once

#include <chrono>
#include <cstdint>

namespace shipauto {

// Stamps on the wire are int64 nanoseconds (UTC or simulation time).
using StampNs = std::int64_t;

inline constexpr StampNs kNsPerSecond = 1'000'000'000;

constexpr double ns_to_s(StampNs ns) { return static_cast<double>(ns) * 1e-9; }
constexpr StampNs s_to_ns(double s) { return static_cast<StampNs>(s * 1e9); }

// Wall-clock time (UTC) as a wire stamp.
inline StampNs utc_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace shipauto
