#include "common/config/document.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

namespace shipauto::config {

namespace {

std::string format_number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

// The scalar text of a node, for messages ("got 'abc'").
std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

std::string Issue::to_string() const {
  std::ostringstream out;
  out << file;
  if (line > 0) out << ':' << line << ':' << column;
  out << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

namespace {
std::string summarize(const std::vector<Issue>& issues) {
  std::string text = std::to_string(issues.size()) + " configuration problem(s):";
  for (const auto& issue : issues) text += "\n  " + issue.to_string();
  return text;
}
}  // namespace

ConfigError::ConfigError(std::vector<Issue> issues)
    : std::runtime_error(summarize(issues)), issues_(std::move(issues)) {}

bool Range::contains(double v) const {
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe(const std::string& unit) const {
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_exclusive ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_exclusive ? ")" : "]") + u;
  }
  if (has_min) return std::string(min_exclusive ? "> " : ">= ") + format_number(min) + u;
  if (has_max) return std::string(max_exclusive ? "< " : "<= ") + format_number(max) + u;
  return "a finite number" + u;
}

struct VisitedMap {
  YAML::Node node;
  std::string path;
  std::set<std::string> known;
};

struct DocumentState {
  std::string file;
  std::vector<Issue> issues;
  std::vector<VisitedMap> maps;
  YAML::Node root;
  // The file could not be read or parsed: that one issue says it all, and the parsers'
  // findings on the empty stand-in ("sensors: at least one ... required") are not added.
  bool unusable = false;

  void add(const YAML::Node& node, const std::string& key, const std::string& message) {
    if (unusable) return;
    Issue issue{file, 0, 0, key, message};
    if (node.IsDefined()) {
      const YAML::Mark mark = node.Mark();
      if (mark.line >= 0) {
        issue.line = mark.line + 1;
        issue.column = mark.column + 1;
      }
    }
    issues.push_back(std::move(issue));
  }

  std::size_t visit(const YAML::Node& node, const std::string& path) {
    maps.push_back(VisitedMap{node, path, {}});
    return maps.size() - 1;
  }
};

std::string Section::child_path(const std::string& key) const {
  const auto& base = state_->maps[index_].path;
  return base.empty() ? key : base + "." + key;
}

const std::string& Section::path() const { return state_->maps[index_].path; }
const std::string& Section::file() const { return state_->file; }

bool Section::lookup(const std::string& key, YAML::Node& out) {
  auto& map = state_->maps[index_];
  map.known.insert(key);
  if (!map.node.IsMap()) return false;
  YAML::Node value = map.node[key];
  if (!value.IsDefined() || value.IsNull()) return false;
  out.reset(value);
  return true;
}

void Section::issue_at(const YAML::Node& node, const std::string& key, const std::string& message) {
  state_->add(node, child_path(key), message);
}

void Section::error(const std::string& key, const std::string& message) {
  auto& map = state_->maps[index_];
  YAML::Node where = map.node;
  if (map.node.IsMap() && map.node[key].IsDefined()) where.reset(map.node[key]);
  state_->add(where, child_path(key), message);
}

bool Section::has(const std::string& key) const {
  const auto& map = state_->maps[index_];
  return map.node.IsMap() && map.node[key].IsDefined() && !map.node[key].IsNull();
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  const auto& map = state_->maps[index_];
  if (!map.node.IsMap()) return out;
  for (const auto& kv : map.node) out.push_back(kv.first.Scalar());
  return out;
}

double Section::number(const std::string& key, double fallback, Range range, const std::string& unit) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  double value = 0.0;
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    issue_at(node, key, "expected a number (" + range.describe(unit) + "), got " + scalar_text(node));
    return fallback;
  }
  if (!std::isfinite(value) || !range.contains(value)) {
    issue_at(node, key, "must be " + range.describe(unit) + ", got " + format_number(value));
    return fallback;
  }
  return value;
}

double Section::required_number(const std::string& key, Range range, const std::string& unit) {
  if (!has(key)) {
    state_->maps[index_].known.insert(key);
    error(key, "required number missing (" + range.describe(unit) + ")");
    return range.contains(0.0) ? 0.0 : (std::isfinite(range.min) ? range.min : range.max);
  }
  return number(key, 0.0, range, unit);
}

