#pragma once
// Waiting in tests: on a condition, never for a fixed time. A test waits for the state it
// needs (a sample received, a process exited, a line logged) with a generous limit that only
// ends a test that is stuck; it never sleeps a fixed time and then hopes the state was reached,
// and never asserts that something happened within a wall-clock window (a loaded 2-core
// machine can stall any thread for seconds).

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace shipauto::test {

// The limit for one wait: long enough that only a stuck test reaches it on a loaded machine.
inline constexpr std::chrono::milliseconds kStuck{60'000};

// Polls `done` until it holds or `limit` passes; true if it holds. The short pause between
// looks is not a synchronisation: the condition is.
template <typename F>
bool eventually(F&& done, std::chrono::milliseconds limit = kStuck) {
  const auto until = std::chrono::steady_clock::now() + limit;
  auto pause = std::chrono::microseconds(100);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return done();
    std::this_thread::sleep_for(pause);
    if (pause < std::chrono::milliseconds(10)) pause *= 2;
  }
  return true;
}

// A counter that other threads (a reader's listener) bump and a test waits on.
class Counter {
 public:
  void add(long n = 1) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      value_ += n;
    }
    cv_.notify_all();
  }
  long value() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return value_;
  }
  // Waits until the count reaches `n`; true if it did within `limit`.
  bool wait_for_at_least(long n, std::chrono::milliseconds limit = kStuck) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, limit, [&] { return value_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  long value_ = 0;
};

// A gate that another thread (a handler, a callback) passes: pass() counts the arrival and
// waits while the gate is closed. A test holds a thread at a known point with it, and waits
// for a number of arrivals, instead of sleeping.
class Gate {
 public:
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    open_ = false;
  }
  void open() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    cv_.notify_all();
  }
  // Called by the thread under test: counts the arrival, then waits until the gate is open.
  void pass() {
    std::unique_lock<std::mutex> lock(mutex_);
    ++arrived_;
    cv_.notify_all();
    cv_.wait(lock, [this] { return open_; });
  }
  // Waits until pass() has been called `n` times in all; true if it was within `limit`.
  bool wait_arrived(int n, std::chrono::milliseconds limit = kStuck) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, limit, [&] { return arrived_ >= n; });
  }
  int arrived() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrived_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool open_ = true;
  int arrived_ = 0;
};

}  // namespace shipauto::test
