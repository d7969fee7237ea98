#pragma once

// What the fault tests measure with: Fast DDS readers that timestamp every sample and
// status change in their listener, a participant watcher, and looks at /dev/shm and /proc.

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"

namespace shipauto::test {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

inline double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// A reader with the QoS `settings` describe (the one a real consumer requests) that
// records, with the time its listener ran, every sample, missed deadline, liveliness
// change and (un)match. Queries give the first event after a moment (a kill, a restart).
template <typename PubSubType>
class Probe : public fdds::DataReaderListener {
 public:
  using Sample = typename PubSubType::type;
  struct Received {
    Clock::time_point at;
    Sample sample;
  };
  struct Liveliness {
    Clock::time_point at;
    int alive, not_alive, alive_change, not_alive_change;
  };
  struct Match {
    Clock::time_point at;
    int current, change;
  };

  Probe(dds::Participant& participant, const config::TopicSettings& settings)
      : participant_(participant), settings_(settings) {
    fdds::Topic* topic = participant.topic(settings.name, fdds::TypeSupport(new PubSubType()));
    reader_ =
        participant.subscriber()->create_datareader(topic, dds::reader_qos(settings), this, fdds::StatusMask::all());
    if (reader_ == nullptr) throw std::runtime_error("cannot create a probe reader on " + settings.name);
  }
  ~Probe() override { participant_.subscriber()->delete_datareader(reader_); }
  Probe(const Probe&) = delete;
  Probe& operator=(const Probe&) = delete;

  const std::string& name() const { return settings_.name; }
  const config::TopicSettings& settings() const { return settings_; }

  void on_data_available(fdds::DataReader* reader) override {
    Sample s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      samples_.push_back({Clock::now(), s});
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    deadlines_.push_back(Clock::now());
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    liveliness_.push_back(
        {Clock::now(), s.alive_count, s.not_alive_count, s.alive_count_change, s.not_alive_count_change});
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    std::lock_guard<std::mutex> lock(mutex_);
    matches_.push_back({Clock::now(), s.current_count, s.current_count_change});
  }

  std::optional<Clock::time_point> first_deadline_missed_after(Clock::time_point t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& d : deadlines_) {
      if (d > t) return d;
    }
    return std::nullopt;
  }
  // A writer stopped being alive for this reader: on_liveliness_changed (its liveliness
  // lease expired, or it went away), or, with an infinite requested lease, where Fast DDS
  // 2.9 reports no liveliness change at all, its unmatching (its participant's lease expired).
  std::optional<Clock::time_point> first_liveliness_lost_after(Clock::time_point t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<Clock::time_point> first;
    for (const auto& l : liveliness_) {
      if (l.at > t && (l.not_alive_change > 0 || l.alive_change < 0)) {
        first = l.at;
        break;
      }
    }
    for (const auto& m : matches_) {
      if (m.at > t && m.change < 0 && (!first || m.at < *first)) {
        first = m.at;
        break;
      }
    }
    return first;
  }
  std::optional<Clock::time_point> first_unmatched_after(Clock::time_point t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& m : matches_) {
      if (m.at > t && m.change < 0) return m.at;
    }
    return std::nullopt;
  }
  std::optional<Clock::time_point> first_sample_after(Clock::time_point t,
                                                      const std::function<bool(const Sample&)>& pred = nullptr) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& r : samples_) {
      if (r.at > t && (!pred || pred(r.sample))) return r.at;
    }
    return std::nullopt;
  }
  std::optional<Received> first_received_after(Clock::time_point t,
                                               const std::function<bool(const Sample&)>& pred = nullptr) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& r : samples_) {
      if (r.at > t && (!pred || pred(r.sample))) return r;
    }
    return std::nullopt;
  }
  std::optional<Clock::time_point> last_sample_before(Clock::time_point t) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<Clock::time_point> last;
    for (const auto& r : samples_) {
      if (r.at < t) last = r.at;
    }
    return last;
  }
  std::size_t samples_between(Clock::time_point from, Clock::time_point to) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const auto& r : samples_) n += (r.at > from && r.at < to) ? 1 : 0;
    return n;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  std::optional<Sample> last() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_.empty()) return std::nullopt;
    return samples_.back().sample;
  }

 private:
  dds::Participant& participant_;
  config::TopicSettings settings_;
  fdds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::vector<Received> samples_;
  std::vector<Clock::time_point> deadlines_;
  std::vector<Liveliness> liveliness_;
  std::vector<Match> matches_;
};

