#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/nmea/problem.hpp"

namespace shipauto::nmea {

// IEC 61162-1: at most 82 characters from the start delimiter to the CR LF inclusive.
inline constexpr std::size_t kMaxSentenceChars = 82;

// IEC 61162-1 tag block `\s:src,c:1700000000,n:7*hh\` in front of a sentence (61162-450
// datagrams carry one on every sentence). Only the parameters shipauto uses are named;
// every parameter is kept in `params` in order.
struct TagBlock {
  std::vector<std::pair<char, std::string>> params;
  std::optional<std::string> source;        // s: source identifier (talker id + number, e.g. "GP0001")
  std::optional<std::string> destination;   // d:
  std::optional<std::int64_t> unix_time_s;  // c: UNIX time, seconds (also accepted in ms when > 1e11)
  std::optional<std::int64_t> line_count;   // n:
  std::optional<std::string> group;         // g: "x-y-id" sentence grouping
  std::optional<std::string> text;          // t:
};

// One framed sentence: `$TTFFF,f1,f2*hh` or `!AIVDM,...*hh`, the proprietary form `$PXXX...`
// keeps talker "P" and the rest as formatter.
struct Sentence {
  char start = '$';                 // '$' parametric, '!' encapsulated (AIS)
  std::string address;              // the whole address field, e.g. "GPRMC", "PASHR"
  std::string talker;               // "GP", "HE", "AI"; "P" for proprietary
  std::string formatter;            // "RMC", "HDT"; for proprietary the manufacturer code and type ("ASHR")
  std::vector<std::string> fields;  // after the address field, not including the checksum
  std::optional<TagBlock> tag_block;
  std::string text;  // the sentence as received, without tag block and line end

  // "RMC", or "PASHR" for proprietary sentences: the key for per-type counts.
  std::string type() const { return talker == "P" ? address : formatter; }
};

// XOR of the bytes (between '$'/'!' and '*', or in a tag block between '\' and '*').
std::uint8_t checksum(std::string_view body);

// Frames one line: an optional tag block, then the sentence. A trailing CR LF or LF is
// tolerated (and not counted as content twice); the checksum is required and verified.
Parsed<Sentence> parse_sentence(std::string_view line);

// Parses the inside of a tag block, `s:GP0001,c:1700000000*hh` (without the backslashes).
Parsed<TagBlock> parse_tag_block(std::string_view inside);

// `$` + address + `,f...` + `*hh` + CR LF. Throws std::invalid_argument when a field holds a
// reserved character (`$ ! * \ , ^ ~` or CR/LF) or the result exceeds 82 characters.
std::string encode_sentence(const std::string& address, const std::vector<std::string>& fields, char start = '$');
// A tag block `\s:SRC,c:TIME*hh\` (parameters in the given order, each "k:value").
std::string encode_tag_block(const std::vector<std::pair<char, std::string>>& params);

// IEC 61162-450: a UDP datagram starts with "UdPbC\0" and holds one or more sentences, each
// with a tag block. Plain datagrams (no header) of one or more CR LF-separated sentences are
// accepted too. Returns the lines (empty lines dropped) and whether the header was present.
struct Datagram {
  bool iec_61162_450 = false;
  std::vector<std::string> lines;
};
Datagram split_datagram(std::string_view bytes);
inline constexpr std::string_view kUdPbCHeader{"UdPbC\0", 6};

}  // namespace shipauto::nmea
