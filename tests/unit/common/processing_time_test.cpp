// runtime::ProcessingTime: quantiles within one bucket (2.2 %) of the exact ones, the maximum
// exact, and the status-line text.

#include "common/runtime/processing_time.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace shipauto::runtime {
namespace {

double exact_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

TEST(ProcessingTime, QuantilesWithinOneBucketOfTheExactOnes) {
  ProcessingTime t;
  std::mt19937 rng(7);
  std::lognormal_distribution<double> us(std::log(300.0), 0.8);  // ~300 us, a long tail
  std::vector<double> all;
  for (int i = 0; i < 20000; ++i) {
    const double v = us(rng);
    all.push_back(v);
    t.record(static_cast<std::int64_t>(v * 1000.0));
  }
  EXPECT_EQ(t.count(), 20000u);
  for (const double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = exact_quantile(all, q);
    EXPECT_GE(t.quantile_us(q), exact * (1 - 1e-3)) << q;  // an upper bucket edge: never below
    EXPECT_LE(t.quantile_us(q), exact * 1.022 + 1e-3) << q;
  }
  EXPECT_NEAR(t.max_us(), *std::max_element(all.begin(), all.end()), 1e-3);
  EXPECT_DOUBLE_EQ(t.quantile_us(1.0), t.max_us());
}

TEST(ProcessingTime, EdgeCases) {
  ProcessingTime t;
  EXPECT_EQ(t.describe(), "no input yet");
  EXPECT_EQ(t.quantile_us(0.5), 0.0);
  t.record(-5000);  // the system clock stepped back: counted as 0
  t.record(0);
  t.record(400);  // 0.4 us: the first bucket
  EXPECT_EQ(t.count(), 3u);
  EXPECT_LE(t.quantile_us(0.99), 1.0);
  t.record(std::int64_t{10} * 3600 * 1000000000);  // 10 h: the last bucket, max exact
  EXPECT_DOUBLE_EQ(t.max_us(), 3.6e10);
  EXPECT_DOUBLE_EQ(t.quantile_us(1.0), 3.6e10);
}

TEST(ProcessingTime, DescribeForTheStatusLine) {
  ProcessingTime t;
  for (int i = 0; i < 99; ++i) t.record(85'000);  // 85 us
  t.record(1'200'000);                            // 1.2 ms
  // 85 us lies in the bucket (84.8, 86.7] us: its upper edge is reported (never below).
  EXPECT_EQ(t.describe(), "p50 87 us, p99 87 us, max 1.2 ms over 100 input(s)");
  EXPECT_EQ(ProcessingTime::format_us(999.4), "999 us");
  EXPECT_EQ(ProcessingTime::format_us(2.5e6), "2.5 s");
}

}  // namespace
}  // namespace shipauto::runtime
