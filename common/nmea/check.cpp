#include "common/nmea/check.hpp"

#include <string>

namespace shipauto::nmea {

void CheckReport::reject(Reason r, long long line, const std::string& detail) {
  rejects.add(r);
  first.try_emplace(r, First{line, detail});
}

void Checker::add_line(const std::string& raw, long long line_no) {
  std::string line = raw;
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  if (line.empty()) return;
  ++report_.lines;
  auto framed = parse_sentence(line);
  if (!framed) {
    report_.reject(framed.problem().reason, line_no, framed.problem().detail);
    return;
  }
  ++report_.by_type[framed.value().type()];
  auto message = decode(framed.value());
  if (!message) {
    report_.reject(message.problem().reason, line_no, message.problem().detail);
    return;
  }
  ++report_.decoded;
  if (const auto* vdm = std::get_if<Vdm>(&message.value())) {
    auto whole = assembler_.add(*vdm);
    if (!whole) {
      report_.reject(whole.problem().reason, line_no, whole.problem().detail);
      return;
    }
    if (!whole.value()) return;
    auto ais = ais::decode_payload(whole.value()->payload, whole.value()->fill_bits);
    if (!ais) {
      report_.reject(ais.problem().reason, line_no, ais.problem().detail);
      return;
    }
    std::visit([&](const auto& r) { ++report_.ais_by_message[r.type]; }, ais.value());
  }
}

CheckReport check_stream(std::istream& in) {
  Checker c;
  std::string line;
  long long n = 0;
  while (std::getline(in, line)) c.add_line(line, ++n);
  return c.report();
}

}  // namespace shipauto::nmea
