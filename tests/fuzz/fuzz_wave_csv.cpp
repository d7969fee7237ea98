// libFuzzer target: the CSV reader of `shipauto calc wave` (parse_wave_csv), with the
// guarantees of wave_csv.hpp checked on every accepted file.
#include <cmath>
#include <string_view>

#include "services/cli/wave_csv.hpp"
#include "tests/fuzz/fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace shipauto::cli;
  const WaveCsv csv = parse_wave_csv(std::string_view(reinterpret_cast<const char*>(data), size));
  if (csv.error) {
    if (csv.error->message.empty() || csv.error->line == 0) __builtin_trap();
    return 0;
  }
  if (csv.header_line == 0 || csv.header_line > csv.lines) __builtin_trap();
  std::size_t samples = 0;
  for (const auto& s : csv.sensors) {
    if (s.id.empty() || !std::isfinite(s.x_m) || !std::isfinite(s.y_m) || s.samples == 0) __builtin_trap();
    samples += s.samples;
  }
  if (samples != csv.rows.size()) __builtin_trap();
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& r = csv.rows[i];
    if (r.sensor >= csv.sensors.size() || !std::isfinite(r.t_s) || !std::isfinite(r.elevation_m)) __builtin_trap();
    if (r.line <= csv.header_line || r.line > csv.lines) __builtin_trap();
    if (i > 0 && (r.t_s < csv.rows[i - 1].t_s || r.line <= csv.rows[i - 1].line)) __builtin_trap();
  }
  return 0;
}
