// Tests of the broken SHM port file check (common/dds/shm_ports.hpp) on a scratch directory
// standing in for /dev/shm.

#include "common/dds/shm_ports.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <thread>

namespace shipauto::dds {
namespace {

namespace fs = std::filesystem;

class ShmPorts : public ::testing::Test {
 protected:
  void SetUp() override {
    // On the file system the real files live on (tmpfs; it records birth times).
    dir_ = fs::path(fs::is_directory("/dev/shm") ? "/dev/shm" : fs::temp_directory_path().string()) /
           ("shipauto-shm-ports-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path file(const std::string& name, std::optional<std::uint32_t> state, std::size_t size = 4096) {
    const fs::path p = dir_ / name;
    std::ofstream out(p, std::ios::binary);
    if (state) {
      out.write(reinterpret_cast<const char*>(&*state), sizeof *state);
      std::string rest(size - 4, '\0');
      out.write(rest.data(), static_cast<std::streamsize>(rest.size()));
    }
    return p;
  }
  fs::path dir_;
};

TEST_F(ShmPorts, DomainPortRange) {
  EXPECT_TRUE(is_domain_port(60160, 211));
  EXPECT_TRUE(is_domain_port(7400, 0));
  EXPECT_TRUE(is_domain_port(7649, 0));
  EXPECT_FALSE(is_domain_port(7650, 0));
  EXPECT_FALSE(is_domain_port(7399, 0));
  EXPECT_FALSE(is_domain_port(7400, -1));
}

TEST_F(ShmPorts, RemovesOnlyThisDomainsBrokenPortFiles) {
  // domain 211: ports 60150..60399
  const auto empty = file("fastrtps_port60160", std::nullopt);
  const auto initialising = file("fastrtps_port60161", 1);
  const auto uninitialised = file("fastrtps_port60162", 0);
  const auto corrupted = file("fastrtps_port60163", 3);
  const auto good = file("fastrtps_port60164", 2);
  const auto other_domain = file("fastrtps_port7410", std::nullopt);
  const auto lock = file("fastrtps_port60165_el", std::nullopt);
  const auto mutex = file("sem.fastrtps_port60166_mutex", std::nullopt);
  const auto segment = file("fastrtps_3a4b5c6d7e8f9a0b", std::nullopt);
  const auto found = clear_broken_shm_ports(211, dir_.string(), std::chrono::milliseconds(0));
  ASSERT_EQ(found.size(), 4u);
  for (const auto& p : found) {
    EXPECT_TRUE(p.removed) << p.path << ": " << p.error;
    EXPECT_TRUE(p.error.empty());
  }
  EXPECT_FALSE(fs::exists(empty));
  EXPECT_FALSE(fs::exists(initialising));
  EXPECT_FALSE(fs::exists(uninitialised));
  EXPECT_FALSE(fs::exists(corrupted));
  for (const auto& kept : {good, other_domain, lock, mutex, segment}) EXPECT_TRUE(fs::exists(kept)) << kept;
}

TEST_F(ShmPorts, AFileInitialisedWhileWatchedIsKept) {
  const auto p = file("fastrtps_port60170", 1);
  // a creator that finishes its initialisation now; the check watches for up to 60 s
  std::thread creator([&] {
    std::fstream f(p, std::ios::binary | std::ios::in | std::ios::out);
    const std::uint32_t done = 2;
    f.write(reinterpret_cast<const char*>(&done), sizeof done);
  });
  const auto found = clear_broken_shm_ports(211, dir_.string(), std::chrono::milliseconds(60000));
  creator.join();
  EXPECT_TRUE(found.empty());
  EXPECT_TRUE(fs::exists(p));
}

TEST_F(ShmPorts, AMissingDirectoryIsNothingToDo) {
  EXPECT_TRUE(clear_broken_shm_ports(0, (dir_ / "absent").string()).empty());
}

// A lock file as a live owner holds it: an open file description with an exclusive flock.
class HeldLock {
 public:
  explicit HeldLock(const fs::path& p) : fd_(::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    EXPECT_GE(fd_, 0) << p;
    EXPECT_EQ(::flock(fd_, LOCK_EX | LOCK_NB), 0) << p;
  }
  ~HeldLock() { ::close(fd_); }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;

