#include "services/cli/wave_csv.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <iterator>
#include <system_error>
#include <unordered_map>

namespace shipauto::cli {

namespace {

enum Column : std::size_t { kTime, kSensorId, kX, kY, kElevation, kColumnCount };
constexpr std::array<const char*, kColumnCount> kColumnNames = {"t_s", "sensor_id", "x_m", "y_m", "elevation_m"};

// Longest field text (after escaping) echoed in a message: a fuzzed or binary file must not flood stderr.
constexpr std::size_t kMaxEcho = 40;
constexpr std::size_t kMaxEchoedColumns = 3;

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Field text for a message: quoted, non-printable bytes as \xNN, truncated.
std::string echo(std::string_view s) {
  std::string out = "'";
  std::size_t i = 0;
  for (; i < s.size() && out.size() <= kMaxEcho; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\'') {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (i < s.size()) out += "...";
  return out + "'";
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Splits one line (without its line end) into fields. Empty string: ok; else the error.
std::string split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (true) {
    while (i < n && is_blank(line[i])) ++i;
    std::string field;
    if (i < n && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < n) {
        if (line[i] == '"') {
          if (i + 1 < n && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed) return "unterminated quoted field " + std::to_string(fields.size() + 1);
      while (i < n && is_blank(line[i])) ++i;
      if (i < n && line[i] != ',') return "text after the closing quote of field " + std::to_string(fields.size() + 1);
    } else {
      const std::size_t start = i;
      while (i < n && line[i] != ',') ++i;
      field = std::string(trim(line.substr(start, i - start)));
    }
    fields.push_back(std::move(field));
    if (i >= n) return {};
    ++i;  // the comma; a trailing comma makes one more (empty) field
  }
}

// Parses a whole field as a finite double. Empty string: ok; else the error.
std::string parse_number(const std::string& text, const char* column, double& value) {
  if (text.empty()) return std::string("column ") + column + " is empty";
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (*first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range)
    return std::string("column ") + column + ": number out of range " + echo(text);
  if (ec != std::errc() || ptr != last) return std::string("column ") + column + ": not a number " + echo(text);
  if (!std::isfinite(v)) return std::string("column ") + column + ": value not finite " + echo(text);
  value = v;
  return {};
}

// Maps the header fields to columns. Empty string: ok; else the error.
std::string parse_header(const std::vector<std::string>& fields, std::array<std::size_t, kColumnCount>& index) {
  constexpr std::size_t kUnset = static_cast<std::size_t>(-1);
  index.fill(kUnset);
  std::string unexpected, duplicated;
  std::size_t unexpected_count = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    std::size_t c = 0;
    while (c < kColumnCount && fields[f] != kColumnNames[c]) ++c;
    if (c == kColumnCount) {
      // The first few only: the message stays short whatever the line holds.
      if (unexpected_count < kMaxEchoedColumns) {
        unexpected += (unexpected.empty() ? "" : ", ") + echo(fields[f]);
      } else if (unexpected_count == kMaxEchoedColumns) {
        unexpected += ", ...";
      }
      ++unexpected_count;
    } else if (index[c] != kUnset) {
      duplicated += (duplicated.empty() ? "" : ", ") + std::string(kColumnNames[c]);
    } else {
      index[c] = f;
    }
  }
  std::string missing;
  for (std::size_t c = 0; c < kColumnCount; ++c)
    if (index[c] == kUnset) missing += (missing.empty() ? "" : ", ") + std::string(kColumnNames[c]);
  if (missing.empty() && unexpected.empty() && duplicated.empty()) return {};
  std::string msg = "bad header:";
  if (!missing.empty()) msg += " missing column(s) " + missing + ";";
  if (!unexpected.empty()) msg += " unexpected column(s) " + unexpected + ";";
  if (!duplicated.empty()) msg += " duplicated column(s) " + duplicated + ";";
  return msg + " expected " + kWaveCsvHeader;
}

}  // namespace

WaveCsv parse_wave_csv(std::string_view text) {
  WaveCsv csv;
  const auto fail = [&csv](std::size_t line, std::string message) {
    csv.error = WaveCsvError{line, std::move(message)};
    return std::move(csv);
  };
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM

  std::array<std::size_t, kColumnCount> index{};
  bool have_header = false;
  std::vector<std::string> fields;
  std::unordered_map<std::string, std::size_t> sensor_of;
  double last_t = 0;
  std::size_t last_t_line = 0;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty()) continue;  // blank lines (e.g. at the end) carry nothing

    if (std::string err = split_fields(line, fields); !err.empty()) return fail(line_no, err);
    if (!have_header) {
      if (std::string err = parse_header(fields, index); !err.empty()) return fail(line_no, err);
      have_header = true;
      csv.header_line = line_no;
      continue;
    }
    if (fields.size() != kColumnCount)
      return fail(line_no, "expected " + std::to_string(kColumnCount) + " fields (" + kWaveCsvHeader + "), found " +
                               std::to_string(fields.size()));
    double t = 0, x = 0, y = 0, z = 0;
    for (const auto& [column, target] : {std::pair<Column, double*>{kTime, &t}, {kX, &x}, {kY, &y}, {kElevation, &z}}) {
      if (std::string err = parse_number(fields[index[column]], kColumnNames[column], *target); !err.empty())
        return fail(line_no, err);
    }
    const std::string& id = fields[index[kSensorId]];
    if (id.empty()) return fail(line_no, "column sensor_id is empty");
    if (!csv.rows.empty() && t < last_t)
      return fail(line_no, "t_s " + number_text(t) + " is earlier than t_s " + number_text(last_t) + " on line " +
                               std::to_string(last_t_line) + " (t_s must be non-decreasing over the file)");
    auto [it, inserted] = sensor_of.try_emplace(id, csv.sensors.size());
    if (inserted) {
      csv.sensors.push_back(WaveCsvSensor{id, x, y, line_no, 0});
    } else {
      const WaveCsvSensor& s = csv.sensors[it->second];
      if (s.x_m != x || s.y_m != y)
        return fail(line_no, "sensor " + echo(id) + " at x_m=" + number_text(x) + ", y_m=" + number_text(y) +
                                 " here but at x_m=" + number_text(s.x_m) + ", y_m=" + number_text(s.y_m) +
                                 " on line " + std::to_string(s.first_line) + " (a sensor's position must not change)");
    }
    ++csv.sensors[it->second].samples;
    csv.rows.push_back(WaveCsvRow{t, it->second, z, line_no});
    last_t = t;
    last_t_line = line_no;
  }
  csv.lines = line_no;
  if (!have_header)
    return fail(line_no == 0 ? 1 : line_no, std::string(line_no == 0 ? "empty file" : "no header (only blank lines)") +
                                                "; expected the header " + kWaveCsvHeader);
  return csv;
}

WaveCsv read_wave_csv(std::istream& in) {
  // istream::read sets badbit when the stream buffer fails (EIO, e.g. /proc/self/mem);
  // `buffer << in.rdbuf()` took that for the end of an empty file.
  std::string text;
  char buffer[1 << 14];
  errno = 0;
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) {
    WaveCsv csv;
    csv.error = WaveCsvError{0, errno != 0 ? "read error: " + std::generic_category().message(errno) : "read error"};
    return csv;
  }
  return parse_wave_csv(text);
}

}  // namespace shipauto::cli
