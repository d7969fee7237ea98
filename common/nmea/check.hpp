#pragma once

#include <istream>
#include <map>
#include <string>

#include "common/nmea/ais.hpp"
#include "common/nmea/problem.hpp"

namespace shipauto::nmea {

// What `shipauto nmea check` reports about a log: every line framed, decoded and, for AIS,
// reassembled and decoded to a report.
struct CheckReport {
  long long lines = 0;                       // non-empty lines
  long long decoded = 0;                     // sentences that decoded to a value
  std::map<std::string, long long> by_type;  // framed sentences per type ("RMC", "PASHR", "VDM")
  std::map<int, long long> ais_by_message;   // decoded AIS reports per message type
  RejectCounts rejects;
  struct First {
    long long line = 0;
    std::string detail;
  };
  std::map<Reason, First> first;  // the first problem of each kind
  void reject(Reason r, long long line, const std::string& detail);
};

// Checks one line (line_no counts from 1 for messages).
class Checker {
 public:
  void add_line(const std::string& line, long long line_no);
  const CheckReport& report() const { return report_; }

 private:
  CheckReport report_;
  ais::Assembler assembler_;
};

CheckReport check_stream(std::istream& in);

}  // namespace shipauto::nmea
