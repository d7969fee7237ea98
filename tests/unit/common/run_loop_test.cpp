// RunLoop::process_or_wake(): the input-driven modes run a node's on_wake on the listener's
// thread when the node is free, and only wake the loop otherwise; the handlers never run on
// two threads at once, and never outside run(). No test here depends on how the scheduler
// runs the threads: each waits for a state (RunLoop::idle(), a handler blocked on a gate)
// and asserts what must hold in that state.

#include "common/runtime/run_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

#include "common/runtime/systemd_notifier.hpp"
#include "tests/support/eventually.hpp"

namespace shipauto::runtime {
namespace {

using namespace std::chrono_literals;
using test::eventually;
using test::Gate;

// A loop on its own thread whose handlers record where and how they run.
struct LoopUnderTest {
  RunLoop loop;
  SystemdNotifier notifier;  // no NOTIFY_SOCKET in the test: no-ops
  std::atomic<int> inside{0}, max_inside{0}, wakes{0}, ticks{0};
  std::atomic<int> wakes_on_loop_thread{0};
  Gate tick_gate;  // closed: on_tick waits at it
  std::thread::id loop_thread;
  std::thread thread;

  void enter() {
    const int now = ++inside;
    int seen = max_inside.load();
    while (now > seen && !max_inside.compare_exchange_weak(seen, now)) {
    }
  }

  std::chrono::nanoseconds tick_period = 1h;  // by default only the first tick, at start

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
        --inside;
      };
      h.on_tick = [this] {
        enter();
        ++ticks;
        tick_gate.pass();
        --inside;
      };
      h.tick_period = tick_period;
      started.set_value();
      loop.run(h, notifier);
    });
    ready.wait();
    ASSERT_TRUE(eventually([&] { return ticks.load() > 0; }));
  }

  ~LoopUnderTest() {
    tick_gate.open();
    loop.request_stop("test over");
    if (thread.joinable()) thread.join();
  }
};

TEST(RunLoop, ProcessOrWakeRunsOnWakeOnTheCallingThreadWhenTheNodeIsFree) {
  LoopUnderTest t;
  t.start();
  // The loop has run its first tick and sleeps (the next tick is an hour away): the node is free.
  ASSERT_TRUE(eventually([&] { return t.loop.idle(); }));
  const int before = t.wakes.load();
  for (int i = 0; i < 50; ++i) {
    const int w = t.wakes.load();
    t.loop.process_or_wake();
    // Ran here, before the call returned, and did not wake the loop.
    ASSERT_EQ(t.wakes.load(), w + 1) << "call " << i;
    ASSERT_TRUE(t.loop.idle()) << "call " << i;
  }
  EXPECT_EQ(t.wakes.load() - before, 50);
  EXPECT_EQ(t.wakes_on_loop_thread.load(), 1) << "only the loop's own first pass";
  EXPECT_EQ(t.max_inside.load(), 1);
}

TEST(RunLoop, ProcessOrWakeOnlyWakesTheLoopWhileAHandlerRuns) {
  LoopUnderTest t;
  t.tick_gate.close();
  t.start();
  ASSERT_TRUE(t.tick_gate.wait_arrived(1));  // the loop thread is inside on_tick, holding the node
  const int wakes = t.wakes.load();
  const int on_loop = t.wakes_on_loop_thread.load();
  // The node is busy: the call must return (a blocking call would hang here, with the tick
  // held at its gate) without running on_wake, and leave a wake-up for the loop.
  t.loop.process_or_wake();
  EXPECT_EQ(t.wakes.load(), wakes);
  t.tick_gate.open();
  // The wake-up: the loop takes what arrived on its own thread.
  EXPECT_TRUE(eventually([&] { return t.wakes_on_loop_thread.load() > on_loop; }));
  EXPECT_EQ(t.max_inside.load(), 1);
}

TEST(RunLoop, HandlersNeverRunOnTwoThreadsAtOnce) {
  LoopUnderTest t;
  t.tick_period = 1ms;
  t.start();
  std::vector<std::thread> listeners;
  std::atomic<bool> go{true};
  for (int i = 0; i < 3; ++i) {
    listeners.emplace_back([&] {
      while (go) t.loop.process_or_wake();
    });
  }
  // Three listeners hammer the node while the loop ticks; the ticks take the node first
  // whenever the loop waits for it, so both counts grow however the threads are scheduled.
  EXPECT_TRUE(eventually([&] { return t.wakes.load() >= 1000 && t.ticks.load() >= 20; }))
      << "wakes " << t.wakes.load() << ", ticks " << t.ticks.load();
  go = false;
  for (auto& l : listeners) l.join();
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
  ASSERT_TRUE(eventually([&] { return loop.idle(); }));  // the node is free: the next call runs inline
  armed = true;
  loop.process_or_wake();
  runner.join();  // the failure stopped it
  EXPECT_TRUE(loop.failed());
  EXPECT_EQ(loop.stop_reason(), "bad sample");
}

}  // namespace
}  // namespace shipauto::runtime
