#pragma once

#include <array>
#include <string>
#include <utility>
#include <variant>

namespace shipauto::nmea {

// Why a line or a sentence was not used. Every reject carries one of these and a detail
// that names the field or the byte (docs/NMEA.md lists them).
enum class Reason {
  kBadChecksum,   // the *hh does not match the XOR of the characters
  kTruncated,     // no *hh checksum, or fewer fields than the sentence type needs
  kTooLong,       // more than 82 characters (IEC 61162-1: 79 between delimiter and CR LF)
  kBinaryNoise,   // a byte outside printable ASCII, or no '$' / '!' start
  kUnknown,       // a sentence type this parser does not know
  kOutOfRange,    // a field parses but its value is impossible (latitude 95, heading 400)
  kNotAvailable,  // the sender says the value is invalid or absent (status V, empty field, quality 0)
  kBadField,      // a field that is not a number, hemisphere, unit ... where one is required
  kBadTagBlock,   // an IEC 61162-1 tag block that is malformed or has a wrong checksum
};
inline constexpr int kReasonCount = 9;

inline const char* reason_name(Reason r) {
  switch (r) {
    case Reason::kBadChecksum: return "bad_checksum";
    case Reason::kTruncated: return "truncated";
    case Reason::kTooLong: return "too_long";
    case Reason::kBinaryNoise: return "binary_noise";
    case Reason::kUnknown: return "unknown";
    case Reason::kOutOfRange: return "out_of_range";
    case Reason::kNotAvailable: return "not_available";
    case Reason::kBadField: return "bad_field";
    case Reason::kBadTagBlock: return "bad_tag_block";
  }
  return "?";
}

struct Problem {
  Reason reason;
  std::string detail;
};

// A parsed value or the Problem that stopped it.
template <typename T>
class [[nodiscard]] Parsed {
 public:
  Parsed(T value) : data_(std::move(value)) {}            // NOLINT(google-explicit-constructor)
  Parsed(Problem problem) : data_(std::move(problem)) {}  // NOLINT(google-explicit-constructor)
  bool ok() const { return std::holds_alternative<T>(data_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(data_); }
  T& value() & { return std::get<T>(data_); }
  T&& value() && { return std::get<T>(std::move(data_)); }
  const Problem& problem() const { return std::get<Problem>(data_); }

 private:
  std::variant<T, Problem> data_;
};

// Counts per reason (status lines, `shipauto nmea check`).
struct RejectCounts {
  std::array<long long, kReasonCount> by_reason{};
  void add(Reason r) { ++by_reason[static_cast<int>(r)]; }
  long long operator[](Reason r) const { return by_reason[static_cast<int>(r)]; }
  long long total() const {
    long long n = 0;
    for (long long c : by_reason) n += c;
    return n;
  }
};

}  // namespace shipauto::nmea
