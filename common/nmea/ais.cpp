#include "common/nmea/ais.hpp"

#include <cmath>

namespace shipauto::nmea::ais {

namespace {

constexpr const char* kSixBitAscii = "@ABCDEFGHIJKLMNOPQRSTUVWXYZ[\\]^_ !\"#$%&'()*+,-./0123456789:;<=>?";
constexpr std::size_t kMaxFragmentChars = 60;

int unarmour(char c) {
  int v = static_cast<unsigned char>(c) - 48;
  if (v > 40) v -= 8;
  return v;
}
char armour(int v) { return static_cast<char>(v < 40 ? v + 48 : v + 56); }

std::string trim_text(std::string s) {
  while (!s.empty() && (s.back() == '@' || s.back() == ' ')) s.pop_back();
  return s;
}

std::optional<std::string> optional_text(const std::string& s) {
  if (s.empty()) return std::nullopt;
  return s;
}

Problem range(const std::string& what, std::uint32_t mmsi, double value) {
  return Problem{Reason::kOutOfRange,
                 "AIS " + what + " " + std::to_string(value) + " of MMSI " + std::to_string(mmsi) + " is impossible"};
}

Parsed<Report> decode_position(const Bits& b, int type) {
  Position p;
  p.type = type;
  p.mmsi = b.unsigned_at(8, 30);
  const bool class_a = type <= 3;
  const std::size_t min_bits = type == 19 ? 312 : 168;
  if (b.size() < min_bits) {
    return Problem{Reason::kTruncated, "AIS type " + std::to_string(type) + " has " + std::to_string(b.size()) +
                                           " bits, needs " + std::to_string(min_bits)};
  }
  if (class_a) {
    p.nav_status = static_cast<int>(b.unsigned_at(38, 4));
    const int rot = b.signed_at(42, 8);
    if (rot != -128) {
      const double r = std::copysign(std::pow(std::abs(rot) / 4.733, 2.0), rot);
      if (std::abs(rot) < 127) p.rot_dpm = r;  // +-127: turning faster than 5 deg / 30 s, no value
    }
  }
  const std::size_t sog_at = class_a ? 50 : 46;
  const std::uint32_t sog = b.unsigned_at(sog_at, 10);
  if (sog != 1023) p.sog_kn = sog / 10.0;
  const std::int32_t lon = b.signed_at(sog_at + 11, 28);
  const std::int32_t lat = b.signed_at(sog_at + 39, 27);
  const std::uint32_t cog = b.unsigned_at(sog_at + 66, 12);
  const std::uint32_t heading = b.unsigned_at(sog_at + 78, 9);
  const double lon_deg = lon / 600000.0, lat_deg = lat / 600000.0;
  if (lon != 181 * 600000) {
    if (std::abs(lon_deg) > 180.0) return range("longitude", p.mmsi, lon_deg);
    p.lon_deg = lon_deg;
  }
  if (lat != 91 * 600000) {
    if (std::abs(lat_deg) > 90.0) return range("latitude", p.mmsi, lat_deg);
    p.lat_deg = lat_deg;
  }
  if (cog != 3600) {
    if (cog > 3600) return range("course over ground", p.mmsi, cog / 10.0);
    p.cog_deg = cog / 10.0;
  }
  if (heading != 511) {
    if (heading > 359) return range("true heading", p.mmsi, heading);
    p.heading_deg = static_cast<int>(heading);
  }
  if (type == 19) p.name = optional_text(b.text_at(143, 20));
  return Report{p};
}

Parsed<Report> decode_static(const Bits& b, int type) {
  StaticData s;
  s.type = type;
  s.mmsi = b.unsigned_at(8, 30);
  auto dims = [&](std::size_t at) {
    s.to_bow_m = static_cast<int>(b.unsigned_at(at, 9));
    s.to_stern_m = static_cast<int>(b.unsigned_at(at + 9, 9));
    s.to_port_m = static_cast<int>(b.unsigned_at(at + 18, 6));
    s.to_starboard_m = static_cast<int>(b.unsigned_at(at + 24, 6));
  };
  if (type == 5) {
    if (b.size() < 420) {
      return Problem{Reason::kTruncated, "AIS type 5 has " + std::to_string(b.size()) + " bits, needs 424"};
    }
    s.callsign = optional_text(b.text_at(70, 7));
    s.name = optional_text(b.text_at(112, 20));
    s.ship_type = static_cast<int>(b.unsigned_at(232, 8));
    dims(240);
    s.draught_m = b.unsigned_at(294, 8) / 10.0;
    s.destination = optional_text(b.text_at(302, 20));
    return Report{s};
  }
  s.part = static_cast<int>(b.unsigned_at(38, 2));
  if (s.part == 0) {
    if (b.size() < 160)
      return Problem{Reason::kTruncated, "AIS type 24 part A has " + std::to_string(b.size()) + " bits"};
    s.name = optional_text(b.text_at(40, 20));
  } else if (s.part == 1) {
    if (b.size() < 162)
      return Problem{Reason::kTruncated, "AIS type 24 part B has " + std::to_string(b.size()) + " bits"};
    s.ship_type = static_cast<int>(b.unsigned_at(40, 8));
    s.callsign = optional_text(b.text_at(90, 7));
    dims(132);
  } else {
    return Problem{Reason::kOutOfRange, "AIS type 24 part number " + std::to_string(s.part)};
  }
  return Report{s};
}

std::vector<std::string> to_sentences(const Bits& bits, bool own_ship, char channel, int sequence_id) {
  const auto [payload, fill] = bits.payload();
  const std::size_t n = (payload.size() + kMaxFragmentChars - 1) / kMaxFragmentChars;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string part = payload.substr(i * kMaxFragmentChars, kMaxFragmentChars);
    const bool last = i + 1 == n;
    out.push_back(encode_sentence(own_ship ? "AIVDO" : "AIVDM",
                                  {std::to_string(n), std::to_string(i + 1), n > 1 ? std::to_string(sequence_id) : "",
                                   std::string(1, channel), part, std::to_string(last ? fill : 0)},
                                  '!'));
  }
  return out;
}

}  // namespace