 private:
  int fd_;
};

void age(const fs::path& p, std::chrono::seconds by) { fs::last_write_time(p, fs::file_time_type::clock::now() - by); }

std::int64_t birth_of(const fs::path& p) {
  struct statx st {};
  EXPECT_EQ(::statx(AT_FDCWD, p.c_str(), 0, STATX_BTIME, &st), 0) << p;
  EXPECT_TRUE(st.stx_mask & STATX_BTIME) << p << ": the file system records no birth time";
  return static_cast<std::int64_t>(st.stx_btime.tv_sec) * 1000000000 + st.stx_btime.tv_nsec;
}

TEST_F(ShmPorts, ReleasesTheLockOfARegeneratedPortAndRemovesDeadReadersOwnPorts) {
  // domain 211: ports 60150..60399.
  // 60160: created by its reader, which died (port first, then its lock): removed with the lock.
  const auto own = file("fastrtps_port60160", 2);
  const auto own_lock = file("fastrtps_port60160_el", std::nullopt);
  // 60161: its reader died after locking it, the writers regenerated it (born after the lock).
  const auto regenerated_lock = file("fastrtps_port60161_el", std::nullopt);
  fs::path regenerated;
  for (int i = 0; i < 100000; ++i) {  // the clock's grain: until a file is born strictly later
    regenerated = file("fastrtps_port60161", 2);
    if (birth_of(regenerated) > birth_of(regenerated_lock)) break;
    fs::remove(regenerated);
  }
  ASSERT_GT(birth_of(regenerated), birth_of(regenerated_lock));
  // 60162: a live reader. 7410: another domain. 60163: a lock whose port is gone (dead too).
  // 60164: a lock being created this instant (not aged).
  for (const char* n : {"fastrtps_port60162", "fastrtps_port7410", "fastrtps_port60164"}) file(n, 2);
  const auto live = file("fastrtps_port60162_el", std::nullopt);
  const auto other_domain = file("fastrtps_port7410_el", std::nullopt);
  const auto no_port = file("fastrtps_port60163_el", std::nullopt);
  const auto young = file("fastrtps_port60164_el", std::nullopt);
  for (const auto& p : {own_lock, regenerated_lock, live, other_domain, no_port}) age(p, std::chrono::seconds(30));
  HeldLock held(live);

  const ShmCleanup c = release_dead_shm_locks(211, dir_.string(), std::chrono::milliseconds(2000));
  EXPECT_TRUE(c.errors.empty()) << c.errors.front();
  EXPECT_EQ(c.released_ports, (std::vector<unsigned>{60161}));
  std::vector<unsigned> removed = c.removed_ports;
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<unsigned>{60160, 60163}));
  EXPECT_TRUE(fs::exists(regenerated)) << "the writers' port must stay";
  for (const auto& gone : {own, own_lock, regenerated_lock, no_port}) EXPECT_FALSE(fs::exists(gone)) << gone;
  for (const auto& kept : {live, other_domain, young, dir_ / "fastrtps_port60162", dir_ / "fastrtps_port7410",
                           dir_ / "fastrtps_port60164"})
    EXPECT_TRUE(fs::exists(kept)) << kept;
  EXPECT_TRUE(c.removed_segments.empty());
}

TEST_F(ShmPorts, RemovesSegmentsWhoseOwnerIsDeadWithTheirLocks) {
  const auto dead = file("fastrtps_0123456789abcdef", 2);
  const auto dead_lock = file("fastrtps_0123456789abcdef_el", std::nullopt);
  const auto live = file("fastrtps_fedcba9876543210", 2);
  const auto live_lock = file("fastrtps_fedcba9876543210_el", std::nullopt);
  const auto not_hex = file("fastrtps_0123456789abcdeg", 2);
  const auto not_hex_lock = file("fastrtps_0123456789abcdeg_el", std::nullopt);
  for (const auto& p : {dead_lock, live_lock, not_hex_lock}) age(p, std::chrono::seconds(30));
  HeldLock held(live_lock);
  const ShmCleanup c = release_dead_shm_locks(211, dir_.string(), std::chrono::milliseconds(2000));
  EXPECT_TRUE(c.errors.empty());
  EXPECT_EQ(c.removed_segments, (std::vector<std::string>{"fastrtps_0123456789abcdef"}));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_lock));
  for (const auto& kept : {live, live_lock, not_hex, not_hex_lock}) EXPECT_TRUE(fs::exists(kept)) << kept;
  EXPECT_TRUE(c.released_ports.empty());
  EXPECT_TRUE(c.removed_ports.empty());
}

TEST_F(ShmPorts, ReleasingInAMissingDirectoryIsNothingToDo) {
  const ShmCleanup c = release_dead_shm_locks(0, (dir_ / "absent").string());
  EXPECT_TRUE(c.released_ports.empty());
  EXPECT_TRUE(c.removed_ports.empty());
  EXPECT_TRUE(c.removed_segments.empty());
  EXPECT_TRUE(c.errors.empty());
}

}  // namespace
}  // namespace shipauto::dds
