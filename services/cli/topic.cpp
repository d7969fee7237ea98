#include "services/cli/topic.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <memory>

#include "common/dds/endpoint_status.hpp"
#include "common/dds/participant.hpp"
#include "common/runtime/exit_codes.hpp"
#include "common/runtime/run_loop.hpp"
#include "common/runtime/signal_watcher.hpp"
#include "common/runtime/systemd_notifier.hpp"
#include "services/cli/finite.hpp"
#include "services/cli/topic_graph.hpp"
#include "services/cli/topic_hz.hpp"
#include "services/recorder/raw_type.hpp"

namespace shipauto::cli {

namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

config::DdsSettings settings(int domain_id) {
  config::DdsSettings s;
  s.domain_id = domain_id;
  return s;
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// A participant that only listens to discovery, and, once a writer of the topic is known, a
// reader of that writer's type name as raw bytes (the recorder's RawType: no type knowledge).
class RateProbe {
 public:
  RateProbe(const TopicHzOptions& o, runtime::RunLoop& loop)
      : topic_(o.topic),
        graph_([&loop] { loop.wake(); }),
        participant_(settings(o.domain_id), "shipauto-topic-hz", &graph_),
        listener_(o.topic, [&loop] { loop.wake(); }),
        window_(o.window) {
    graph_.ignore_participant(dds::guid_prefix_text(participant_.get()->guid().guidPrefix));
  }
  ~RateProbe() {
    if (reader_ != nullptr) participant_.subscriber()->delete_datareader(reader_);
  }

  // Creates the reader once a writer of the topic was discovered; true when it exists.
  bool subscribe(std::ostream& err) {
    if (reader_ != nullptr) return true;
    const auto w = graph_.writer_of(topic_);
    if (!w) return false;
    fdds::Topic* topic = participant_.topic(topic_, fdds::TypeSupport(new recorder::RawType(w->type_name, w->keyed)));
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    // BEST_EFFORT and VOLATILE match every writer whatever it offers, and a TRANSIENT_LOCAL
    // writer's history (old samples in one burst) would distort the rate.
    qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    recorder::set_raw_history(qos, 1000);  // every key in the raw type's one instance
    reader_ = participant_.subscriber()->create_datareader(topic, qos, &listener_, fdds::StatusMask::all());
    if (reader_ == nullptr) throw std::runtime_error("cannot create a reader on " + topic_);
    err << "topic hz: " << topic_ << " (" << w->type_name << ")" << std::endl;
    return true;
  }

  // Adds what arrived to the window; the number of samples taken.
  std::uint64_t take() {
    if (reader_ == nullptr) return 0;
    std::uint64_t n = 0;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      // Fast DDS stamps a sample when it is received, before the loop thread wakes up.
      std::int64_t stamp = info.reception_timestamp.to_ns();
      if (stamp <= 0) {
        stamp =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count();
      }
      window_.add(stamp);
      ++n;
    }
    return n;
  }

  const RateWindow& window() const { return window_; }

 private:
  std::string topic_;
  TopicGraph graph_;  // outlives participant_, which calls it
  dds::Participant participant_;
  dds::ReaderListener listener_;
  fdds::DataReader* reader_ = nullptr;
  recorder::RawSample sample_;
  RateWindow window_;
};

}  // namespace

int topic_list_command(const TopicListOptions& o, std::ostream& out, std::ostream& err) {
  spdlog::set_level(spdlog::level::warn);  // the list is the output
  TopicGraph graph;
  // Before the participant: its threads inherit the blocked signals (SignalWatcher).
  runtime::SignalWatcher signals([&graph](const char*) { graph.interrupt(); });
  std::unique_ptr<dds::Participant> participant;
  try {
    participant = std::make_unique<dds::Participant>(settings(o.domain_id), "shipauto-topic-list", &graph);
  } catch (const std::exception& e) {
    err << "shipauto topic list: " << e.what() << std::endl;
    return runtime::kExitRuntimeFailure;
  }
  graph.ignore_participant(dds::guid_prefix_text(participant->get()->guid().guidPrefix));
  graph.wait_settled(seconds(o.settle_s), seconds(o.wait_s));
  const auto topics = graph.summary();
  participant.reset();
  out << (o.json ? format_topic_list_json(topics) + "\n" : format_topic_list(topics));
  out.flush();
  return runtime::kExitOk;
}

