#include "common/dds/shm_ports.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

namespace shipauto::dds {

namespace fs = std::filesystem;

namespace {

constexpr unsigned kPortBase = 7400;
constexpr unsigned kDomainGain = 250;
const std::string kPrefix = "fastrtps_port";

// The port N of a name `fastrtps_port<N>` (digits only: not the `_el`, `_sl` or mutex files).
std::optional<unsigned> port_of(const std::string& name) {
  if (name.compare(0, kPrefix.size(), kPrefix) != 0 || name.size() == kPrefix.size() ||
      name.size() > kPrefix.size() + 6)
    return std::nullopt;
  unsigned port = 0;
  for (std::size_t i = kPrefix.size(); i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return std::nullopt;
    port = port * 10 + static_cast<unsigned>(name[i] - '0');
  }
  return port;
}

// Empty string when the file is an initialised segment, else what is wrong with it.
std::string broken_state(const fs::path& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return std::string();  // gone (or unreadable): nothing to do
  if (size < 4) return "empty";
  std::ifstream in(path, std::ios::binary);
  std::uint32_t state = 2;
  if (!in.read(reinterpret_cast<char*>(&state), sizeof state)) return std::string();
  switch (state) {
    case 0: return "uninitialised";
    case 1: return "initialising";
    case 2: return std::string();
    case 3: return "corrupted";
    default: return std::string();  // not a layout we know: leave it to Fast DDS
  }
}

// A segment's name: `fastrtps_` and 16 lower-case hex digits.
bool is_segment_name(const std::string& name) {
  const std::string prefix = "fastrtps_";
  if (name.size() != prefix.size() + 16 || name.compare(0, prefix.size(), prefix) != 0) return false;
  for (std::size_t i = prefix.size(); i < name.size(); ++i)
    if (!((name[i] >= '0' && name[i] <= '9') || (name[i] >= 'a' && name[i] <= 'f'))) return false;
  return true;
}

bool older_than(const fs::path& path, std::chrono::milliseconds age) {
  std::error_code ec;
  const auto written = fs::last_write_time(path, ec);
  return !ec && fs::file_time_type::clock::now() - written >= age;
}

// A file's birth time in ns, when the file system records it.
std::optional<std::int64_t> birth_ns(const fs::path& path) {
  struct statx st {};
  if (::statx(AT_FDCWD, path.c_str(), AT_SYMLINK_NOFOLLOW, STATX_BTIME, &st) != 0 || !(st.stx_mask & STATX_BTIME))
    return std::nullopt;
  return static_cast<std::int64_t>(st.stx_btime.tv_sec) * 1000000000 + st.stx_btime.tv_nsec;
}

enum class LockState { kHeld, kRemoved, kGone, kError };  // kHeld: held by a live owner, or not ours

// Takes the lock file's flock without waiting; if no process held it, removes `also` and then
// the lock file itself while holding it, so no owner can take it in between.
LockState remove_if_unheld(const fs::path& lock, const std::vector<fs::path>& also, std::string* error) {
  // Another user's files (in the sticky /dev/shm) are theirs to clean up.
  struct stat st {};
  if (::lstat(lock.c_str(), &st) != 0) return LockState::kGone;
  if (::geteuid() != 0 && st.st_uid != ::geteuid()) return LockState::kHeld;
  const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    if (errno == ENOENT) return LockState::kGone;
    *error = lock.string() + ": " + std::strerror(errno);
    return LockState::kError;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK) return LockState::kHeld;
    *error = lock.string() + ": flock: " + std::strerror(err);
    return LockState::kError;
  }
  LockState state = LockState::kRemoved;
  for (const fs::path& p : also) {
    std::error_code ec;
    fs::remove(p, ec);
    if (ec) {
      *error = p.string() + ": " + ec.message();
      state = LockState::kError;
    }
  }
  std::error_code ec;
  fs::remove(lock, ec);
  if (ec) {
    *error = lock.string() + ": " + ec.message();
    state = LockState::kError;
  }
  ::close(fd);
  return state;
}

}  // namespace

bool is_domain_port(unsigned port, int domain_id) {
  if (domain_id < 0) return false;
  const unsigned lo = kPortBase + kDomainGain * static_cast<unsigned>(domain_id);
  return port >= lo && port < lo + kDomainGain;
}

std::vector<BrokenPort> clear_broken_shm_ports(int domain_id, const std::string& directory,
                                               std::chrono::milliseconds settle) {
  std::vector<BrokenPort> suspects;
  std::error_code ec;
  for (fs::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto port = port_of(name);
    if (!port || !is_domain_port(*port, domain_id)) continue;
    std::string state = broken_state(it->path());
    if (!state.empty()) suspects.push_back({it->path().string(), std::move(state), false, {}});
  }
  if (suspects.empty()) return suspects;
  // A live creator initialises its file in microseconds: watch the suspects for `settle`.
  const auto deadline = std::chrono::steady_clock::now() + settle;
  for (;;) {
    bool any = false;
    for (BrokenPort& p : suspects) {
      if (p.state.empty()) continue;
      p.state = broken_state(p.path);
      any = any || !p.state.empty();
    }
    if (!any || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<BrokenPort> out;
  for (BrokenPort& p : suspects) {
    if (p.state.empty()) continue;
    std::error_code rm;
    p.removed = fs::remove(p.path, rm);
    if (rm) p.error = rm.message();
    out.push_back(std::move(p));
  }
  return out;
}

ShmCleanup release_dead_shm_locks(int domain_id, const std::string& directory, std::chrono::milliseconds min_age) {
  ShmCleanup out;
  const fs::path dir(directory);
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    names.push_back(it->path().filename().string());
  for (const std::string& name : names) {
    if (name.size() < 4 || name.compare(name.size() - 3, 3, "_el") != 0) continue;
    const std::string base = name.substr(0, name.size() - 3);
    const fs::path lock = dir / name;
    const fs::path file = dir / base;
    if (!older_than(lock, min_age)) continue;
    std::string error;
    LockState state = LockState::kHeld;
    if (const auto port = port_of(base); port && is_domain_port(*port, domain_id)) {
      // Created after its reader took the lock: the writers regenerated it and write to it.
      const auto port_born = birth_ns(file), lock_born = birth_ns(lock);
      if (port_born && lock_born && *port_born > *lock_born) {
        state = remove_if_unheld(lock, {}, &error);
        if (state == LockState::kRemoved) out.released_ports.push_back(*port);
      } else {
        state = remove_if_unheld(lock, {file}, &error);
        if (state == LockState::kRemoved) out.removed_ports.push_back(*port);
      }
    } else if (is_segment_name(base)) {
      state = remove_if_unheld(lock, {file}, &error);
      if (state == LockState::kRemoved) out.removed_segments.push_back(base);
    }
    if (state == LockState::kError) out.errors.push_back(error);
  }
  return out;
}

}  // namespace shipauto::dds
