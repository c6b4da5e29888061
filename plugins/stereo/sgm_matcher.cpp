#include "sgm_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>
#include <visionpipe/types.hpp>

namespace visionpipe::stereo::sgm {

namespace {

constexpr std::uint16_t kSaturated = 0xFFFF;
constexpr int kLanes = 8;      // uint16 lanes of a 128-bit vector
constexpr int kSentinels = 8;  // path vectors carry kSentinels saturated values before and after the data

// One step along a path: out = L_r(p, .) from prev = L_r(p - r, .) (nullptr at the path's start,
// where L_r = C); prev[-1] and prev[padded] are saturated sentinels. Returns min_d out.
inline std::uint16_t path_step(const std::uint16_t* cost, const std::uint16_t* prev, std::uint16_t prev_min, int p1,
                               int p2, std::uint16_t* out, int padded) {
  if (!prev) {
    std::copy(cost, cost + padded, out);
    return *std::min_element(cost, cost + padded);
  }
#if CV_SIMD128
  const cv::v_uint16x8 penalty1 = cv::v_setall_u16(static_cast<std::uint16_t>(p1));
  const cv::v_uint16x8 jump = cv::v_setall_u16(static_cast<std::uint16_t>(prev_min + p2));
  const cv::v_uint16x8 base = cv::v_setall_u16(prev_min);
  cv::v_uint16x8 running = cv::v_setall_u16(kSaturated);
  for (int d = 0; d < padded; d += kLanes) {
    // + and - of 16-bit lanes saturate: the sentinels stay saturated, padded lanes stay large.
    const cv::v_uint16x8 same = cv::v_load(prev + d);
    const cv::v_uint16x8 lower = cv::v_load(prev + d - 1) + penalty1;
    const cv::v_uint16x8 higher = cv::v_load(prev + d + 1) + penalty1;
    const cv::v_uint16x8 best = cv::v_min(cv::v_min(same, lower), cv::v_min(higher, jump));
    const cv::v_uint16x8 value = (cv::v_load(cost + d) + best) - base;
    cv::v_store(out + d, value);
    running = cv::v_min(running, value);
  }
  return cv::v_reduce_min(running);
#else
  std::uint16_t running = kSaturated;
  for (int d = 0; d < padded; ++d) {
    const int best = std::min({int(prev[d]), prev[d - 1] + p1, prev[d + 1] + p1, prev_min + p2});
    const auto value = static_cast<std::uint16_t>(std::min(cost[d] + best, int(kSaturated)) - prev_min);
    out[d] = value;
    running = std::min(running, value);
  }
  return running;
#endif
}

// sum = a + b + c + d, saturating.
inline void add_four(const std::uint16_t* a, const std::uint16_t* b, const std::uint16_t* c, const std::uint16_t* d,
                     std::uint16_t* sum, int padded) {
#if CV_SIMD128
  for (int k = 0; k < padded; k += kLanes)
    cv::v_store(sum + k, ((cv::v_load(a + k) + cv::v_load(b + k)) + cv::v_load(c + k)) + cv::v_load(d + k));
#else
  for (int k = 0; k < padded; ++k)
    sum[k] = static_cast<std::uint16_t>(std::min(int(a[k]) + b[k] + c[k] + d[k], int(kSaturated)));
#endif
}

// 3x3 median of the valid values around every valid pixel of `in` (an invalid pixel stays
// invalid, and invalid neighbours take no part), into `out`.
void median_of_valid_3x3(const cv::Mat& in, cv::Mat& out) {
  out.create(in.size(), CV_32FC1);
  const int w = in.cols, h = in.rows;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* dst = out.ptr<float>(y);
      const float* src = in.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        if (!Disparity::is_valid(src[x])) {
          dst[x] = src[x];
          continue;
        }
        float values[9];
        int count = 0;
        for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, h - 1); ++yy) {
          const float* r = in.ptr<float>(yy);
          for (int xx = std::max(x - 1, 0); xx <= std::min(x + 1, w - 1); ++xx)
            if (Disparity::is_valid(r[xx])) values[count++] = r[xx];
        }
        std::nth_element(values, values + count / 2, values + count);
        dst[x] = values[count / 2];
      }
    }
  });
}

}  // namespace