int topic_hz_command(const TopicHzOptions& o, std::ostream& out, std::ostream& err) {
  if (o.topic.empty()) {
    err << "shipauto topic hz: the topic name is empty" << std::endl;
    return runtime::kExitBadConfig;
  }
  spdlog::set_level(spdlog::level::warn);
  runtime::RunLoop loop;
  runtime::SignalWatcher signals([&loop](const char* name) { loop.request_stop(name); });
  runtime::SystemdNotifier notifier;
  std::unique_ptr<RateProbe> probe;
  try {
    probe = std::make_unique<RateProbe>(o, loop);
  } catch (const std::exception& e) {
    err << "shipauto topic hz: " << e.what() << std::endl;
    return runtime::kExitRuntimeFailure;
  }
  const auto start = Clock::now();
  auto last_print = start;
  std::uint64_t since_print = 0;
  bool said_waiting = false;
  runtime::RunLoop::Handlers handlers;
  handlers.on_wake = [&] {
    if (probe->subscribe(err)) since_print += probe->take();
  };
  handlers.on_tick = [&] {
    const auto now = Clock::now();
    if (now - last_print >= std::chrono::seconds(1)) {
      last_print = now;
      const auto stats = probe->window().stats();
      if (since_print > 0) {
        // The first sample alone has no period yet: nothing to print.
        if (stats) out << format_rate(o.topic, *stats, probe->window().samples(), o.json) << std::endl;
      } else if (!probe->subscribe(err)) {
        if (!said_waiting)
          err << "topic hz: no writer of " << o.topic << " on domain " << o.domain_id << " yet" << std::endl;
        said_waiting = true;
      } else if (!o.json && probe->window().samples() > 0) {
        out << "no new messages" << std::endl;
      }
      since_print = 0;
    }
    if (o.duration_s > 0 && now - start >= seconds(o.duration_s)) loop.request_stop("duration reached");
  };
  handlers.tick_period = std::chrono::milliseconds(100);
  loop.run(handlers, notifier);
  if (loop.failed()) return runtime::kExitRuntimeFailure;
  // --duration ran out with nothing measured: a script asking for a rate gets a failure.
  if (o.duration_s > 0 && loop.stop_reason() == "duration reached" && probe->window().samples() == 0) {
    err << "topic hz: no sample of " << o.topic << " on domain " << o.domain_id << " in " << o.duration_s << " s ("
        << (probe->subscribe(err) ? "a writer was found, but it sent nothing" : "no writer of it") << ")" << std::endl;
    return runtime::kExitRuntimeFailure;
  }
  return runtime::kExitOk;
}

void add_topic_command(CLI::App& app, Action& action) {
  auto* topic = app.add_subcommand("topic", "live discovery on a DDS domain: list the topics, measure a topic's rate");
  topic->require_subcommand(1);

  auto l = std::make_shared<TopicListOptions>();
  auto* list = topic->add_subcommand("list", "topics of the domain with their types and writer/reader counts");
  list->footer(
      "From Fast DDS discovery (a participant listener): prints once nothing was discovered, changed or removed "
      "for --settle S seconds, or when --wait S seconds have passed, whichever comes first (SIGINT/SIGTERM: at "
      "once). Only the other participants' endpoints are counted, one line per topic and type: "
      "NAME  TYPE  writers W  readers R.\n");
  list->add_option("--domain", l->domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  list->add_option("--wait", l->wait_s, "wait at most S seconds for discovery to settle")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  list->add_option("--settle", l->settle_s, "settled: no discovery change for S seconds")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  list->add_flag("--json", l->json, "a JSON array of {name, type, writers, readers}");
  list->callback([&action, l] { action = [l] { return topic_list_command(*l, std::cout, std::cerr); }; });

  auto h = std::make_shared<TopicHzOptions>();
  auto* hz = topic->add_subcommand(
      "hz", "receive rate of a topic (any type) once a second: mean rate, min/max/std dev of the period");
  hz->footer(
      "It waits for a writer of TOPIC, subscribes with that writer's type name as raw bytes (BEST_EFFORT, "
      "VOLATILE: it matches every writer) and times the samples by their reception timestamps; runs until "
      "SIGINT/SIGTERM or --duration.\n");
  hz->add_option("topic", h->topic, "topic name, e.g. OwnShipState")->required();
  hz->add_option("--domain", h->domain_id, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  hz->add_option("--window", h->window, "statistics over the last N periods")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}))
      ->capture_default_str();
  hz->add_option("--duration", h->duration_s, "stop after S seconds (0: until a signal)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  hz->add_flag("--json", h->json,
               "one JSON object per second: topic, rate_hz, min_s, max_s, std_dev_s, window, samples");
  hz->callback([&action, h] { action = [h] { return topic_hz_command(*h, std::cout, std::cerr); }; });
}

}  // namespace shipauto::cli
