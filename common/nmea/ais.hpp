#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/nmea/messages.hpp"
#include "common/nmea/problem.hpp"

namespace shipauto::nmea::ais {

// ITU-R M.1371-5 bit fields in the 6-bit armour of !AIVDM / !AIVDO payloads.
class Bits {
 public:
  Bits() = default;
  // Unarmours a payload; the caller has checked the characters (decode() does).
  static Parsed<Bits> from_payload(const std::string& payload, int fill_bits);
  std::size_t size() const { return bits_.size(); }
  std::uint32_t unsigned_at(std::size_t start, int width) const;
  std::int32_t signed_at(std::size_t start, int width) const;
  std::string text_at(std::size_t start, int chars) const;  // 6-bit ASCII, trailing '@' and spaces dropped

  void put_unsigned(std::uint32_t value, int width);
  void put_signed(std::int32_t value, int width);
  void put_text(const std::string& text, int chars);  // padded with '@'
  // The armoured payload and the number of fill bits.
  std::pair<std::string, int> payload() const;

 private:
  std::vector<bool> bits_;
};

// "Not available" raw values (M.1371-5) are mapped to nullopt, never to a number.
struct Position {
  int type = 0;  // 1, 2, 3, 18 or 19
  std::uint32_t mmsi = 0;
  std::optional<double> lat_deg, lon_deg;  // raw 91 deg / 181 deg: not available
  std::optional<double> sog_kn;            // raw 1023: not available (102.2 means >= 102.2)
  std::optional<double> cog_deg;           // raw 3600: not available
  std::optional<int> heading_deg;          // raw 511: not available
  std::optional<double> rot_dpm;           // types 1-3; raw -128: not available
  int nav_status = 15;                     // types 1-3; 15 not defined
  std::optional<std::string> name;         // type 19
};
struct StaticData {
  int type = 0;  // 5 or 24
  std::uint32_t mmsi = 0;
  int part = -1;  // type 24: 0 (A: name) or 1 (B: call sign, ship type, dimensions); -1 for type 5
  std::optional<std::string> name, callsign, destination;
  std::optional<int> ship_type;
  std::optional<int> to_bow_m, to_stern_m, to_port_m, to_starboard_m;
  std::optional<double> draught_m;
};
struct Other {
  int type = 0;
  std::uint32_t mmsi = 0;
};
using Report = std::variant<Position, StaticData, Other>;

// Decodes a whole (reassembled) payload. Positions out of range (|lat| > 90 and not 91,
// |lon| > 180 and not 181, COG > 360, heading 360..510) -> kOutOfRange.
Parsed<Report> decode_payload(const std::string& payload, int fill_bits);

// Joins the fragments of multi-sentence messages (type 5 is two); returns the whole
// payload when the last fragment arrives. A fragment out of order drops the partial one.
class Assembler {
 public:
  struct Whole {
    bool own_ship;
    char channel;
    std::string payload;
    int fill_bits;
  };
  // Parsed<optional>: a Problem for a broken sequence, nullopt while fragments are missing.
  Parsed<std::optional<Whole>> add(const Vdm& fragment);

 private:
  struct Partial {
    int fragments = 0, next = 1;
    std::string payload;
  };
  std::map<std::pair<int, char>, Partial> partial_;
};

// Encoders for tests and simulators (positions in degrees; nullopt writes the
// "not available" value). Each returns the complete !AIVDM / !AIVDO sentence(s) with CR LF.
std::vector<std::string> encode_position_report(const Position& p, bool own_ship = false, char channel = 'A');
std::vector<std::string> encode_static_report(const StaticData& s, bool own_ship = false, char channel = 'A',
                                              int sequence_id = 1);

}  // namespace shipauto::nmea::ais
