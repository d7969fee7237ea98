#pragma once

// The reference tables of tests/data/reference/ as rows of named cells, for the tests.

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace shipauto::test {

using CsvRow = std::map<std::string, std::string>;

// Rows of a CSV file with a header line (no quoting; CRLF tolerated; blank lines skipped).
inline std::vector<CsvRow> read_csv(const std::string& path) {
  std::vector<CsvRow> rows;
  std::ifstream in(path);
  std::string line;
  auto chomp = [](std::string& l) {
    while (!l.empty() && (l.back() == '\r' || l.back() == '\n')) l.pop_back();
  };
  if (!std::getline(in, line)) return rows;
  chomp(line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  while (std::getline(in, line)) {
    chomp(line);
    if (line.empty()) continue;
    CsvRow row;
    std::stringstream ss(line);
    std::string cell;
    for (const auto& name : header) {
      if (!std::getline(ss, cell, ',')) cell.clear();
      row[name] = cell;
    }
    rows.push_back(row);
  }
  return rows;
}

// A cell as a number; "nan" is NaN.
inline double num(const std::string& s) { return s == "nan" ? std::nan("") : std::stod(s); }

}  // namespace shipauto::test
