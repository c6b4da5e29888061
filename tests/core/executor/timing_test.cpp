// The executor's latency histogram: percentiles within 1 % in constant memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "executor_timing.hpp"

namespace {

using visionpipe::core::internal::LatencyHistogram;

double exact_percentile_ms(std::vector<std::int64_t> ns, double q) {
  std::sort(ns.begin(), ns.end());
  const auto rank = std::max<size_t>(1, static_cast<size_t>(std::ceil(q * static_cast<double>(ns.size()))));
  return static_cast<double>(ns[rank - 1]) * 1e-6;
}

TEST(LatencyHistogram, EmptyReportsZero) {
  const LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_ms(0.5), 0.0);
  EXPECT_EQ(h.mean_ms(), 0.0);
  EXPECT_EQ(h.max_ms(), 0.0);
}

TEST(LatencyHistogram, PercentilesAreWithinOnePercent) {
  // Log-normal durations from ~10 us to ~1 s, the range real stages span.
  std::mt19937_64 rng(42);
  std::lognormal_distribution<double> dist(std::log(2e6), 1.5);
  std::vector<std::int64_t> samples;
  LatencyHistogram h;
  for (int i = 0; i < 20000; ++i) {
    const auto ns = static_cast<std::int64_t>(dist(rng));
    samples.push_back(ns);
    h.record(ns);
  }
  for (double q : {0.01, 0.25, 0.5, 0.9, 0.95, 0.99, 1.0}) {
    const double exact = exact_percentile_ms(samples, q);
    EXPECT_NEAR(h.percentile_ms(q), exact, 0.01 * exact) << "q = " << q;
  }
  double total = 0;
  std::int64_t max = 0;
  for (auto ns : samples) {
    total += static_cast<double>(ns);
    max = std::max(max, ns);
  }
  EXPECT_EQ(h.count(), samples.size());
  EXPECT_NEAR(h.total_ms(), total * 1e-6, 1e-6);
  EXPECT_DOUBLE_EQ(h.max_ms(), static_cast<double>(max) * 1e-6);
  EXPECT_NEAR(h.mean_ms(), total * 1e-6 / static_cast<double>(samples.size()), 1e-9);
}

TEST(LatencyHistogram, IdenticalSamplesReportTheExactValue) {
  LatencyHistogram h;
  for (int i = 0; i < 100; ++i) h.record(5'000'000);
  // min and max clamp the bucket centre.
  EXPECT_DOUBLE_EQ(h.percentile_ms(0.5), 5.0);
  EXPECT_DOUBLE_EQ(h.percentile_ms(0.95), 5.0);
}

TEST(LatencyHistogram, ExtremeValuesAreKept) {
  LatencyHistogram h;
  h.record(0);
  h.record(-5);  // a clock oddity is clamped to zero, not an out-of-range bucket
  h.record(std::int64_t{1} << 62);
  EXPECT_EQ(h.count(), 3u);
  EXPECT_EQ(h.percentile_ms(0.5), 0.0);
  EXPECT_DOUBLE_EQ(h.max_ms(), static_cast<double>(std::int64_t{1} << 62) * 1e-6);
  EXPECT_DOUBLE_EQ(h.percentile_ms(1.0), h.max_ms());
}

TEST(LatencyHistogram, MemoryDoesNotGrowWithSamples) {
  // The whole state is a fixed array: an endless stream costs nothing more.
  static_assert(sizeof(LatencyHistogram) < 16 * 1024);
  LatencyHistogram h;
  for (int i = 0; i < 1'000'000; ++i) h.record(1000 + (i % 5000));
  EXPECT_EQ(h.count(), 1'000'000u);
}

}  // namespace
