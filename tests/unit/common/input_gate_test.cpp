#include "common/runtime/input_gate.hpp"

#include <gtest/gtest.h>

namespace {

using shipauto::runtime::InputGate;
using namespace std::chrono_literals;

TEST(InputGate, ZeroIntervalPassesEveryInput) {
  InputGate gate(0);
  const auto t = std::chrono::steady_clock::now();
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(gate.pass(t));  // even at the same instant
  EXPECT_EQ(gate.passed(), 5u);
  EXPECT_EQ(gate.skipped(), 0u);
  EXPECT_EQ(gate.describe(), "no rate limit");
}

TEST(InputGate, AtMostOnePerIntervalFromTheLastPass) {
  InputGate gate(300);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(gate.pass(t0));  // the first one always
  EXPECT_FALSE(gate.pass(t0 + 100ms));
  EXPECT_FALSE(gate.pass(t0 + 299ms));
  EXPECT_TRUE(gate.pass(t0 + 300ms));   // exactly the interval after the last pass
  EXPECT_FALSE(gate.pass(t0 + 500ms));  // measured from the last pass, not the last input
  EXPECT_TRUE(gate.pass(t0 + 650ms));
  EXPECT_EQ(gate.passed(), 3u);
  EXPECT_EQ(gate.skipped(), 3u);
  EXPECT_EQ(gate.describe(), "at most one per 300 ms, the others counted as skipped");
  EXPECT_EQ(InputGate(2.5).describe(), "at most one per 2.5 ms, the others counted as skipped");
}

}  // namespace