Parsed<Bits> Bits::from_payload(const std::string& payload, int fill_bits) {
  Bits b;
  for (char c : payload) b.put_unsigned(static_cast<std::uint32_t>(unarmour(c)), 6);
  if (fill_bits < 0 || fill_bits > 5 || static_cast<std::size_t>(fill_bits) > b.bits_.size()) {
    return Problem{Reason::kBadField, "AIS fill bits " + std::to_string(fill_bits)};
  }
  b.bits_.resize(b.bits_.size() - static_cast<std::size_t>(fill_bits));
  return b;
}

std::uint32_t Bits::unsigned_at(std::size_t start, int width) const {
  std::uint32_t v = 0;
  for (int i = 0; i < width; ++i) {
    const std::size_t k = start + static_cast<std::size_t>(i);
    v = (v << 1) | (k < bits_.size() && bits_[k] ? 1u : 0u);
  }
  return v;
}

std::int32_t Bits::signed_at(std::size_t start, int width) const {
  const std::uint32_t u = unsigned_at(start, width);
  if (u & (1u << (width - 1))) return static_cast<std::int32_t>(u) - static_cast<std::int32_t>(1u << width);
  return static_cast<std::int32_t>(u);
}

std::string Bits::text_at(std::size_t start, int chars) const {
  std::string s;
  for (int i = 0; i < chars; ++i) s += kSixBitAscii[unsigned_at(start + 6 * static_cast<std::size_t>(i), 6)];
  return trim_text(s);
}

void Bits::put_unsigned(std::uint32_t value, int width) {
  for (int i = width - 1; i >= 0; --i) bits_.push_back((value >> i) & 1u);
}

