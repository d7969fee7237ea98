#include "services/recorder/config.hpp"

#include <map>
#include <set>

#include "idl/idl_texts.hpp"

namespace shipauto::recorder {

using config::Range;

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

  // Our types by default topic name, so a topic entry may give only its name.
  std::map<std::string, std::string> known_types;
  for (const auto& kv : idl::idl_texts()) known_types[kv.first.substr(kv.first.rfind(':') + 1)] = kv.first;

  std::set<std::string> names;
  for (auto t : root.sections("topics")) {
    RecordedTopic rt;
    config::TopicSettings defaults;
    defaults.depth = 1000;  // deep reader history: the recorder must never replace samples
    defaults.max_instances = 1;
    rt.settings = defaults;
    rt.settings.name = t.required_string("name");
    auto known = known_types.find(rt.settings.name);
    rt.type_name = t.string("type", known != known_types.end() ? known->second : "");
    if (rt.type_name.empty()) t.error("type", "required for a topic that is not one of shipauto's (e.g. shipauto::WaveEstimate)");
    rt.keyed = t.boolean("keyed", true);
    const std::string rel = t.choice("reliability", "reliable", {"reliable", "best_effort"});
    rt.settings.reliability = rel == "reliable" ? config::Reliability::kReliable : config::Reliability::kBestEffort;
    const std::string dur = t.choice("durability", "volatile", {"volatile", "transient_local"});
    rt.settings.durability =
        dur == "transient_local" ? config::Durability::kTransientLocal : config::Durability::kVolatile;
    rt.settings.depth = static_cast<int>(t.integer("depth", 1000, 1, 1000000));
    if (!rt.settings.name.empty() && !names.insert(rt.settings.name).second) {
      t.error("name", "topic '" + rt.settings.name + "' listed twice");
    }
    c.topics.push_back(rt);
  }
  if (c.topics.empty()) root.error("topics", "list at least one topic to record");
  doc.finish();
  return c;
}

}  // namespace shipauto::recorder
