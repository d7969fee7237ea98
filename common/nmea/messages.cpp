#include "common/nmea/messages.hpp"

#include <cmath>
#include <cstdlib>
#include <string>

namespace shipauto::nmea {

namespace {

// The fields of one sentence with its type name for messages: "RMC field 3 (latitude)".
class Fields {
 public:
  explicit Fields(const Sentence& s) : s_(s), type_(s.type()) {}

  std::size_t size() const { return s_.fields.size(); }
  const std::string& at(std::size_t i) const {
    static const std::string kEmpty;
    return i < s_.fields.size() ? s_.fields[i] : kEmpty;
  }
  bool empty(std::size_t i) const { return at(i).empty(); }
  std::string name(std::size_t i, const char* what) const {
    return type_ + " field " + std::to_string(i + 1) + " (" + what + ")";
  }
  Problem need(std::size_t n) const {
    return Problem{Reason::kTruncated,
                   type_ + " has " + std::to_string(size()) + " fields, needs at least " + std::to_string(n)};
  }

  // A number; empty -> kNotAvailable, not a number -> kBadField, outside [lo, hi] -> kOutOfRange.
  Parsed<double> number(std::size_t i, const char* what, double lo, double hi) const {
    const std::string& v = at(i);
    if (v.empty()) return Problem{Reason::kNotAvailable, name(i, what) + " is empty"};
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end != v.c_str() + v.size() || !std::isfinite(x) || v.find_first_of("xXnNiI") != std::string::npos) {
      return Problem{Reason::kBadField, name(i, what) + " \"" + v + "\" is not a number"};
    }
    if (x < lo || x > hi) {
      return Problem{Reason::kOutOfRange, name(i, what) + " " + v + " is outside [" + trim(lo) + ", " + trim(hi) + "]"};
    }
    return x;
  }
  // An optional number: empty -> nullopt; otherwise as number().
  Parsed<std::optional<double>> optional_number(std::size_t i, const char* what, double lo, double hi) const {
    if (empty(i)) return std::optional<double>{};
    auto x = number(i, what, lo, hi);
    if (!x) return x.problem();
    return std::optional<double>{x.value()};
  }
  Parsed<int> integer(std::size_t i, const char* what, int lo, int hi) const {
    auto x = number(i, what, lo, hi);
    if (!x) return x.problem();
    if (x.value() != std::floor(x.value())) {
      return Problem{Reason::kBadField, name(i, what) + " \"" + at(i) + "\" is not an integer"};
    }
    return static_cast<int>(x.value());
  }
  // One character out of `allowed`; empty -> kNotAvailable.
  Parsed<char> one_of(std::size_t i, const char* what, const char* allowed) const {
    const std::string& v = at(i);
    if (v.empty()) return Problem{Reason::kNotAvailable, name(i, what) + " is empty"};
    if (v.size() != 1 || std::string(allowed).find(v[0]) == std::string::npos) {
      return Problem{Reason::kBadField, name(i, what) + " \"" + v + "\" is not one of " + allowed};
    }
    return v[0];
  }
  const std::string& type() const { return type_; }