// Remote participants as a DomainParticipantListener sees them: DISCOVERED minus
// REMOVED/DROPPED, and which are known now (GUID prefix -> name, and the pid Fast DDS puts
// into the prefix).
class ParticipantCounter : public fdds::DomainParticipantListener {
 public:
  struct Known {
    std::string name;
    std::uint16_t pid;  // low 16 bits
  };
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    const auto& v = info.info.m_guid.guidPrefix.value;
    // Fast DDS 2.9: bytes 4..5 of the prefix are the low 16 bits of the creating process's
    // id (little endian), bytes 6..7 random (measured: pid 26153 -> 29.66.e5.8f).
    const std::uint16_t pid = static_cast<std::uint16_t>(v[4] | v[5] << 8);
    std::lock_guard<std::mutex> lock(mutex_);
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT:
        ++discovered_;
        known_[guid.str()] = {info.info.m_participantName.to_string(), pid};
        break;
      case Status::REMOVED_PARTICIPANT:
        ++removed_;
        known_.erase(guid.str());
        break;
      case Status::DROPPED_PARTICIPANT:
        ++dropped_;
        known_.erase(guid.str());
        break;
      default: break;
    }
    max_count_ = std::max(max_count_, count_locked());
  }
  // DISCOVERED - REMOVED - DROPPED.
  long count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_locked();
  }
  long max_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return max_count_;
  }
  std::map<std::string, Known> known() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return known_;
  }
  std::string summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::ostringstream s;
    s << discovered_ << " discovered, " << removed_ << " removed, " << dropped_ << " dropped; known:";
    for (const auto& kv : known_) s << " " << kv.second.name << "[pid " << kv.second.pid << "]";
    return s.str();
  }

 private:
  long count_locked() const { return discovered_ - removed_ - dropped_; }
  mutable std::mutex mutex_;
  long discovered_ = 0, removed_ = 0, dropped_ = 0, max_count_ = 0;
  std::map<std::string, Known> known_;
};

// ---- /dev/shm: the files of Fast DDS's shared-memory transport ----------------------------
//
// Per participant: a segment `fastrtps_<16 hex>` with its lock `fastrtps_<16 hex>_el`, and
// per listening port `fastrtps_port<N>`, `fastrtps_port<N>_el` and the mutex
// `sem.fastrtps_port<N>_mutex`; N is the RTPS port, 7400 + 250 * domain + offset, so port
// files belong to a domain. A live owner holds an flock on each `_el` file; that is how
// `fastdds shm clean` tells a zombie from a file in use.

const std::string kShmDir = "/dev/shm";

inline bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

inline bool is_fastdds_shm_file(const std::string& name) {
  return starts_with(name, "fastrtps_") || starts_with(name, "sem.fastrtps_") ||
         starts_with(name, "fast_datasharing") || starts_with(name, "fastdds_");
}

inline std::set<std::string> list_shm() {
  std::set<std::string> out;
  if (DIR* d = opendir(kShmDir.c_str())) {
    while (dirent* e = readdir(d)) {
      if (is_fastdds_shm_file(e->d_name)) out.insert(e->d_name);
    }
    closedir(d);
  }
  return out;
}

// The RTPS port in a port file's name, if it is one.
inline std::optional<int> shm_port_of(const std::string& name) {
  const auto at = name.find("fastrtps_port");
  if (at == std::string::npos) return std::nullopt;
  std::size_t i = at + std::string("fastrtps_port").size();
  int port = 0;
  bool digits = false;
  while (i < name.size() && name[i] >= '0' && name[i] <= '9') {
    port = port * 10 + (name[i++] - '0');
    digits = true;
  }
  if (!digits) return std::nullopt;
  return port;
}

inline bool shm_file_of_domain(const std::string& name, int domain) {
  const auto port = shm_port_of(name);
  return port && *port >= 7400 + 250 * domain && *port < 7400 + 250 * (domain + 1);
}

inline std::set<std::string> shm_files_of_domain(int domain) {
  std::set<std::string> out;
  for (const auto& f : list_shm()) {
    if (shm_file_of_domain(f, domain)) out.insert(f);
  }
  return out;
}

