#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/nmea/problem.hpp"
#include "common/nmea/sentence.hpp"

namespace shipauto::nmea {

// Time of day from an hhmmss.ss field, seconds after midnight UTC.
using SecondsOfDay = double;

struct Hdt {  // heading, true
  double heading_deg;
};
struct Ths {  // true heading and status (mode A autonomous, E estimated, M manual, S simulator)
  double heading_deg;
  char mode;
};
struct Rot {  // rate of turn, degrees per minute, negative: bow turns to port
  double rate_dpm;
};
struct Rmc {  // recommended minimum GNSS data (only with status A and a valid mode)
  SecondsOfDay utc_s;
  std::optional<int> date_ddmmyy;
  double lat_deg, lon_deg;
  double sog_kn;
  std::optional<double> cog_deg;  // empty when not moving on some receivers
  char mode;                      // NMEA 2.3+: A, D, E, F, R, P, S; 'A' assumed for older sentences
};
struct Gga {  // fix data (only with quality > 0)
  SecondsOfDay utc_s;
  double lat_deg, lon_deg;
  int quality;
  int satellites;
  std::optional<double> hdop;
  std::optional<double> altitude_m;
};
struct Vtg {  // course and speed over ground
  std::optional<double> cog_true_deg;
  double sog_kn;
  char mode;
};
struct XdrMeasurement {
  char type;  // 'A' angular displacement, 'C' temperature, ...
  double value;
  char unit;         // 'D' degrees
  std::string name;  // "ROLL", "PITCH", "PTCH", ...
};
struct Xdr {  // transducer measurements (quadruplets); attitude pulled out when present
  std::vector<XdrMeasurement> measurements;
  std::optional<double> roll_deg;   // positive: starboard down (heel to starboard)
  std::optional<double> pitch_deg;  // positive: bow up
};
struct Pashr {  // attitude (RT3000 / Hemisphere / Trimble form)
  SecondsOfDay utc_s;
  std::optional<double> heading_deg;  // true
  double roll_deg;                    // positive: starboard down
  double pitch_deg;                   // positive: bow up
  std::optional<double> heave_m;
  std::optional<int> quality;  // GNSS quality 0..2 when given
};
struct Rmb {      // recommended minimum navigation information (active leg)
  double xte_nm;  // cross-track error, nautical miles
  char steer;     // 'L' or 'R'
  std::string origin_id, destination_id;
  double dest_lat_deg, dest_lon_deg;
  std::optional<double> range_nm, bearing_true_deg, closing_kn;
  bool arrived;
};
struct Apb {  // heading / track controller (autopilot) sentence B
  double xte_nm;
  char steer;
  bool arrival_circle, perpendicular_passed;
  std::optional<double> bearing_origin_to_dest_deg;
  bool bearing_origin_true;
  std::string destination_id;
  std::optional<double> bearing_present_to_dest_deg;
  bool bearing_present_true;
  std::optional<double> heading_to_steer_deg;
  bool heading_to_steer_true;
};
struct Rte {  // routes
  int total, number;
  char mode;  // 'c' complete route, 'w' working route
  std::string route_id;
  std::vector<std::string> waypoints;
};
struct Wpl {  // waypoint location
  double lat_deg, lon_deg;
  std::string id;
};
struct Vdm {  // AIS VHF data link message (one fragment), !xxVDM or own ship !xxVDO
  bool own_ship;
  int fragments, fragment;
  std::optional<int> sequence_id;
  char channel;  // 'A', 'B' or 0 when absent
  std::string payload;
  int fill_bits;
};

using Message = std::variant<Hdt, Ths, Rot, Rmc, Gga, Vtg, Xdr, Pashr, Rmb, Apb, Rte, Wpl, Vdm>;

// Decodes a framed sentence by its formatter. A type not listed above -> kUnknown; a
// status V or empty mandatory field -> kNotAvailable; out of range -> kOutOfRange.
Parsed<Message> decode(const Sentence& sentence);

// Frames and decodes one line.
Parsed<Message> parse_line(std::string_view line);

// Helpers shared with the AIS and route code: latitude "ddmm.mmm" + 'N'/'S' and longitude
// "dddmm.mmm" + 'E'/'W' -> signed degrees; `what` names the field in the message.
Parsed<double> parse_latitude(const std::string& value, const std::string& hemisphere, const std::string& what);
Parsed<double> parse_longitude(const std::string& value, const std::string& hemisphere, const std::string& what);
// hhmmss(.ss) -> seconds of day.
Parsed<double> parse_time_of_day(const std::string& value, const std::string& what);

}  // namespace shipauto::nmea
