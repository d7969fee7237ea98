#include "services/cli/replay.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/participant.hpp"
#include "common/runtime/exit_codes.hpp"
#include "common/runtime/signal_watcher.hpp"
#include "services/cli/finite.hpp"
#include "services/cli/recording_reader.hpp"
#include "services/recorder/raw_type.hpp"

namespace shipauto::cli {

namespace {

// The handle for a recorded `instance_handle` column: its 16 bytes, or nil (the raw
// type's constant handle) when it is empty, has another size or is all zeros.
eprosima::fastrtps::rtps::InstanceHandle_t handle_from_bytes(const std::vector<std::uint8_t>& bytes) {
  eprosima::fastrtps::rtps::InstanceHandle_t h;
  if (bytes.size() != 16) return h;
  bool zero = true;
  for (auto b : bytes) zero = zero && b == 0;
  if (zero) return h;
  for (std::size_t i = 0; i < 16; ++i) h.value[i] = bytes[i];
  return h;
}

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// Set by SIGINT/SIGTERM; sleeps end early when it is set.
class StopFlag {
 public:
  void request(const std::string& reason) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stop_) reason_ = reason;
      stop_ = true;
    }
    cv_.notify_all();
  }
  bool requested() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return stop_;
  }
  std::string reason() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return reason_;
  }
  // False when stopped before `until`.
  bool sleep_until(Clock::time_point until) {
    std::unique_lock<std::mutex> lock(mutex_);
    return !cv_.wait_until(lock, until, [this] { return stop_; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::string reason_;
};

struct TopicWriter {
  RecordedTopic topic;
  std::unique_ptr<dds::WriterListener> listener;
  fdds::DataWriter* writer = nullptr;
  std::uint64_t sent = 0;
  std::uint64_t failed = 0;
};

fdds::DataWriterQos writer_qos(const RecordedQos& q) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  qos.durability().kind = q.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  if (q.reliable) {
    // KEEP_ALL: a sample is never replaced before every matched reader acknowledged it
    // (KEEP_LAST would drop unacknowledged samples when replaying fast). Unlimited
    // instances (per-key recorded handles) require unlimited samples in Fast DDS 2.9;
    // the history is bounded by the recording anyway.
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 200000000);
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples = 0;
    qos.resource_limits().max_instances = 0;
    qos.resource_limits().max_samples_per_instance = 0;
  } else {
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = q.depth;
    qos.resource_limits().max_samples = 0;
    qos.resource_limits().max_instances = 0;
    qos.resource_limits().max_samples_per_instance = 0;
  }
  if (q.deadline_ms > 0) qos.deadline().period = eprosima::fastrtps::Duration_t(q.deadline_ms * 1e-3);
  if (q.liveliness_lease_ms > 0) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(q.liveliness_lease_ms * 1e-3);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(q.liveliness_lease_ms * 0.5e-3);
  }
  qos.data_sharing().off();
  return qos;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

std::optional<double> parse_rate(const std::string& text) {
  if (text == "max") return 0.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || !(v >= 0) || v > 1e6) return std::nullopt;
  return v;
}

std::vector<std::string> split_topic_list(const std::string& text) {
  std::vector<std::string> names;
  std::string current;
  auto push = [&] {
    const auto b = current.find_first_not_of(" \t");
    if (b != std::string::npos) names.push_back(current.substr(b, current.find_last_not_of(" \t") - b + 1));
    current.clear();
  };
  for (char c : text) {
    if (c == ',') {
      push();
    } else {
      current += c;
    }
  }
  push();
  return names;
}

