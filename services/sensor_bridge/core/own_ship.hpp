#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace shipauto::sensor_bridge {

// The own-ship quantities the bridge fills, each from its own sources.
// Pitch is not in OwnShipState: it goes out in OwnShipStateQuality only.
enum class Quantity { kPosition, kCourse, kSpeed, kHeading, kRateOfTurn, kHeel, kPitch };
inline constexpr int kQuantityCount = 7;
const char* quantity_name(Quantity q);

// Where a value came from: gpsd (TPV, or a sentence gpsd passed on) or one of the direct
// NMEA inputs: UDP datagrams, a serial device, a TCP connection.
enum class Source { kGpsd, kUdp, kSerial, kTcp };
inline constexpr int kSourceCount = 4;
const char* source_name(Source s);
// "gpsd", "udp", "serial", "tcp" -> the source; nullopt for another name.
std::optional<Source> source_from_name(const std::string& name);

struct QuantityRule {
  std::vector<Source> sources;  // in priority order; empty: the quantity is not used
  double max_age_s = 2.0;       // older than this: stale
  // Sources whose sign is the opposite of ours (a motion sensor mounted or set up with roll
  // positive to port): their values are negated on arrival.
  std::array<bool, kSourceCount> negate{};
};

struct Value {
  double a = 0;  // the value (position: x_m)
  double b = 0;  // position: y_m
  Source source = Source::kGpsd;
  std::int64_t received_ns = 0;  // monotonic clock of the bridge
  double age_s = 0;              // at the time of select()
};

// What stands behind a quantity at one moment (OwnShipStateQuality).
enum class Status { kValid, kStale, kMissing, kNotUsed };
const char* status_name(Status s);
struct Assessment {
  Status status = Status::kMissing;
  std::optional<Source> source;  // valid: the selected one; stale: the freshest configured one
  double age_s = -1;             // of that value; -1 when no source ever gave one
  std::optional<Value> value;    // valid only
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
  // select() with the reason when there is no value: stale (something came, too long ago) or
  // missing (nothing, or invalidated), or not used (no source configured).
  Assessment assess(Quantity q, std::int64_t now_ns) const;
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

// Turns the UTC time of day of sentences (RMC, GGA: hhmmss.ss) into a time that keeps
// increasing across midnight: with RMC's date the day is known; without one (GGA) a step back
// of more than 12 h is the next day and a step forward of more than 12 h a late sentence of
// the day before. Nanoseconds since 1970-01-01 with a date, since the first day seen without.
class TimeOfDay {
 public:
  // date_ddmmyy: RMC's date field (two-digit years 80..99 are 19xx, 00..79 20xx).
  std::optional<std::int64_t> unwrap(double seconds_of_day, std::optional<int> date_ddmmyy = std::nullopt);

 private:
  std::optional<std::int64_t> day_;  // days since 1970-01-01 (or since the first day seen)
  double last_s_ = 0;
};

}  // namespace shipauto::sensor_bridge