void Bits::put_signed(std::int32_t value, int width) {
  put_unsigned(static_cast<std::uint32_t>(value) & ((width == 32 ? 0u : (1u << width)) - 1u), width);
}

void Bits::put_text(const std::string& text, int chars) {
  const std::string table = kSixBitAscii;
  for (int i = 0; i < chars; ++i) {
    char c = static_cast<std::size_t>(i) < text.size() ? text[static_cast<std::size_t>(i)] : '@';
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    const auto k = table.find(c);
    put_unsigned(k == std::string::npos ? 0u : static_cast<std::uint32_t>(k), 6);
  }
}

std::pair<std::string, int> Bits::payload() const {
  std::string s;
  const std::size_t n = (bits_.size() + 5) / 6;
  for (std::size_t i = 0; i < n; ++i) s += armour(static_cast<int>(unsigned_at(6 * i, 6)));
  return {s, static_cast<int>(n * 6 - bits_.size())};
}

Parsed<Report> decode_payload(const std::string& payload, int fill_bits) {
  auto bits = Bits::from_payload(payload, fill_bits);
  if (!bits) return bits.problem();
  const Bits& b = bits.value();
  if (b.size() < 38) return Problem{Reason::kTruncated, "AIS payload of " + std::to_string(b.size()) + " bits"};
  const int type = static_cast<int>(b.unsigned_at(0, 6));
  switch (type) {
    case 1:
    case 2:
    case 3:
    case 18:
    case 19: return decode_position(b, type);
    case 5:
    case 24: return decode_static(b, type);
    default: return Report{Other{type, b.unsigned_at(8, 30)}};
  }
}

Parsed<std::optional<Assembler::Whole>> Assembler::add(const Vdm& f) {
  using Out = std::optional<Whole>;
  if (f.fragments == 1) return Out{Whole{f.own_ship, f.channel, f.payload, f.fill_bits}};
  const auto key = std::make_pair(f.sequence_id.value_or(-1), f.channel);
  Partial& p = partial_[key];
  if (f.fragment == 1) {
    p = Partial{f.fragments, 2, f.payload};
    return Out{};
  }
  if (p.fragments != f.fragments || p.next != f.fragment) {
    partial_.erase(key);
    return Problem{Reason::kTruncated, "AIS fragment " + std::to_string(f.fragment) + " of " +
                                           std::to_string(f.fragments) + " without the fragments before it"};
  }
  p.payload += f.payload;
  ++p.next;
  if (f.fragment < f.fragments) return Out{};
  Whole w{f.own_ship, f.channel, p.payload, f.fill_bits};
  partial_.erase(key);
  return Out{w};
}

