#include "services/recorder/config.hpp"

#include <fnmatch.h>

#include <map>
#include <set>

#include "idl/idl_texts.hpp"

namespace shipauto::recorder {

using config::Range;

bool TopicRule::matches(const std::string& topic_name, const std::string& type_name) const {
  if (exact) return topic == topic_name && (type == "*" || type == type_name);
  return fnmatch(topic.c_str(), topic_name.c_str(), 0) == 0 && fnmatch(type.c_str(), type_name.c_str(), 0) == 0;
}

const TopicRule* RecorderConfig::rule_for(const std::string& topic_name, const std::string& type_name) const {
  for (const auto& b : block) {
    if (b.matches(topic_name, type_name)) return nullptr;
  }
  // Explicit entries (appended last) win over patterns, so their caps apply.
  const TopicRule* found = nullptr;
  for (const auto& a : allow) {
    if (!a.matches(topic_name, type_name)) continue;
    if (a.exact) return &a;
    if (found == nullptr) found = &a;
  }
  return found;
}

namespace {

// A pattern fnmatch accepts: non-empty and without an unterminated `[`.
void check_pattern(config::Section& s, const std::string& key, const std::string& pattern) {
  if (pattern.empty()) {
    s.error(key, "must not be empty (use \"*\" for any)");
    return;
  }
  int depth = 0;
  for (char c : pattern) {
    if (c == '[') ++depth;
    if (c == ']' && depth > 0) --depth;
  }
  if (depth != 0) s.error(key, "unterminated '[' in pattern '" + pattern + "'");
}

std::vector<TopicRule> parse_rules(config::Section& r, const std::string& key) {
  std::vector<TopicRule> rules;
  for (auto s : r.sections(key)) {
    TopicRule rule;
    rule.topic = s.string("topic", "*");
    rule.type = s.string("type", "*");
    check_pattern(s, "topic", rule.topic);
    check_pattern(s, "type", rule.type);
    rules.push_back(rule);
  }
  return rules;
}

}  // namespace

RecorderConfig load_recorder_config(const std::string& path) {
  auto doc = config::Document::load(path);
  auto root = doc.root();
  RecorderConfig c;
  c.common = config::parse_common(root, "recorder");

  auto r = root.section("recorder");
  c.file = config::resolve_relative_to(path, r.string("file", "recording.db"));
  if (c.file.empty()) r.error("file", "must not be empty");
  c.flush_interval_ms = static_cast<int>(r.integer("flush_interval_ms", 200, 1, 60000));
  c.batch_size = static_cast<std::size_t>(r.integer("batch_size", 5000, 1, 1000000));
  c.max_buffer_mb = r.number("max_buffer_mb", 64, Range::closed(1, 16384), "MiB");
  c.rotate_mb = r.number("rotate_mb", 0, Range::closed(0, 1048576), "MiB");
  c.rotate_s = r.number("rotate_s", 0, Range::closed(0, 31622400), "s");
  c.depth = static_cast<int>(r.integer("depth", 1000, 1, 1000000));
  c.allow = parse_rules(r, "allow");
  c.block = parse_rules(r, "block");

  // Our types by default topic name, so a topic entry may give only its name.
  std::map<std::string, std::string> known_types;
  for (const auto& kv : idl::idl_texts()) known_types[kv.first.substr(kv.first.rfind(':') + 1)] = kv.first;

  std::set<std::string> names;
  for (auto t : root.sections("topics")) {
    TopicRule rule;
    rule.exact = true;
    rule.topic = t.required_string("name");
    auto known = known_types.find(rule.topic);
    // Any type when the name is not one of ours: discovery tells the writer's.
    rule.type = t.string("type", known != known_types.end() ? known->second : "*");
    if (rule.type.empty()) t.error("type", "must not be empty");
    // Accepted for old files; discovery now tells the writer's keyedness.
    (void)t.boolean("keyed", true);
    rule.reliability = t.choice("reliability", "auto", {"auto", "reliable", "best_effort"});
    if (rule.reliability == "auto") rule.reliability.clear();
    rule.durability = t.choice("durability", "auto", {"auto", "volatile", "transient_local"});
    if (rule.durability == "auto") rule.durability.clear();
    rule.depth = static_cast<int>(t.integer("depth", 0, 0, 1000000));
    if (!rule.topic.empty() && !names.insert(rule.topic).second) {
      t.error("name", "topic '" + rule.topic + "' listed twice");
    }
    c.allow.push_back(rule);
  }
  if (c.allow.empty()) {
    root.error("recorder", "nothing to record: give recorder.allow rules or a topics: list");
  }
  doc.finish();
  return c;
}

}  // namespace shipauto::recorder