std::int64_t Section::integer(const std::string& key, std::int64_t fallback, std::int64_t min, std::int64_t max) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  long long value = 0;
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    value = node.as<long long>();
  } catch (const YAML::Exception&) {
    issue_at(node, key, "expected " + range + ", got " + scalar_text(node));
    return fallback;
  }
  if (value < min || value > max) {
    issue_at(node, key, "must be " + range + ", got " + std::to_string(value));
    return fallback;
  }
  return value;
}

bool Section::boolean(const std::string& key, bool fallback) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  try {
    if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    issue_at(node, key, "expected true or false, got " + scalar_text(node));
    return fallback;
  }
}

std::string Section::string(const std::string& key, const std::string& fallback) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  if (!node.IsScalar()) {
    issue_at(node, key, "expected a string, got " + scalar_text(node));
    return fallback;
  }
  return node.Scalar();
}

std::string Section::required_string(const std::string& key) {
  if (!has(key)) {
    state_->maps[index_].known.insert(key);
    error(key, "required string missing");
    return "";
  }
  return string(key, "");
}

std::string Section::choice(const std::string& key, const std::string& fallback,
                            const std::vector<std::string>& allowed) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  if (!node.IsScalar() || std::find(allowed.begin(), allowed.end(), node.Scalar()) == allowed.end()) {
    issue_at(node, key, "expected one of " + join(allowed, ", ") + ", got " + scalar_text(node));
    return fallback;
  }
  return node.Scalar();
}

std::vector<double> Section::numbers(const std::string& key, const std::vector<double>& fallback, Range range,
                                     const std::string& unit) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  if (!node.IsSequence()) {
    issue_at(node, key, "expected a list of numbers (" + range.describe(unit) + "), got " + scalar_text(node));
    return fallback;
  }
  std::vector<double> out;
  bool bad = false;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    double value = 0.0;
    try {
      if (!item.IsScalar()) throw YAML::BadConversion(item.Mark());
      value = item.as<double>();
    } catch (const YAML::Exception&) {
      issue_at(item, item_key, "expected a number (" + range.describe(unit) + "), got " + scalar_text(item));
      bad = true;
      continue;
    }
    if (!std::isfinite(value) || !range.contains(value)) {
      issue_at(item, item_key, "must be " + range.describe(unit) + ", got " + format_number(value));
      bad = true;
      continue;
    }
    out.push_back(value);
  }
  return bad ? fallback : out;
}

std::vector<std::string> Section::strings(const std::string& key, const std::vector<std::string>& fallback) {
  YAML::Node node;
  if (!lookup(key, node)) return fallback;
  if (!node.IsSequence()) {
    issue_at(node, key, "expected a list of strings, got " + scalar_text(node));
    return fallback;
  }
  std::vector<std::string> out;
  bool bad = false;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    if (!item.IsScalar()) {
      issue_at(item, key + "[" + std::to_string(i) + "]", "expected a string, got " + scalar_text(item));
      bad = true;
      continue;
    }
    out.push_back(item.Scalar());
  }
  return bad ? fallback : out;
}

Section Section::section(const std::string& key) {
  YAML::Node node;
  const std::string path = child_path(key);
  if (!lookup(key, node)) return Section(state_, state_->visit(YAML::Node(YAML::NodeType::Map), path));
  if (!node.IsMap()) {
    issue_at(node, key, "expected a mapping (key: value lines), got " + scalar_text(node));
    return Section(state_, state_->visit(YAML::Node(YAML::NodeType::Map), path));
  }
  return Section(state_, state_->visit(node, path));
}

std::vector<Section> Section::sections(const std::string& key) {
  YAML::Node node;
  std::vector<Section> out;
  if (!lookup(key, node)) return out;
  if (!node.IsSequence()) {
    issue_at(node, key, "expected a list of mappings, got " + scalar_text(node));
    return out;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string item_path = child_path(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) {
      state_->add(item, item_path, "expected a mapping, got " + scalar_text(item));
      continue;
    }
    out.push_back(Section(state_, state_->visit(item, item_path)));
  }
  return out;
}