std::vector<std::string> encode_position_report(const Position& p, bool own_ship, char channel) {
  Bits b;
  const bool class_a = p.type <= 3;
  b.put_unsigned(static_cast<std::uint32_t>(p.type), 6);
  b.put_unsigned(0, 2);
  b.put_unsigned(p.mmsi, 30);
  if (class_a) {
    b.put_unsigned(static_cast<std::uint32_t>(p.nav_status), 4);
    int rot = -128;
    if (p.rot_dpm)
      rot = static_cast<int>(std::lround(std::copysign(4.733 * std::sqrt(std::abs(*p.rot_dpm)), *p.rot_dpm)));
    if (rot > 126) rot = 126;
    if (rot < -126 && rot != -128) rot = -126;
    b.put_signed(rot, 8);
  } else {
    b.put_unsigned(0, 8);
  }
  b.put_unsigned(p.sog_kn ? static_cast<std::uint32_t>(std::lround(*p.sog_kn * 10.0)) : 1023u, 10);
  b.put_unsigned(1, 1);  // position accuracy: high
  b.put_signed(p.lon_deg ? static_cast<std::int32_t>(std::lround(*p.lon_deg * 600000.0)) : 181 * 600000, 28);
  b.put_signed(p.lat_deg ? static_cast<std::int32_t>(std::lround(*p.lat_deg * 600000.0)) : 91 * 600000, 27);
  b.put_unsigned(p.cog_deg ? static_cast<std::uint32_t>(std::lround(*p.cog_deg * 10.0)) : 3600u, 12);
  b.put_unsigned(p.heading_deg ? static_cast<std::uint32_t>(*p.heading_deg) : 511u, 9);
  b.put_unsigned(60, 6);  // time stamp: not available
  if (class_a) {
    b.put_unsigned(0, 2);   // manoeuvre indicator
    b.put_unsigned(0, 3);   // spare
    b.put_unsigned(0, 1);   // RAIM
    b.put_unsigned(0, 19);  // radio status
  } else if (p.type == 18) {
    b.put_unsigned(0, 2);
    b.put_unsigned(1, 1);  // CS unit
    b.put_unsigned(0, 5);
    b.put_unsigned(0, 1);   // RAIM
    b.put_unsigned(0, 20);  // radio status
  } else {                  // 19
    b.put_unsigned(0, 4);
    b.put_text(p.name.value_or(""), 20);
    b.put_unsigned(0, 8);   // ship type
    b.put_unsigned(0, 30);  // dimensions
    b.put_unsigned(1, 4);   // EPFD GPS
    b.put_unsigned(0, 1);
    b.put_unsigned(1, 1);  // DTE not ready
    b.put_unsigned(0, 1);
    b.put_unsigned(0, 4);
  }
  return to_sentences(b, own_ship, channel, 0);
}

std::vector<std::string> encode_static_report(const StaticData& s, bool own_ship, char channel, int sequence_id) {
  Bits b;
  b.put_unsigned(static_cast<std::uint32_t>(s.type), 6);
  b.put_unsigned(0, 2);
  b.put_unsigned(s.mmsi, 30);
  auto dims = [&] {
    b.put_unsigned(static_cast<std::uint32_t>(s.to_bow_m.value_or(0)), 9);
    b.put_unsigned(static_cast<std::uint32_t>(s.to_stern_m.value_or(0)), 9);
    b.put_unsigned(static_cast<std::uint32_t>(s.to_port_m.value_or(0)), 6);
    b.put_unsigned(static_cast<std::uint32_t>(s.to_starboard_m.value_or(0)), 6);
  };
  if (s.type == 5) {
    b.put_unsigned(0, 2);   // AIS version
    b.put_unsigned(0, 30);  // IMO number
    b.put_text(s.callsign.value_or(""), 7);
    b.put_text(s.name.value_or(""), 20);
    b.put_unsigned(static_cast<std::uint32_t>(s.ship_type.value_or(0)), 8);
    dims();
    b.put_unsigned(1, 4);  // EPFD
    b.put_unsigned(0, 4);  // ETA month, day, hour, minute: not available
    b.put_unsigned(0, 5);
    b.put_unsigned(24, 5);
    b.put_unsigned(60, 6);
    b.put_unsigned(static_cast<std::uint32_t>(std::lround(s.draught_m.value_or(0.0) * 10.0)), 8);
    b.put_text(s.destination.value_or(""), 20);
    b.put_unsigned(0, 1);
    b.put_unsigned(0, 1);
  } else {  // 24
    b.put_unsigned(static_cast<std::uint32_t>(s.part), 2);
    if (s.part == 0) {
      b.put_text(s.name.value_or(""), 20);
    } else {
      b.put_unsigned(static_cast<std::uint32_t>(s.ship_type.value_or(0)), 8);
      b.put_text("", 7);  // vendor id
      b.put_text(s.callsign.value_or(""), 7);
      dims();
      b.put_unsigned(0, 6);
    }
  }
  return to_sentences(b, own_ship, channel, sequence_id);
}

}  // namespace shipauto::nmea::ais
