#include "common/nmea/sentence.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace shipauto::nmea {

namespace {

bool printable(unsigned char c) { return c >= 0x20 && c <= 0x7e; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string hex2(std::uint8_t v) {
  char buf[3];
  std::snprintf(buf, sizeof buf, "%02X", v);
  return buf;
}

std::string shown(std::string_view s) {
  std::string out;
  for (unsigned char c : s.substr(0, 40)) {
    if (printable(c)) {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

// Checks "*hh" at the end of `s`; returns the body before '*' or a Problem.
Parsed<std::string_view> split_checksum(std::string_view s, std::string_view what, bool tag) {
  const auto star = s.rfind('*');
  if (star == std::string_view::npos || star + 3 != s.size()) {
    return Problem{tag ? Reason::kBadTagBlock : Reason::kTruncated,
                   std::string(what) + " has no *hh checksum at its end: \"" + shown(s) + "\""};
  }
  const int hi = hex_value(s[star + 1]);
  const int lo = hex_value(s[star + 2]);
  if (hi < 0 || lo < 0) {
    return Problem{tag ? Reason::kBadTagBlock : Reason::kBadChecksum,
                   std::string(what) + " checksum \"" + std::string(s.substr(star + 1)) + "\" is not two hex digits"};
  }
  const std::string_view body = s.substr(tag ? 0 : 1, star - (tag ? 0 : 1));
  const std::uint8_t want = static_cast<std::uint8_t>(hi * 16 + lo);
  const std::uint8_t got = checksum(body);
  if (want != got) {
    return Problem{
        tag ? Reason::kBadTagBlock : Reason::kBadChecksum,
        std::string(what) + " checksum *" + std::string(s.substr(star + 1)) + " but the characters give *" + hex2(got)};
  }
  return s.substr(0, star);
}

std::vector<std::string> split_fields(std::string_view s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = s.find(',', start);
    if (comma == std::string_view::npos) {
      out.emplace_back(s.substr(start));
      return out;
    }
    out.emplace_back(s.substr(start, comma - start));
    start = comma + 1;
  }
}

bool reserved(char c) {
  return c == '$' || c == '!' || c == '*' || c == '\\' || c == ',' || c == '^' || c == '~' || c == '\r' || c == '\n';
}

}  // namespace

std::uint8_t checksum(std::string_view body) {
  std::uint8_t x = 0;
  for (char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

Parsed<TagBlock> parse_tag_block(std::string_view inside) {
  auto body = split_checksum(inside, "tag block", true);
  if (!body) return body.problem();
  TagBlock tb;
  for (const std::string& p : split_fields(body.value())) {
    if (p.size() < 2 || p[1] != ':') {
      return Problem{Reason::kBadTagBlock, "tag block parameter \"" + shown(p) + "\" is not of the form k:value"};
    }
    const char key = p[0];
    const std::string value = p.substr(2);
    tb.params.emplace_back(key, value);
    auto integer = [&](std::optional<std::int64_t>& out) -> bool {
      std::int64_t v = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (ec != std::errc() || ptr != value.data() + value.size() || v < 0) return false;
      out = v;
      return true;
    };
    switch (key) {
      case 's': tb.source = value; break;
      case 'd': tb.destination = value; break;
      case 'g': tb.group = value; break;
      case 't': tb.text = value; break;
      case 'c':
        if (!integer(tb.unix_time_s)) {
          return Problem{Reason::kBadTagBlock, "tag block c: \"" + shown(value) + "\" is not a UNIX time"};
        }
        if (*tb.unix_time_s > 100000000000LL) *tb.unix_time_s /= 1000;  // sent in milliseconds
        break;
      case 'n':
        if (!integer(tb.line_count)) {
          return Problem{Reason::kBadTagBlock, "tag block n: \"" + shown(value) + "\" is not a line count"};
        }
        break;
      default: break;  // r:, x:, and others: kept in params
    }
  }
  return tb;
}

Parsed<Sentence> parse_sentence(std::string_view line) {
  // Line ends: CR LF, LF, or a lone CR.
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (!printable(static_cast<unsigned char>(line[i]))) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "byte 0x%02X at column %zu", static_cast<unsigned char>(line[i]), i + 1);
      return Problem{Reason::kBinaryNoise, std::string(buf) + " is not printable ASCII"};
    }
  }
  std::optional<TagBlock> tag;
  if (!line.empty() && line.front() == '\\') {
    const auto end = line.find('\\', 1);
    if (end == std::string_view::npos) {
      return Problem{Reason::kBadTagBlock, "tag block has no closing backslash: \"" + shown(line) + "\""};
    }
    auto tb = parse_tag_block(line.substr(1, end - 1));
    if (!tb) return tb.problem();
    tag = std::move(tb).value();
    line.remove_prefix(end + 1);
  }
  if (line.empty()) return Problem{Reason::kTruncated, "empty line"};
  if (line.front() != '$' && line.front() != '!') {
    return Problem{Reason::kBinaryNoise, "line does not start with '$' or '!': \"" + shown(line) + "\""};
  }
  if (line.size() + 2 > kMaxSentenceChars) {
    return Problem{Reason::kTooLong, std::to_string(line.size() + 2) + " characters with CR LF, more than " +
                                         std::to_string(kMaxSentenceChars) + " (IEC 61162-1)"};
  }
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '$' || line[i] == '!') {
      return Problem{Reason::kTruncated, std::string("a second start delimiter '") + line[i] + "' at column " +
                                             std::to_string(i + 1) + ": a sentence cut off by the next"};
    }
  }
  auto body = split_checksum(line, "sentence", false);
  if (!body) return body.problem();
  Sentence s;
  s.start = line.front();
  s.text = std::string(line);
  std::vector<std::string> fields = split_fields(body.value().substr(1));
  s.address = fields.front();
  fields.erase(fields.begin());
  s.fields = std::move(fields);
  for (char c : s.address) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) {
      return Problem{Reason::kBadField, "address field \"" + shown(s.address) + "\" is not upper-case letters/digits"};
    }
  }
  if (s.address.size() >= 2 && s.address[0] == 'P') {
    s.talker = "P";
    s.formatter = s.address.substr(1);
  } else if (s.address.size() == 5) {
    s.talker = s.address.substr(0, 2);
    s.formatter = s.address.substr(2);
  } else {
    return Problem{Reason::kBadField, "address field \"" + shown(s.address) +
                                          "\" is neither talker+formatter (5 characters) nor proprietary (P...)"};
  }
  s.tag_block = std::move(tag);
  return s;
}