Document Document::parse(const std::string& text, const std::string& name) {
  auto state = std::make_shared<DocumentState>();
  state->file = name;
  try {
    state->root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    state->issues.push_back(Issue{name, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg});
    state->unusable = true;
    state->root = YAML::Node(YAML::NodeType::Map);
    state->visit(state->root, "");
    return Document(state);
  } catch (const YAML::Exception& e) {
    state->issues.push_back(Issue{name, 0, 0, "", std::string("cannot read YAML: ") + e.what()});
    state->unusable = true;
    state->root = YAML::Node(YAML::NodeType::Map);
    state->visit(state->root, "");
    return Document(state);
  }
  if (state->root.IsNull() || !state->root.IsDefined()) {
    state->issues.push_back(Issue{name, 0, 0, "", "the file is empty; expected a YAML mapping"});
    state->unusable = true;
    state->root = YAML::Node(YAML::NodeType::Map);
  } else if (!state->root.IsMap()) {
    state->add(state->root, "",
               "the top level must be a YAML mapping (key: value lines), got " + scalar_text(state->root));
    state->unusable = true;
    state->root = YAML::Node(YAML::NodeType::Map);
  }
  state->visit(state->root, "");
  return Document(state);
}

Document Document::load(const std::string& path) {
  const auto unreadable = [&path](const std::string& message) {
    auto state = std::make_shared<DocumentState>();
    state->file = path;
    state->issues.push_back(Issue{path, 0, 0, "", message});
    state->unusable = true;
    state->root = YAML::Node(YAML::NodeType::Map);
    state->visit(state->root, "");
    return Document(state);
  };
  const auto reason = [](int error) { return error != 0 ? ": " + std::generic_category().message(error) : ""; };
  if (path.empty()) return unreadable("no file given (the path is empty)");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return unreadable("file not found");
  // E.g. a directory on the way that this user may not search: not "not found".
  if (ec) return unreadable("cannot access the file: " + ec.message());
  if (std::filesystem::is_directory(status)) return unreadable("is a directory, not a file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) return unreadable("cannot open the file for reading" + reason(errno));
  // istream::read turns a failing read (EIO, e.g. /proc/self/mem) into badbit; `text <<
  // in.rdbuf()` would have taken it for the end of an empty file.
  std::string content;
  char buffer[1 << 14];
  errno = 0;
  while (in) {
    in.read(buffer, sizeof buffer);
    content.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return unreadable("cannot read the file" + reason(errno));
  if (content.find('\0') != std::string::npos) {
    return unreadable("not a text file (contains NUL bytes); expected YAML");
  }
  return parse(content, path);
}

Section Document::root() { return Section(state_, 0); }

void Document::finish() {
  for (const auto& map : state_->maps) {
    if (!map.node.IsMap()) continue;
    for (const auto& kv : map.node) {
      const std::string key = kv.first.Scalar();
      if (map.known.count(key) != 0) continue;
      std::vector<std::string> known(map.known.begin(), map.known.end());
      const std::string path = map.path.empty() ? key : map.path + "." + key;
      state_->add(kv.first, path,
                  "unknown key" + (known.empty() ? std::string() : " (known here: " + join(known, ", ") + ")"));
    }
  }
  // One section can be visited twice (read by two parsers); report each key once.
  auto& issues = state_->issues;
  std::stable_sort(issues.begin(), issues.end(), [](const Issue& a, const Issue& b) {
    return std::tie(a.line, a.column) < std::tie(b.line, b.column);
  });
  issues.erase(std::unique(issues.begin(), issues.end(),
                           [](const Issue& a, const Issue& b) {
                             return a.line == b.line && a.column == b.column && a.key == b.key &&
                                    a.message == b.message;
                           }),
               issues.end());
  if (!issues.empty()) throw ConfigError(issues);
}

const std::vector<Issue>& Document::issues() const { return state_->issues; }
const std::string& Document::file() const { return state_->file; }

std::string resolve_relative_to(const std::string& config_file, const std::string& path) {
  if (path.empty()) return path;
  std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  std::filesystem::path base = std::filesystem::path(config_file).parent_path();
  return (base / p).lexically_normal().string();
}

}  // namespace shipauto::config
