#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shipauto::sensor_bridge {

// The own-ship quantities the bridge fills, each from its own sources.
enum class Quantity { kPosition, kCourse, kSpeed, kHeading, kRateOfTurn, kHeel };
inline constexpr int kQuantityCount = 6;
const char* quantity_name(Quantity q);

// Where a value came from: gpsd (TPV, or a sentence gpsd passed on) or the direct UDP input.
enum class Source { kGpsd, kUdp };
inline constexpr int kSourceCount = 2;
const char* source_name(Source s);

struct QuantityRule {
  std::vector<Source> sources;  // in priority order; empty: the quantity is not used
  double max_age_s = 2.0;       // older than this: stale
};

struct Value {
  double a = 0;  // the value (position: x_m)
  double b = 0;  // position: y_m
  Source source = Source::kGpsd;
  std::int64_t received_ns = 0;  // monotonic clock of the bridge
  double age_s = 0;              // at the time of select()
};

// Keeps the latest value of every quantity from every source and picks, at publish time, the
// freshest-ranked one: the first source in the rule's order whose value is not older than
// max_age_s. Nothing is ever defaulted: a quantity with no fresh value is missing.
class OwnShipFusion {
 public:
  explicit OwnShipFusion(std::array<QuantityRule, kQuantityCount> rules) : rules_(std::move(rules)) {}

  // False when the source is not configured for the quantity (the value is ignored).
  bool update(Quantity q, Source s, double a, double b, std::int64_t received_ns);
  // The source said its value is no longer valid (a fix lost): dropped now, not at max_age_s.
  void invalidate(Quantity q, Source s) { latest_[static_cast<int>(q)][static_cast<int>(s)].reset(); }
  std::optional<Value> select(Quantity q, std::int64_t now_ns) const;
  // The configured quantities that have no fresh value now ("heading (udp 3.2 s, gpsd never)").
  std::vector<std::string> stale(std::int64_t now_ns) const;
  const QuantityRule& rule(Quantity q) const { return rules_[static_cast<int>(q)]; }

 private:
  std::array<QuantityRule, kQuantityCount> rules_;
  std::array<std::array<std::optional<Value>, kSourceCount>, kQuantityCount> latest_{};
};

// Rejects a measurement time that steps back against the last one of the same stream by more
// than `tolerance_ns` (a replayed or reset receiver); the next one after a reject is compared
// with the last accepted time, so one bad stamp does not poison the stream. After `resync`
// consecutive rejects the stream is taken as restarted (a new log, a reconnected receiver).
class MonotonicTime {
 public:
  explicit MonotonicTime(std::int64_t tolerance_ns = 0, int resync = 3)
      : tolerance_ns_(tolerance_ns), resync_(resync) {}
  bool accept(std::int64_t t_ns);
  void reset() { last_.reset(), rejected_ = 0; }
  std::optional<std::int64_t> last() const { return last_; }

 private:
  std::int64_t tolerance_ns_;
  int resync_;
  std::optional<std::int64_t> last_;
  int rejected_ = 0;
};

}  // namespace shipauto::sensor_bridge