std::string encode_sentence(const std::string& address, const std::vector<std::string>& fields, char start) {
  std::string body = address;
  for (char c : address) {
    if (reserved(c) || !printable(static_cast<unsigned char>(c))) throw std::invalid_argument("bad address " + address);
  }
  for (const std::string& f : fields) {
    for (char c : f) {
      if (reserved(c) || !printable(static_cast<unsigned char>(c))) {
        throw std::invalid_argument("field \"" + f + "\" of " + address + " holds a reserved character");
      }
    }
    body += ',';
    body += f;
  }
  std::string out;
  out += start;
  out += body;
  out += '*';
  out += hex2(checksum(body));
  out += "\r\n";
  if (out.size() > kMaxSentenceChars) {
    throw std::invalid_argument(address + " sentence of " + std::to_string(out.size()) + " characters exceeds 82");
  }
  return out;
}

std::string encode_tag_block(const std::vector<std::pair<char, std::string>>& params) {
  std::string body;
  for (const auto& [k, v] : params) {
    if (!body.empty()) body += ',';
    body += k;
    body += ':';
    body += v;
  }
  return "\\" + body + "*" + hex2(checksum(body)) + "\\";
}

Datagram split_datagram(std::string_view bytes) {
  Datagram d;
  if (bytes.substr(0, kUdPbCHeader.size()) == kUdPbCHeader) {
    d.iec_61162_450 = true;
    bytes.remove_prefix(kUdPbCHeader.size());
  }
  std::size_t start = 0;
  while (start < bytes.size()) {
    auto end = bytes.find('\n', start);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(start, end - start);
    while (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty()) d.lines.emplace_back(line);
    start = end + 1;
  }
  return d;
}

}  // namespace shipauto::nmea