 private:
  static std::string trim(double x) {
    std::string s = std::to_string(x);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  const Sentence& s_;
  std::string type_;
};

#define NMEA_TRY(var, expr)                         \
  auto var##_parsed = (expr);                       \
  if (!var##_parsed) return var##_parsed.problem(); \
  auto var = var##_parsed.value()

Parsed<double> angle_field(const Fields& f, std::size_t i, const char* what) {
  auto x = f.number(i, what, 0.0, 360.0);
  if (!x) return x;
  return x.value() >= 360.0 ? 0.0 : x.value();  // 360.0 is north, as 0.0
}

Parsed<double> lat_lon(const Fields& f, std::size_t i, bool latitude) {
  if (latitude) return parse_latitude(f.at(i), f.at(i + 1), f.name(i, "latitude"));
  return parse_longitude(f.at(i), f.at(i + 1), f.name(i, "longitude"));
}

Parsed<double> degrees_minutes(const std::string& value, const std::string& what, int degree_digits, double max_deg) {
  if (value.empty()) return Problem{Reason::kNotAvailable, what + " is empty"};
  const auto dot = value.find('.');
  const std::size_t int_len = dot == std::string::npos ? value.size() : dot;
  for (std::size_t k = 0; k < value.size(); ++k) {
    if (k == dot) continue;
    if (value[k] < '0' || value[k] > '9')
      return Problem{Reason::kBadField, what + " \"" + value + "\" is not a number"};
  }
  if (int_len < 3 || int_len > static_cast<std::size_t>(degree_digits) + 2) {
    return Problem{Reason::kBadField, what + " \"" + value + "\" is not of the form " +
                                          std::string(static_cast<std::size_t>(degree_digits), 'd') + "mm.mmm"};
  }
  const double deg = std::atof(value.substr(0, int_len - 2).c_str());
  const double min = std::atof(value.substr(int_len - 2).c_str());
  if (min >= 60.0) return Problem{Reason::kOutOfRange, what + " \"" + value + "\" has minutes >= 60"};
  const double x = deg + min / 60.0;
  if (x > max_deg)
    return Problem{Reason::kOutOfRange,
                   what + " \"" + value + "\" is beyond " + std::to_string(int(max_deg)) + " degrees"};
  return x;
}

Parsed<Message> decode_hdt(const Fields& f) {
  if (f.size() < 2) return f.need(2);
  NMEA_TRY(t, f.one_of(1, "T for true", "T"));
  (void)t;
  NMEA_TRY(h, angle_field(f, 0, "heading"));
  return Message{Hdt{h}};
}

Parsed<Message> decode_ths(const Fields& f) {
  if (f.size() < 2) return f.need(2);
  NMEA_TRY(mode, f.one_of(1, "mode", "AEMSV"));
  if (mode == 'V') return Problem{Reason::kNotAvailable, "THS mode V: heading not valid"};
  NMEA_TRY(h, angle_field(f, 0, "heading"));
  return Message{Ths{h, mode}};
}

Parsed<Message> decode_rot(const Fields& f) {
  if (f.size() < 2) return f.need(2);
  NMEA_TRY(status, f.one_of(1, "status", "AV"));
  if (status == 'V') return Problem{Reason::kNotAvailable, "ROT status V: rate of turn not valid"};
  NMEA_TRY(r, f.number(0, "rate of turn, deg/min", -9999.0, 9999.0));
  return Message{Rot{r}};
}

Parsed<Message> decode_rmc(const Fields& f) {
  if (f.size() < 11) return f.need(11);
  NMEA_TRY(status, f.one_of(1, "status", "AV"));
  char mode = 'A';
  if (f.size() >= 12 && !f.empty(11)) {
    NMEA_TRY(m, f.one_of(11, "mode", "ADEFMNPRS"));
    mode = m;
  }
  if (status == 'V' || mode == 'N') return Problem{Reason::kNotAvailable, "RMC status V / mode N: no valid fix"};
  NMEA_TRY(t, parse_time_of_day(f.at(0), f.name(0, "UTC time")));
  NMEA_TRY(lat, lat_lon(f, 2, true));
  NMEA_TRY(lon, lat_lon(f, 4, false));
  NMEA_TRY(sog, f.number(6, "speed over ground, kn", 0.0, 1000.0));
  std::optional<double> cog;
  if (!f.empty(7)) {
    NMEA_TRY(c, angle_field(f, 7, "course over ground"));
    cog = c;
  }
  std::optional<int> date;
  if (!f.empty(8)) {
    NMEA_TRY(d, f.integer(8, "date ddmmyy", 10100, 311299));
    const int dd = d / 10000, mm = (d / 100) % 100;
    if (dd < 1 || dd > 31 || mm < 1 || mm > 12) {
      return Problem{Reason::kOutOfRange, f.name(8, "date ddmmyy") + " \"" + f.at(8) + "\" is not a date"};
    }
    date = d;
  }
  return Message{Rmc{t, date, lat, lon, sog, cog, mode}};
}

Parsed<Message> decode_gga(const Fields& f) {
  if (f.size() < 9) return f.need(9);
  NMEA_TRY(q, f.integer(5, "fix quality", 0, 8));
  if (q == 0) return Problem{Reason::kNotAvailable, "GGA fix quality 0: no fix"};
  NMEA_TRY(t, parse_time_of_day(f.at(0), f.name(0, "UTC time")));
  NMEA_TRY(lat, lat_lon(f, 1, true));
  NMEA_TRY(lon, lat_lon(f, 3, false));
  int sats = 0;
  if (!f.empty(6)) {
    NMEA_TRY(n, f.integer(6, "satellites", 0, 99));
    sats = n;
  }
  NMEA_TRY(hdop, f.optional_number(7, "HDOP", 0.0, 99.99));
  NMEA_TRY(alt, f.optional_number(8, "altitude, m", -10000.0, 100000.0));
  return Message{Gga{t, lat, lon, q, sats, hdop, alt}};
}

Parsed<Message> decode_vtg(const Fields& f) {
  if (f.size() < 8) return f.need(8);
  char mode = 'A';
  if (f.size() >= 9 && !f.empty(8)) {
    NMEA_TRY(m, f.one_of(8, "mode", "ADEFMNPRS"));
    mode = m;
  }
  if (mode == 'N') return Problem{Reason::kNotAvailable, "VTG mode N: data not valid"};
  std::optional<double> cog;
  if (!f.empty(0)) {
    NMEA_TRY(c, angle_field(f, 0, "course over ground, true"));
    cog = c;
  }
  double sog = 0.0;
  if (!f.empty(4)) {
    NMEA_TRY(s, f.number(4, "speed over ground, kn", 0.0, 1000.0));
    sog = s;
  } else {
    NMEA_TRY(s, f.number(6, "speed over ground, km/h", 0.0, 2000.0));
    sog = s / 1.852;
  }
  return Message{Vtg{cog, sog, mode}};
}

Parsed<Message> decode_xdr(const Fields& f) {
  if (f.size() < 4 || f.size() % 4 != 0) {
    return Problem{Reason::kTruncated,
                   "XDR has " + std::to_string(f.size()) + " fields, needs groups of four (type, value, unit, name)"};
  }
  Xdr x;
  for (std::size_t i = 0; i < f.size(); i += 4) {
    const std::string& name = f.at(i + 3);
    const bool roll = name == "ROLL";
    const bool pitch = name == "PITCH" || name == "PTCH";
    if (f.empty(i + 1)) {
      if (roll || pitch) return Problem{Reason::kNotAvailable, f.name(i + 1, name.c_str()) + " is empty"};
      continue;
    }
    NMEA_TRY(v, f.number(i + 1, "measurement", -1e9, 1e9));
    const std::string& type = f.at(i);
    const std::string& unit = f.at(i + 2);
    XdrMeasurement m{type.empty() ? '\0' : type[0], v, unit.empty() ? '\0' : unit[0], name};
    if (roll || pitch) {
      if (type != "A" || unit != "D") {
        return Problem{Reason::kBadField, f.type() + " " + name + " has type \"" + type + "\" unit \"" + unit +
                                              "\": an attitude angle must be type A (angular displacement), unit D"};
      }
      if (roll && std::abs(v) > 180.0) {
        return Problem{Reason::kOutOfRange, f.name(i + 1, "ROLL") + " " + f.at(i + 1) + " is outside [-180, 180]"};
      }
      if (pitch && std::abs(v) > 90.0) {
        return Problem{Reason::kOutOfRange, f.name(i + 1, "PITCH") + " " + f.at(i + 1) + " is outside [-90, 90]"};
      }
      (roll ? x.roll_deg : x.pitch_deg) = v;
    }
    x.measurements.push_back(m);
  }
  return Message{x};
}

Parsed<Message> decode_pashr(const Fields& f) {
  if (f.size() < 10) return f.need(10);
  NMEA_TRY(t, parse_time_of_day(f.at(0), f.name(0, "UTC time")));
  std::optional<double> heading;
  if (!f.empty(1)) {
    NMEA_TRY(h, angle_field(f, 1, "heading"));
    heading = h;
  }
  NMEA_TRY(roll, f.number(3, "roll, deg", -180.0, 180.0));
  NMEA_TRY(pitch, f.number(4, "pitch, deg", -90.0, 90.0));
  NMEA_TRY(heave, f.optional_number(5, "heave, m", -100.0, 100.0));
  std::optional<int> quality;
  if (!f.empty(9)) {
    NMEA_TRY(q, f.integer(9, "GNSS quality", 0, 9));
    quality = q;
  }
  return Message{Pashr{t, heading, roll, pitch, heave, quality}};
}

Parsed<Message> decode_rmb(const Fields& f) {
  if (f.size() < 13) return f.need(13);
  NMEA_TRY(status, f.one_of(0, "status", "AV"));
  if (status == 'V') return Problem{Reason::kNotAvailable, "RMB status V: data not valid"};
  NMEA_TRY(xte, f.number(1, "cross-track error, nm", 0.0, 9.99));
  NMEA_TRY(steer, f.one_of(2, "direction to steer", "LR"));
  NMEA_TRY(lat, lat_lon(f, 5, true));
  NMEA_TRY(lon, lat_lon(f, 7, false));
  NMEA_TRY(range, f.optional_number(9, "range to destination, nm", 0.0, 99999.0));
  NMEA_TRY(brg, f.optional_number(10, "bearing to destination", 0.0, 360.0));
  NMEA_TRY(vel, f.optional_number(11, "closing velocity, kn", -1000.0, 1000.0));
  NMEA_TRY(arr, f.one_of(12, "arrival status", "AV"));
  return Message{Rmb{xte, steer, f.at(3), f.at(4), lat, lon, range, brg, vel, arr == 'A'}};
}

Parsed<Message> decode_apb(const Fields& f) {
  if (f.size() < 14) return f.need(14);
  NMEA_TRY(s1, f.one_of(0, "status (loran blink / general warning)", "AV"));
  NMEA_TRY(s2, f.one_of(1, "status (cycle lock)", "AV"));
  if (s1 == 'V' || s2 == 'V') return Problem{Reason::kNotAvailable, "APB status V: data not valid"};
  NMEA_TRY(xte, f.number(2, "cross-track error", 0.0, 9999.0));
  NMEA_TRY(steer, f.one_of(3, "direction to steer", "LR"));
  NMEA_TRY(unit, f.one_of(4, "cross-track units", "NK"));
  NMEA_TRY(circle, f.one_of(5, "arrival circle", "AV"));
  NMEA_TRY(perp, f.one_of(6, "perpendicular passed", "AV"));
  NMEA_TRY(b1, f.optional_number(7, "bearing origin to destination", 0.0, 360.0));
  NMEA_TRY(b1t, f.one_of(8, "M/T", "MT"));
  NMEA_TRY(b2, f.optional_number(10, "bearing present position to destination", 0.0, 360.0));
  NMEA_TRY(b2t, f.one_of(11, "M/T", "MT"));
  NMEA_TRY(hs, f.optional_number(12, "heading to steer", 0.0, 360.0));
  NMEA_TRY(hst, f.one_of(13, "M/T", "MT"));
  const double xte_nm = unit == 'K' ? xte / 1.852 : xte;
  return Message{
      Apb{xte_nm, steer, circle == 'A', perp == 'A', b1, b1t == 'T', f.at(9), b2, b2t == 'T', hs, hst == 'T'}};
}

Parsed<Message> decode_rte(const Fields& f) {
  if (f.size() < 4) return f.need(4);
  NMEA_TRY(total, f.integer(0, "total sentences", 1, 99));
  NMEA_TRY(number, f.integer(1, "sentence number", 1, 99));
  if (number > total) {
    return Problem{Reason::kOutOfRange, "RTE sentence " + std::to_string(number) + " of " + std::to_string(total)};
  }
  NMEA_TRY(mode, f.one_of(2, "c complete / w working", "cw"));
  Rte r{total, number, mode, f.at(3), {}};
  for (std::size_t i = 4; i < f.size(); ++i) {
    if (!f.empty(i)) r.waypoints.push_back(f.at(i));
  }
  return Message{r};
}

Parsed<Message> decode_wpl(const Fields& f) {
  if (f.size() < 5) return f.need(5);
  NMEA_TRY(lat, lat_lon(f, 0, true));
  NMEA_TRY(lon, lat_lon(f, 2, false));
  if (f.empty(4)) return Problem{Reason::kNotAvailable, f.name(4, "waypoint identifier") + " is empty"};
  return Message{Wpl{lat, lon, f.at(4)}};
}

Parsed<Message> decode_vdm(const Fields& f, bool own) {
  if (f.size() < 6) return f.need(6);
  NMEA_TRY(total, f.integer(0, "fragment count", 1, 9));
  NMEA_TRY(number, f.integer(1, "fragment number", 1, 9));
  if (number > total) {
    return Problem{Reason::kOutOfRange,
                   f.type() + " fragment " + std::to_string(number) + " of " + std::to_string(total)};
  }
  std::optional<int> seq;
  if (!f.empty(2)) {
    NMEA_TRY(s, f.integer(2, "sequential message id", 0, 9));
    seq = s;
  }
  char channel = 0;
  if (!f.empty(3)) {
    NMEA_TRY(c, f.one_of(3, "channel", "AB12"));
    channel = c == '1' ? 'A' : c == '2' ? 'B' : c;
  }
  const std::string& payload = f.at(4);
  if (payload.empty()) return Problem{Reason::kNotAvailable, f.name(4, "payload") + " is empty"};
  for (std::size_t k = 0; k < payload.size(); ++k) {
    const unsigned char c = static_cast<unsigned char>(payload[k]);
    if (c < 0x30 || c > 0x77 || (c > 0x57 && c < 0x60)) {
      return Problem{Reason::kBadField, f.name(4, "payload") + ": character '" + std::string(1, payload[k]) + "' at " +
                                            std::to_string(k + 1) + " is not 6-bit armour"};
    }
  }
  NMEA_TRY(fill, f.integer(5, "fill bits", 0, 5));
  return Message{Vdm{own, total, number, seq, channel, payload, fill}};
}

}  // namespace

Parsed<double> parse_latitude(const std::string& value, const std::string& hemisphere, const std::string& what) {
  if (value.empty() || hemisphere.empty()) return Problem{Reason::kNotAvailable, what + " is empty"};
  if (hemisphere != "N" && hemisphere != "S") {
    return Problem{Reason::kBadField, what + " hemisphere \"" + hemisphere + "\" is not N or S"};
  }
  auto x = degrees_minutes(value, what, 2, 90.0);
  if (!x) return x;
  return hemisphere == "S" ? -x.value() : x.value();
}

Parsed<double> parse_longitude(const std::string& value, const std::string& hemisphere, const std::string& what) {
  if (value.empty() || hemisphere.empty()) return Problem{Reason::kNotAvailable, what + " is empty"};
  if (hemisphere != "E" && hemisphere != "W") {
    return Problem{Reason::kBadField, what + " hemisphere \"" + hemisphere + "\" is not E or W"};
  }
  auto x = degrees_minutes(value, what, 3, 180.0);
  if (!x) return x;
  return hemisphere == "W" ? -x.value() : x.value();
}

Parsed<double> parse_time_of_day(const std::string& value, const std::string& what) {
  if (value.empty()) return Problem{Reason::kNotAvailable, what + " is empty"};
  if (value.size() < 6) return Problem{Reason::kBadField, what + " \"" + value + "\" is not hhmmss(.ss)"};
  for (std::size_t k = 0; k < value.size(); ++k) {
    const char c = value[k];
    if (!((c >= '0' && c <= '9') || (k == 6 && c == '.'))) {
      return Problem{Reason::kBadField, what + " \"" + value + "\" is not hhmmss(.ss)"};
    }
  }
  const int hh = std::atoi(value.substr(0, 2).c_str());
  const int mm = std::atoi(value.substr(2, 2).c_str());
  const double ss = std::atof(value.substr(4).c_str());
  if (hh > 23 || mm > 59 || ss >= 61.0) {
    return Problem{Reason::kOutOfRange, what + " \"" + value + "\" is not a time of day"};
  }
  return hh * 3600.0 + mm * 60.0 + ss;
}

Parsed<Message> decode(const Sentence& s) {
  const Fields f(s);
  const std::string type = s.type();
  if (s.start == '!') {
    if (type == "VDM" || type == "VDO") return decode_vdm(f, type == "VDO");
    return Problem{Reason::kUnknown, "encapsulated sentence type " + s.address + " is not decoded"};
  }
  if (type == "HDT") return decode_hdt(f);
  if (type == "THS") return decode_ths(f);
  if (type == "ROT") return decode_rot(f);
  if (type == "RMC") return decode_rmc(f);
  if (type == "GGA") return decode_gga(f);
  if (type == "VTG") return decode_vtg(f);
  if (type == "XDR") return decode_xdr(f);
  if (type == "PASHR") return decode_pashr(f);
  if (type == "RMB") return decode_rmb(f);
  if (type == "APB") return decode_apb(f);
  if (type == "RTE") return decode_rte(f);
  if (type == "WPL") return decode_wpl(f);
  return Problem{Reason::kUnknown, "sentence type " + s.address + " is not decoded"};
}

Parsed<Message> parse_line(std::string_view line) {
  auto s = parse_sentence(line);
  if (!s) return s.problem();
  return decode(s.value());
}

}  // namespace shipauto::nmea