int replay_command(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  const auto rate = parse_rate(o.rate);
  if (!rate) {
    err << "shipauto replay: --rate " << o.rate << ": expected a number >= 0 or \"max\"" << std::endl;
    return runtime::kExitBadConfig;
  }
  std::unique_ptr<RecordingReader> rec;
  try {
    rec = std::make_unique<RecordingReader>(o.file);
  } catch (const RecordingError& e) {
    err << "shipauto replay: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }

  // The topics to replay.
  std::vector<RecordedTopic> selected;
  if (o.topics.empty()) {
    selected = rec->topics();
  } else {
    const auto wanted = split_topic_list(o.topics);
    std::vector<std::string> unknown;
    std::set<std::string> known;
    for (const auto& t : rec->topics()) known.insert(t.name);
    for (const auto& w : wanted) {
      if (!known.count(w)) unknown.push_back(w);
    }
    if (wanted.empty() || !unknown.empty()) {
      err << "shipauto replay: "
          << (wanted.empty() ? std::string("--topics is empty") : "unknown topic(s) in --topics: " + join(unknown))
          << " (" << o.file << " has: " << join(std::vector<std::string>(known.begin(), known.end())) << ")"
          << std::endl;
      return runtime::kExitBadConfig;
    }
    const std::set<std::string> w(wanted.begin(), wanted.end());
    for (const auto& t : rec->topics()) {
      if (w.count(t.name)) selected.push_back(t);
    }
  }

  std::int64_t total = 0;
  std::vector<RecordedTopic> with_samples;
  try {
    for (const auto& t : selected) {
      const auto n = rec->count_samples({t.id});
      if (n > 0) with_samples.push_back(t);
      total += n;
    }
  } catch (const RecordingError& e) {
    err << "shipauto replay: " << e.what() << std::endl;
    return runtime::kExitBadConfig;
  }
  if (total == 0) {
    out << "replay: " << o.file << " holds no samples of the selected topics; nothing to replay" << std::endl;
    return runtime::kExitOk;
  }
  int domain = o.domain_id;
  if (domain < 0) {
    const auto recorded = rec->domain_id();
    if (!recorded) out << "replay: the recording names no domain; using domain 0" << std::endl;
    domain = recorded.value_or(0);
  }

  spdlog::set_level(spdlog::level::warn);  // progress lines are the output
  StopFlag stop;
  runtime::SignalWatcher signals([&stop](const char* name) { stop.request(name); });  // before any DDS entity

  std::unique_ptr<dds::Participant> participant;
  std::map<std::int64_t, std::unique_ptr<TopicWriter>> writers;  // by topic id
  auto cleanup = [&] {
    for (auto& [id, w] : writers) {
      if (w->writer != nullptr) participant->publisher()->delete_datawriter(w->writer);
      w->writer = nullptr;
    }
    writers.clear();
    participant.reset();
  };
  try {
    config::DdsSettings settings;
    settings.domain_id = domain;
    participant = std::make_unique<dds::Participant>(settings, "shipauto-replay");
    std::set<std::string> names;
    for (const auto& t : with_samples) {
      if (!names.insert(t.name).second) {
        err << "shipauto replay: " << t.name << " is recorded with more than one type; skipping its " << t.type_name
            << " samples" << std::endl;
        total -= rec->count_samples({t.id});
        continue;
      }
      auto w = std::make_unique<TopicWriter>();
      w->topic = t;
      w->listener = std::make_unique<dds::WriterListener>(t.name);
      fdds::Topic* topic = participant->topic(t.name, fdds::TypeSupport(new recorder::RawType(t.type_name, t.keyed)));
      w->writer = participant->publisher()->create_datawriter(topic, writer_qos(parse_recorded_qos(t.qos)),
                                                              w->listener.get(), fdds::StatusMask::all());
      if (w->writer == nullptr) throw std::runtime_error("cannot create a writer on " + t.name);
      writers[t.id] = std::move(w);
    }
  } catch (const std::exception& e) {
    err << "shipauto replay: " << e.what() << std::endl;
    cleanup();
    return runtime::kExitRuntimeFailure;
  }
  std::vector<std::int64_t> ids;
  ids.reserve(writers.size());
  for (const auto& [id, w] : writers) ids.push_back(id);

  out << fmt::format("replay: {} sample(s) of {} topic(s) from {} on domain {}, rate {}{}", total, writers.size(),
                     o.file, domain, *rate > 0 ? fmt::format("x{}", *rate) : std::string("max"),
                     o.loop ? ", looping" : "")
      << std::endl;

  // Wait (bounded) until every writer has matched at least one reader.
  const auto wait_end =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.wait_s));
  auto unmatched = [&] {
    std::vector<std::string> names;
    for (const auto& [id, w] : writers) {
      if (w->listener->counters().matched_readers.load() <= 0) names.push_back(w->topic.name);
    }
    return names;
  };
  while (!unmatched().empty() && Clock::now() < wait_end && !stop.requested()) {
    stop.sleep_until(std::min(wait_end, Clock::now() + std::chrono::milliseconds(20)));
  }
  if (const auto missing = unmatched(); !missing.empty() && !stop.requested()) {
    out << "replay: no reader matched yet for " << join(missing) << "; replaying anyway" << std::endl;
  }

  std::uint64_t sent = 0, failed = 0, pass = 0;
  const auto started = Clock::now();
  auto next_progress =
      started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.progress_s));
  auto progress = [&] {
    out << fmt::format("replay: {}/{} sample(s) sent ({:.0f} %){}", sent - pass * static_cast<std::uint64_t>(total),
                       total, 100.0 * static_cast<double>(sent - pass * static_cast<std::uint64_t>(total)) / total,
                       o.loop ? fmt::format(", pass {}", pass + 1) : "")
        << std::endl;
  };
  recorder::RawSample sample;
  // How late each paced write was against its due time (the recorded timing over --rate):
  // what an operator needs to trust a timed replay on a busy machine.
  std::vector<double> late_ms;
  std::uint64_t early = 0;
  try {
    do {
      const auto t0 = Clock::now();
      std::int64_t first_ns = 0;
      bool first = true;
      rec->for_each_sample(ids, [&](const StoredSample& s) {
        if (stop.requested()) return false;
        if (first) {
          first_ns = s.reception_timestamp_ns;
          first = false;
        }
        if (*rate > 0) {
          const double offset_s = static_cast<double>(s.reception_timestamp_ns - first_ns) * 1e-9 / *rate;
          const auto due = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(offset_s));
          if (!stop.sleep_until(due)) return false;
          const auto now = Clock::now();
          if (now < due) ++early;
          late_ms.push_back(std::chrono::duration<double, std::milli>(now - due).count());
        }
        auto& w = *writers.at(s.topic_id);
        sample.payload = s.payload;
        sample.handle = handle_from_bytes(s.instance_handle);
        // A full history makes write() fail after max_blocking_time: retry (up to ~10 s).
        bool ok = w.writer->write(&sample);
        for (int retry = 0; !ok && retry < 50 && !stop.requested(); ++retry) ok = w.writer->write(&sample);
        if (ok) {
          ++w.sent;
        } else {
          ++w.failed;
          ++failed;
        }
        ++sent;
        if (Clock::now() >= next_progress) {
          progress();
          next_progress += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.progress_s));
        }
        return true;
      });
      if (!stop.requested() && o.loop) ++pass;
    } while (o.loop && !stop.requested());
  } catch (const RecordingError& e) {
    err << "shipauto replay: " << e.what() << std::endl;
    cleanup();
    return runtime::kExitRuntimeFailure;
  }

  // Let reliable readers acknowledge the last samples before the writers go.
  for (const auto& [id, w] : writers) {
    if (w->listener->counters().matched_readers.load() > 0) {
      w->writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    }
  }
  const double took = std::chrono::duration<double>(Clock::now() - started).count();
  if (stop.requested()) {
    out << fmt::format("replay: stopped by {} after {} sample(s) in {:.1f} s", stop.reason(), sent, took) << std::endl;
  } else {
    out << fmt::format("replay: done: {} sample(s) sent on {} topic(s) in {:.1f} s", sent, writers.size(), took)
        << std::endl;
  }
  if (!late_ms.empty()) {
    std::sort(late_ms.begin(), late_ms.end());
    const auto at = [&](double q) {
      return late_ms[std::min(late_ms.size() - 1, static_cast<std::size_t>(q * late_ms.size()))];
    };
    out << fmt::format(
               "replay: timing: written {:.2f} / {:.2f} / {:.2f} ms after the due time (p50 / p99 / max of {}), "
               "{} early",
               at(0.5), at(0.99), late_ms.back(), late_ms.size(), early)
        << std::endl;
  }
  for (const auto& [id, w] : writers) {
    out << fmt::format("replay: {} ({}): {} sent{}", w->topic.name, w->topic.type_name, w->sent,
                       w->failed ? fmt::format(", {} not written", w->failed) : "")
        << std::endl;
  }
  cleanup();
  return failed > 0 ? runtime::kExitRuntimeFailure : runtime::kExitOk;
}

void add_replay_command(CLI::App& app, Action& action) {
  auto o = std::make_shared<ReplayOptions>();
  auto* cmd = app.add_subcommand("replay", "republish a recording's payloads byte-exact with the recorded timing");
  cmd->add_option("file", o->file, "recording (SQLite)")->required();
  cmd->add_option("--rate", o->rate, "speed factor (2: twice as fast; 0 or max: as fast as possible)");
  cmd->add_option("--topics", o->topics, "comma-separated topic names (default: every topic)");
  cmd->add_flag("--loop", o->loop, "start again at the end, until SIGINT/SIGTERM");
  cmd->add_option("--domain", o->domain_id, "DDS domain id (default: the recording's)")->check(CLI::Range(0, 232));
  cmd->add_option("--wait", o->wait_s, "longest wait in s for readers to match before the first sample")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 3600.0));
  cmd->add_option("--progress", o->progress_s, "seconds between progress lines")
      ->check(finite_number())
      ->check(CLI::Range(0.1, 3600.0));
  cmd->callback([&action, o] { action = [o] { return replay_command(*o, std::cout, std::cerr); }; });
}

}  // namespace shipauto::cli
