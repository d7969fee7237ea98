#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace shipauto::config {

// One problem in a configuration file, with where it is.
struct Issue {
  std::string file;
  int line = 0;     // 1-based; 0 when unknown
  int column = 0;   // 1-based
  std::string key;  // dotted path, e.g. "ship.beam_m"
  std::string message;

  // "file:line:col: key: message"
  std::string to_string() const;
};

// Thrown at start-up when a configuration has problems; carries all of them.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Issue> issues);
  const std::vector<Issue>& issues() const { return issues_; }

 private:
  std::vector<Issue> issues_;
};

// An allowed interval for a number, with its unit for messages.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool contains(double v) const;
  std::string describe(const std::string& unit) const;  // e.g. "> 0 m", "in [0, 232]"
};

struct DocumentState;

// A view on one YAML mapping of a Document. Every read records the key as known; a
// wrong type or an out-of-range value records an Issue and returns the default, so
// that all problems of a file are collected in one pass. Keys never read are reported
// as unknown by Document::finish().
class Section {
 public:
  double number(const std::string& key, double fallback, Range range, const std::string& unit = "");
  double required_number(const std::string& key, Range range, const std::string& unit = "");
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::string required_string(const std::string& key);
  // One of `allowed` (case-sensitive).
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback, Range range,
                              const std::string& unit = "");
  std::vector<std::string> strings(const std::string& key, const std::vector<std::string>& fallback);

  // A nested mapping; a missing key gives an empty section (every read falls back).
  Section section(const std::string& key);
  // A sequence of mappings.
  std::vector<Section> sections(const std::string& key);
  // The keys of this mapping, in file order, for sections whose keys are names (topics:).
  std::vector<std::string> keys() const;
  bool has(const std::string& key) const;

  // Records a problem found by cross-field validation at `key` of this section.
  void error(const std::string& key, const std::string& message);

  const std::string& path() const;
  const std::string& file() const;

 private:
  friend class Document;
  Section(std::shared_ptr<DocumentState> state, std::size_t index) : state_(std::move(state)), index_(index) {}
  std::string child_path(const std::string& key) const;
  bool lookup(const std::string& key, YAML::Node& out);
  void issue_at(const YAML::Node& node, const std::string& key, const std::string& message);

  std::shared_ptr<DocumentState> state_;
  std::size_t index_;
};

// One configuration file. Loading never throws; syntax errors become issues.
class Document {
 public:
  static Document load(const std::string& path);
  static Document parse(const std::string& text, const std::string& name);

  Section root();
  // Records an unknown-key issue for every key of a visited mapping that nobody read.
  // Throws ConfigError if the document has any issue.
  void finish();
  const std::vector<Issue>& issues() const;
  const std::string& file() const;

 private:
  explicit Document(std::shared_ptr<DocumentState> state) : state_(std::move(state)) {}
  std::shared_ptr<DocumentState> state_;
};

// Resolves a path written in a configuration file relative to that file's directory
// (absolute paths are kept).
std::string resolve_relative_to(const std::string& config_file, const std::string& path);

}  // namespace shipauto::config
