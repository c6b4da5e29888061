// Internal to the core: per-stage latency statistics in bounded memory.
//
// A run over an endless stream must not keep one sample per frame, so durations go into a
// log-bucketed histogram: bucket k >= 1 holds [r^(k-1), r^k) nanoseconds with r = 1.02, and a
// percentile is reported as the bucket's geometric centre, at most ~1% from the true sample. The
// count, sum and maximum are kept exactly. ~1500 buckets cover 1 ns to 3 hours in 12 KB per stage.
#pragma once

#include <array>
#include <cstdint>

namespace visionpipe::core::internal {

class LatencyHistogram {
 public:
  static constexpr double kBucketRatio = 1.02;
  static constexpr int kBucketCount = 1520;  // r^1519 ns ~ 3.4 hours; longer calls share the last bucket

  void record(std::int64_t nanoseconds);

  std::uint64_t count() const { return count_; }
  double total_ms() const { return static_cast<double>(total_ns_) * 1e-6; }
  double mean_ms() const { return count_ ? total_ms() / static_cast<double>(count_) : 0.0; }
  double max_ms() const { return static_cast<double>(max_ns_) * 1e-6; }
  double min_ms() const { return count_ ? static_cast<double>(min_ns_) * 1e-6 : 0.0; }
  // Nearest-rank percentile, q in [0, 1]; 0 when nothing was recorded.
  double percentile_ms(double q) const;

 private:
  static int bucket_of(std::int64_t nanoseconds);

  std::array<std::uint64_t, kBucketCount> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t total_ns_ = 0;
  std::int64_t min_ns_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace visionpipe::core::internal