// What `fastdds shm clean` tests: can an exclusive flock be taken right now?
inline bool shm_file_locked(const std::string& name) {
  const int fd = open((kShmDir + "/" + name).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool locked = flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  close(fd);
  return locked;
}

// /dev/shm files that process `pid` has mapped or open.
inline std::set<std::string> shm_files_held_by(const std::string& pid) {
  std::set<std::string> out;
  const std::string prefix = kShmDir + "/";
  std::ifstream maps("/proc/" + pid + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find(prefix);
    if (at == std::string::npos || line.find(" (deleted)") != std::string::npos) continue;
    out.insert(line.substr(at + prefix.size()));
  }
  const std::string fd_dir = "/proc/" + pid + "/fd";
  if (DIR* d = opendir(fd_dir.c_str())) {
    while (dirent* e = readdir(d)) {
      char target[4096];
      const ssize_t n = readlink((fd_dir + "/" + e->d_name).c_str(), target, sizeof(target) - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (starts_with(t, prefix) && t.find(" (deleted)") == std::string::npos) out.insert(t.substr(prefix.size()));
    }
    closedir(d);
  }
  return out;
}

inline std::set<std::string> shm_files_held_by(pid_t pid) { return shm_files_held_by(std::to_string(pid)); }

// /dev/shm files any live process has mapped or open.
inline std::set<std::string> shm_files_held_by_anyone() {
  std::set<std::string> out;
  if (DIR* d = opendir("/proc")) {
    while (dirent* e = readdir(d)) {
      const std::string pid = e->d_name;
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      for (auto& f : shm_files_held_by(pid)) out.insert(f);
    }
    closedir(d);
  }
  return out;
}

// The name of the `_el` lock file that guards a segment or port file (the file itself for
// a lock file; `sem.fastrtps_portN_mutex` -> `fastrtps_portN_el`).
inline std::string shm_lock_file_of(const std::string& name) {
  std::string base = name;
  if (starts_with(base, "sem.") && base.size() > 10 && base.compare(base.size() - 6, 6, "_mutex") == 0) {
    base = base.substr(4, base.size() - 10);
  }
  if (base.size() > 3 && base.compare(base.size() - 3, 3, "_el") == 0) return base;
  return base + "_el";
}

inline bool shm_lock_file_exists(const std::string& name) {
  return std::filesystem::exists(kShmDir + "/" + shm_lock_file_of(name));
}

// A file "in use": mapped or open by a live process, or its lock file (or itself) locked.
inline bool shm_file_in_use(const std::string& name, const std::set<std::string>& held) {
  if (held.count(name)) return true;
  std::string base = name;
  if (starts_with(base, "sem.") && base.size() > 10 && base.compare(base.size() - 6, 6, "_mutex") == 0) {
    base = base.substr(4, base.size() - 10);
  }
  if (base.size() > 3 && base.compare(base.size() - 3, 3, "_el") == 0) base = base.substr(0, base.size() - 3);
  return held.count(base) || held.count(base + "_el") || shm_file_locked(base + "_el");
}

// `fastdds shm clean`'s rule (/usr/share/fastdds/shm/clean.py) in C++, for the files
// `may_touch` allows: a segment or port whose `_el` lock file nobody holds is a zombie;
// remove it with its lock file (and a port's mutex). Returns the files removed. The real
// tool costs about 0.5 s of CPU per run here (Python start-up), too much before each of
// a hundred restarts on two cores; the tests run the real tool before and after a storm.
inline std::vector<std::string> clean_shm_like_fastdds(const std::function<bool(const std::string&)>& may_touch) {
  std::vector<std::string> removed;
  auto remove = [&](const std::string& name) {
    if (unlink((kShmDir + "/" + name).c_str()) == 0) removed.push_back(name);
  };
  for (const auto& f : list_shm()) {
    if (f.size() < 4 || f.compare(f.size() - 3, 3, "_el") != 0 || !may_touch(f)) continue;
    const std::string base = f.substr(0, f.size() - 3);
    const bool port = starts_with(base, "fastrtps_port");
    const bool segment = !port && starts_with(base, "fastrtps_") && base.size() == std::string("fastrtps_").size() + 16;
    if (!port && !segment) continue;
    if (shm_file_locked(f)) continue;
    remove(base);
    remove(f);
    if (port) remove("sem." + base + "_mutex");
  }
  return removed;
}

// ---- /proc: zombies ---------------------------------------------------------------------

// Children of this process in state Z (exited, not reaped).
inline std::vector<pid_t> zombie_children() {
  std::vector<pid_t> out;
  const pid_t self = getpid();
  if (DIR* d = opendir("/proc")) {
    while (dirent* e = readdir(d)) {
      const std::string pid = e->d_name;
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream in("/proc/" + pid + "/stat");
      std::string stat;
      std::getline(in, stat);
      const auto close_paren = stat.rfind(')');  // the command may hold spaces and parentheses
      if (close_paren == std::string::npos) continue;
      std::istringstream rest(stat.substr(close_paren + 1));
      char state = 0;
      long ppid = 0;
      rest >> state >> ppid;
      if (state == 'Z' && ppid == self) out.push_back(static_cast<pid_t>(std::stol(pid)));
    }
    closedir(d);
  }
  return out;
}

// True when every thread of `pid` is stopped (state T), i.e. SIGSTOP has taken effect.
inline bool all_threads_stopped(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return false;
  bool all = true, any = false;
  while (dirent* e = readdir(d)) {
    const std::string tid = e->d_name;
    if (tid.empty() || tid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(dir + "/" + tid + "/stat");
    std::string stat;
    std::getline(in, stat);
    const auto close_paren = stat.rfind(')');
    if (close_paren == std::string::npos || close_paren + 2 >= stat.size()) continue;
    any = true;
    const char state = stat[close_paren + 2];
    if (state != 'T' && state != 't') all = false;
  }
  closedir(d);
  return any && all;
}

}  // namespace shipauto::test