void SgmMatcher::aggregate_pass(int dir, std::vector<std::uint16_t>& sum, PassScratch& s) const {
  const int w = width_, h = height_, padded = padded_, stride = padded_ + 2 * kSentinels;
  for (auto& pair : s.rows)
    for (auto& row : pair) row.assign(static_cast<std::size_t>(w) * stride, kSaturated);
  for (auto& pair : s.row_min)
    for (auto& row : pair) row.assign(static_cast<std::size_t>(w), 0);
  for (auto& v : s.horizontal) v.assign(static_cast<std::size_t>(stride), kSaturated);
  const int p1 = options_.p1;
  int previous = 0;
  for (int k = 0; k < h; ++k) {
    const int y = dir > 0 ? k : h - 1 - k;
    const unsigned char* grey = gray_.ptr<unsigned char>(y);
    const unsigned char* grey_before = k > 0 ? gray_.ptr<unsigned char>(y - dir) : nullptr;
    const int current = 1 - previous;
    int horizontal = 0;
    std::uint16_t horizontal_min = 0;
    for (int j = 0; j < w; ++j) {
      const int x = dir > 0 ? j : w - 1 - j;
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      const std::uint16_t* cost = &volume_[p * padded];
      // Along the row, from x - dir.
      std::uint16_t* along = s.horizontal[1 - horizontal].data() + kSentinels;
      const int p2_along = j > 0 ? p2_of_gradient_[std::abs(grey[x] - grey[x - dir])] : 0;
      horizontal_min = path_step(cost, j > 0 ? s.horizontal[horizontal].data() + kSentinels : nullptr, horizontal_min,
                                 p1, p2_along, along, padded);
      horizontal = 1 - horizontal;
      // From the previous row: the diagonal from x - dir, the vertical, the diagonal from x + dir.
      const std::uint16_t* across[3];
      for (int t = 0; t < 3; ++t) {
        const int from = x + (t - 1) * dir;
        const bool inside = k > 0 && from >= 0 && from < w;
        const std::uint16_t* prev =
            inside ? s.rows[previous][t].data() + static_cast<std::size_t>(from) * stride + kSentinels : nullptr;
        std::uint16_t* out = s.rows[current][t].data() + static_cast<std::size_t>(x) * stride + kSentinels;
        s.row_min[current][t][x] =
            path_step(cost, prev, inside ? s.row_min[previous][t][from] : 0, p1,
                      inside ? p2_of_gradient_[std::abs(grey[x] - grey_before[from])] : 0, out, padded);
        across[t] = out;
      }
      add_four(along, across[0], across[1], across[2], &sum[p * padded], padded);
    }
    previous = current;
  }
}

