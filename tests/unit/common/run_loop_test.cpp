// RunLoop::process_or_wake(): the input-driven modes run a node's on_wake on the listener's
// thread when the node is free, and only wake the loop otherwise; the handlers never run on
// two threads at once, and never outside run().

#include "common/runtime/run_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

#include "common/runtime/systemd_notifier.hpp"

namespace shipauto::runtime {
namespace {

using namespace std::chrono_literals;

// Waits up to 5 s for `done`.
template <typename F>
bool eventually(F&& done) {
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

// A loop on its own thread whose handlers record where and how they run.
struct LoopUnderTest {
  RunLoop loop;
  SystemdNotifier notifier;  // no NOTIFY_SOCKET in the test: no-ops
  std::atomic<int> inside{0}, max_inside{0}, wakes{0}, ticks{0};
  std::atomic<int> wakes_on_loop_thread{0};
  std::atomic<bool> block_tick{false}, tick_blocked{false};
  std::thread::id loop_thread;
  std::thread thread;

  void enter() {
    const int now = ++inside;
    int seen = max_inside.load();
    while (now > seen && !max_inside.compare_exchange_weak(seen, now)) {
    }
  }

  void start() {
    std::promise<void> started;
    auto ready = started.get_future();
    thread = std::thread([this, &started] {
      loop_thread = std::this_thread::get_id();
      RunLoop::Handlers h;
      h.on_wake = [this] {
        enter();
        ++wakes;
        if (std::this_thread::get_id() == loop_thread) ++wakes_on_loop_thread;
        std::this_thread::sleep_for(50us);
        --inside;
      };
      h.on_tick = [this] {
        enter();
        ++ticks;
        while (block_tick) {
          tick_blocked = true;
          std::this_thread::sleep_for(1ms);
        }
        tick_blocked = false;
        --inside;
      };
      h.tick_period = 5ms;
      started.set_value();
      loop.run(h, notifier);
    });
    ready.wait();
    ASSERT_TRUE(eventually([&] { return ticks.load() > 0; }));
  }

  ~LoopUnderTest() {
    block_tick = false;
    loop.request_stop("test over");
    if (thread.joinable()) thread.join();
  }
};

TEST(RunLoop, ProcessOrWakeRunsOnWakeOnTheCallingThreadWhenTheNodeIsFree) {
  LoopUnderTest t;
  t.start();
  const int before = t.wakes.load();
  int inline_runs = 0;
  for (int i = 0; i < 50; ++i) {
    const int w = t.wakes.load();
    t.loop.process_or_wake();
    // Ran here and now (the call returned after on_wake), unless the loop held the node.
    if (t.wakes.load() > w) ++inline_runs;
    std::this_thread::sleep_for(200us);
  }
  EXPECT_GT(inline_runs, 25) << "process_or_wake() should mostly run on_wake itself";
  EXPECT_GE(t.wakes.load() - before, 50);
  EXPECT_EQ(t.max_inside.load(), 1);
}

TEST(RunLoop, ProcessOrWakeOnlyWakesTheLoopWhileAHandlerRuns) {
  LoopUnderTest t;
  t.start();
  t.block_tick = true;
  ASSERT_TRUE(eventually([&] { return t.tick_blocked.load(); }));
  const int wakes = t.wakes.load();
  const auto t0 = std::chrono::steady_clock::now();
  t.loop.process_or_wake();  // the node is busy: must not block, must not run on_wake
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 100ms);
  EXPECT_EQ(t.wakes.load(), wakes);
  const int on_loop = t.wakes_on_loop_thread.load();
  t.block_tick = false;
  // The wake()-up: the loop takes what arrived on its own thread.
  EXPECT_TRUE(eventually([&] { return t.wakes_on_loop_thread.load() > on_loop; }));
  EXPECT_EQ(t.max_inside.load(), 1);
}

TEST(RunLoop, HandlersNeverRunOnTwoThreadsAtOnce) {
  LoopUnderTest t;
  t.start();
  std::vector<std::thread> listeners;
  std::atomic<bool> go{true};
  for (int i = 0; i < 3; ++i) {
    listeners.emplace_back([&] {
      while (go) t.loop.process_or_wake();
    });
  }
  std::this_thread::sleep_for(300ms);
  go = false;
  for (auto& l : listeners) l.join();
  EXPECT_GT(t.wakes.load(), 100);
  EXPECT_GT(t.ticks.load(), 5);
  EXPECT_EQ(t.max_inside.load(), 1);
}

TEST(RunLoop, ProcessOrWakeOutsideRunNeverCallsAHandler) {
  RunLoop loop;
  loop.process_or_wake();  // before run(): only a wake-up, remembered
  SystemdNotifier notifier;
  std::atomic<int> wakes{0};
  RunLoop::Handlers h;
  h.on_wake = [&] { ++wakes; };
  h.tick_period = 1ms;
  std::thread runner([&] { loop.run(h, notifier); });
  ASSERT_TRUE(eventually([&] { return wakes.load() > 0; }));
  loop.request_stop("test over");
  runner.join();
  const int after_run = wakes.load();
  loop.process_or_wake();  // after run(): the node may be gone; nothing runs
  EXPECT_EQ(wakes.load(), after_run);
}

TEST(RunLoop, AnExceptionInAnInlineOnWakeStopsTheLoopAsAFailure) {
  RunLoop loop;
  SystemdNotifier notifier;
  std::atomic<bool> armed{false};
  RunLoop::Handlers h;
  h.on_wake = [&] {
    if (armed) throw std::runtime_error("bad sample");
  };
  h.tick_period = 1h;  // the loop sleeps: only process_or_wake() runs on_wake
  std::thread runner([&] { loop.run(h, notifier); });
  std::this_thread::sleep_for(20ms);
  armed = true;
  loop.process_or_wake();
  runner.join();  // the failure stopped it
  EXPECT_TRUE(loop.failed());
  EXPECT_EQ(loop.stop_reason(), "bad sample");
}

}  // namespace
}  // namespace shipauto::runtime
