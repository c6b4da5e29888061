#include "executor_timing.hpp"

#include <algorithm>
#include <cmath>

namespace visionpipe::core::internal {

int LatencyHistogram::bucket_of(std::int64_t nanoseconds) {
  if (nanoseconds < 1) return 0;
  static const double kInverseLogRatio = 1.0 / std::log(kBucketRatio);
  const double k = std::floor(std::log(static_cast<double>(nanoseconds)) * kInverseLogRatio) + 1.0;
  return static_cast<int>(std::min(k, static_cast<double>(kBucketCount - 1)));
}

void LatencyHistogram::record(std::int64_t nanoseconds) {
  nanoseconds = std::max<std::int64_t>(nanoseconds, 0);
  ++buckets_[static_cast<size_t>(bucket_of(nanoseconds))];
  if (count_ == 0 || nanoseconds < min_ns_) min_ns_ = nanoseconds;
  max_ns_ = std::max(max_ns_, nanoseconds);
  total_ns_ += nanoseconds;
  ++count_;
}

double LatencyHistogram::percentile_ms(double q) const {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (int k = 0; k < kBucketCount; ++k) {
    seen += buckets_[static_cast<size_t>(k)];
    if (seen < rank) continue;
    // The last bucket is open-ended: its calls are at least r^(k-1), the maximum says more.
    if (k == kBucketCount - 1) return max_ms();
    // Bucket 0 holds only zero-length calls; bucket k spans [r^(k-1), r^k).
    const double centre_ns = k == 0 ? 0.0 : std::pow(kBucketRatio, static_cast<double>(k) - 0.5);
    // The exact extremes beat the bucket centre at both ends of the distribution.
    const double clamped = std::clamp(centre_ns, static_cast<double>(min_ns_), static_cast<double>(max_ns_));
    return clamped * 1e-6;
  }
  return max_ms();
}

}  // namespace visionpipe::core::internal