std::int64_t SgmMatcher::match(const cv::Mat& left, const cv::Mat& right, const SgmOptions& options,
                               cv::Mat& disparity, const cv::Mat* prior, const cv::Mat* spread) {
  VP_CHECK(options.num_disparities >= 1 && options.num_disparities <= 4096,
           "sgm: num_disparities must be in [1, 4096], got " << options.num_disparities);
  VP_CHECK(options.p1 >= 0 && options.p2 >= options.p1 && options.p2 <= kMaxSgmPenalty &&
               options.p2_intensity_scale >= 0 && options.uniqueness_ratio >= 0 && options.uniqueness_ratio < 100 &&
               options.data_truncation >= 1 && options.data_truncation <= 255,
           "sgm: an option is out of range (see SgmOptions): need 0 <= p1 <= p2 <= " << kMaxSgmPenalty);
  VP_CHECK(options.prior_radius >= 0 && options.prior_penalty >= 0 && options.prior_penalty <= kMaxPriorPenalty,
           "sgm: prior_radius must be >= 0 and prior_penalty in [0, " << kMaxPriorPenalty << "]");
  const bool with_prior = prior && !prior->empty() && options.prior_penalty > 0;
  if (with_prior)
    VP_CHECK(prior->type() == CV_32FC1 && prior->size() == left.size(),
             "sgm: the prior must be float of the images' size " << left.cols << "x" << left.rows << ", got "
                                                                  << prior->cols << "x" << prior->rows);
  if (with_prior && spread)
    VP_CHECK(spread->type() == CV_32FC1 && spread->size() == left.size(),
             "sgm: the prior's spread must be float of the images' size " << left.cols << "x" << left.rows);
  options_ = options;
  cost_.prepare(left, right, options.data_term,
                {options.census_window, options.rank_window, options.zncc_window},
                options.gradient);  // checks the pair and the gradient term
  width_ = left.cols;
  height_ = left.rows;
  const int w = width_, h = height_, labels = options.num_disparities;
  padded_ = (labels + kLanes - 1) / kLanes * kLanes;
  const int padded = padded_;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (left.channels() == 3)
    cv::cvtColor(left, gray_, cv::COLOR_BGR2GRAY);
  else
    left.copyTo(gray_);

  p2_of_gradient_.resize(256);
  for (int g = 0; g < 256; ++g) {
    const int t = options.p2_intensity_scale;
    p2_of_gradient_[static_cast<std::size_t>(g)] =
        static_cast<std::uint16_t>(t == 0 ? options.p2 : std::max(options.p1, options.p2 * t / (t + g)));
  }

  // The cost volume, [pixel][padded disparity]; padded disparities are saturated (never chosen).
  // bt alone is in half grey levels and capped; census, rank and zncc are used as they are, but
  // for a gradient term that could lift them above kMaxSgmDataCost (the path sums' limit).
  const bool bt = options.data_term == DataTerm::kBirchfieldTomasi;
  const int largest = bt ? options.data_truncation : std::min(cost_.max_cost(), kMaxSgmDataCost);
  const bool capped = !bt && cost_.max_cost() > kMaxSgmDataCost;
  volume_.resize(n * static_cast<std::size_t>(padded));
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      std::uint16_t* row = &volume_[static_cast<std::size_t>(y) * w * padded];
      for (int label = 0; label < labels; ++label)
        // The costs are >= 0, so int16 and uint16 hold them alike (the signed/unsigned alias is allowed).
        cost_.row_costs(y, options.min_disparity + label, bt ? 2 * largest : largest,
                        reinterpret_cast<std::int16_t*>(row + label), padded);
      for (int x = 0; x < w; ++x) {
        std::uint16_t* c = row + static_cast<std::size_t>(x) * padded;
        if (bt)  // half grey levels -> grey levels, rounded up, capped
          for (int label = 0; label < labels; ++label)
            c[label] = static_cast<std::uint16_t>(std::min((c[label] + 1) / 2, largest));
        else if (capped)
          for (int label = 0; label < labels; ++label)
            c[label] = static_cast<std::uint16_t>(std::min<int>(c[label], largest));
        std::fill(c + labels, c + padded, kSaturated);
      }
      if (with_prior) {
        const float* mu = prior->ptr<float>(y);
        const float* reach = spread ? spread->ptr<float>(y) : nullptr;
        const auto penalty = static_cast<std::uint16_t>(options.prior_penalty);
        const float radius = static_cast<float>(options.prior_radius);
        for (int x = 0; x < w; ++x) {
          if (!Disparity::is_valid(mu[x])) continue;
          std::uint16_t* c = row + static_cast<std::size_t>(x) * padded;
          // Free: the labels of disparities in [mu - band, mu + band]; every other pays the penalty.
          // kSlack: a band edge that float rounding puts a hair inside an integer disparity (mu +
          // spread is a vertex's disparity exactly, in exact arithmetic) keeps that disparity free.
          constexpr float kSlack = 1e-3f;
          const float band = radius + (reach ? std::max(reach[x], 0.0f) : 0.0f) + kSlack;
          const float from = std::ceil(mu[x] - band) - static_cast<float>(options.min_disparity);
          const float to = std::floor(mu[x] + band) - static_cast<float>(options.min_disparity);
          const int first = static_cast<int>(std::clamp(from, 0.0f, static_cast<float>(labels)));
          const int last = static_cast<int>(std::clamp(to + 1.0f, static_cast<float>(first), static_cast<float>(labels)));
          for (int label = 0; label < first; ++label) c[label] += penalty;
          for (int label = last; label < labels; ++label) c[label] += penalty;
        }
      }
    }
  });

  forward_sum_.resize(n * static_cast<std::size_t>(padded));
  backward_sum_.resize(n * static_cast<std::size_t>(padded));
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& passes) {
    for (int pass = passes.start; pass < passes.end; ++pass)
      aggregate_pass(pass == 0 ? 1 : -1, pass == 0 ? forward_sum_ : backward_sum_, passes_[pass]);
  });

  // Winner-take-all, uniqueness, sub-pixel.
  disparity.create(h, w, CV_32FC1);
  const int max_disparity = options.min_disparity + labels - 1;
  const int ratio = options.uniqueness_ratio;
  std::vector<std::int64_t> rejected_per_row(static_cast<std::size_t>(h), 0);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    std::vector<int> total(static_cast<std::size_t>(labels));
    for (int y = rows.start; y < rows.end; ++y) {
      float* out = disparity.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        if (x - options.min_disparity < 0 || x - max_disparity > w - 1) {
          out[x] = Disparity::kInvalid;
          continue;
        }
        const std::size_t p = (static_cast<std::size_t>(y) * w + x) * padded;
        int best = 0;
        for (int d = 0; d < labels; ++d) {
          total[d] = forward_sum_[p + d] + backward_sum_[p + d];
          if (total[d] < total[best]) best = d;
        }
        bool unique = true;
        if (ratio > 0)
          for (int d = 0; d < labels && unique; ++d)
            unique = std::abs(d - best) <= 1 || total[d] * (100 - ratio) >= total[best] * 100;
        if (!unique) {
          out[x] = Disparity::kInvalid;
          ++rejected_per_row[y];
          continue;
        }
        float value = static_cast<float>(options.min_disparity + best);
        if (options.subpixel && best > 0 && best + 1 < labels) {
          const int minus = total[best - 1], plus = total[best + 1], curvature = minus + plus - 2 * total[best];
          if (curvature > 0) value += static_cast<float>(minus - plus) / (2.0f * static_cast<float>(curvature));
        }
        out[x] = value;
      }
    }
  });
  if (options.median_filter) {
    median_of_valid_3x3(disparity, filtered_);
    filtered_.copyTo(disparity);  // a copy: `disparity` may be shared downstream, filtered_ stays ours
  }
  std::int64_t rejected = 0;
  for (const std::int64_t r : rejected_per_row) rejected += r;
  return rejected;
}

std::size_t SgmMatcher::memory_bytes() const {
  std::size_t bytes = (volume_.capacity() + forward_sum_.capacity() + backward_sum_.capacity()) * 2 +
                      cost_.memory_bytes() + gray_.total() +
                      filtered_.total() * sizeof(float);
  for (const PassScratch& s : passes_) {
    for (const auto& pair : s.rows)
      for (const auto& row : pair) bytes += row.capacity() * 2;
    for (const auto& pair : s.row_min)
      for (const auto& row : pair) bytes += row.capacity() * 2;
    for (const auto& v : s.horizontal) bytes += v.capacity() * 2;
  }
  return bytes;
}

}  // namespace visionpipe::stereo::sgm
