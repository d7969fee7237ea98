#pragma once
// Reader of wave-elevation CSV files for `shipauto calc wave`.
//
// Format: a header line naming the columns t_s, sensor_id, x_m, y_m, elevation_m (each once,
// in any order, nothing else), then one row per sensor sample:
//   t_s          sample time [s], any origin
//   sensor_id    non-empty text; a sensor's position must be the same on all its rows
//   x_m, y_m     hull frame position of the measured surface point [m], x forward, y starboard
//   elevation_m  surface elevation, up [m]
// Fields are separated by ',' and may be enclosed in double quotes ("" inside quotes is one
// quote). Spaces and tabs around fields, a UTF-8 byte-order mark, CRLF line ends and blank
// lines are accepted. Numbers must be finite decimal numbers. t_s must be non-decreasing
// over the rows of the file (globally, not only per sensor), so that "the end of the file"
// is its last time.
//
// Pure: text in, rows or the first error (with its 1-based line) out. It never throws for
// any input bytes (only std::bad_alloc can escape) and never reads outside the text, so it
// can be a libFuzzer target as is.

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shipauto::cli {

struct WaveCsvRow {
  double t_s = 0;
  std::size_t sensor = 0;  // index into WaveCsv::sensors
  double elevation_m = 0;
  std::size_t line = 0;  // 1-based line of the file
};

struct WaveCsvSensor {
  std::string id;
  double x_m = 0;  // forward
  double y_m = 0;  // starboard
  std::size_t first_line = 0;
  std::size_t samples = 0;
};

struct WaveCsvError {
  std::size_t line = 0;  // 1-based; 0 when the file could not be read at all
  std::string message;
};

struct WaveCsv {
  std::vector<WaveCsvSensor> sensors;  // in order of first appearance
  std::vector<WaveCsvRow> rows;        // in file order, t_s non-decreasing
  std::size_t header_line = 0;         // 1-based line of the header (after any blank lines)
  std::size_t lines = 0;               // physical lines in the text
  std::optional<WaveCsvError> error;   // set: the rows and sensors are incomplete; do not use
};

// The header the format expects (for messages).
inline constexpr const char* kWaveCsvHeader = "t_s,sensor_id,x_m,y_m,elevation_m";

WaveCsv parse_wave_csv(std::string_view text);

// Reads the whole stream, then parse_wave_csv(); a read error is reported at line 0.
WaveCsv read_wave_csv(std::istream& in);

}  // namespace shipauto::cli
