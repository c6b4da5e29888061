#include "data_terms.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::stereo {

namespace {

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define VISIONPIPE_POPCNT_DISPATCH 1
bool cpu_has_popcnt() {
  static const bool has = __builtin_cpu_supports("popcnt");
  return has;
}
__attribute__((target("popcnt"))) void census_hamming_row_popcnt(const std::uint64_t* l, const std::uint64_t* r,
                                                                 int d, int first, int last, std::int16_t* out,
                                                                 std::ptrdiff_t stride) {
  for (int x = first; x < last; ++x)
    out[static_cast<std::ptrdiff_t>(x) * stride] = static_cast<std::int16_t>(__builtin_popcountll(l[x] ^ r[x - d]));
}
__attribute__((target("popcnt"))) void add_census_hamming_row_popcnt(const std::uint64_t* l, const std::uint64_t* r,
                                                                     int d, int first, int last, int* sums) {
  for (int x = first; x < last; ++x) sums[x] += __builtin_popcountll(l[x] ^ r[x - d]);
}
#endif

}  // namespace

void census_hamming_row(const std::uint64_t* l, const std::uint64_t* r, int d, int first, int last,
                        std::int16_t* out, std::ptrdiff_t stride) {
#ifdef VISIONPIPE_POPCNT_DISPATCH
  if (cpu_has_popcnt()) return census_hamming_row_popcnt(l, r, d, first, last, out, stride);
#endif
  for (int x = first; x < last; ++x)
    out[static_cast<std::ptrdiff_t>(x) * stride] = static_cast<std::int16_t>(std::popcount(l[x] ^ r[x - d]));
}

void add_census_hamming_row(const std::uint64_t* l, const std::uint64_t* r, int d, int first, int last, int* sums) {
#ifdef VISIONPIPE_POPCNT_DISPATCH
  if (cpu_has_popcnt()) return add_census_hamming_row_popcnt(l, r, d, first, last, sums);
#endif
  for (int x = first; x < last; ++x) sums[x] += std::popcount(l[x] ^ r[x - d]);
}

DataTerm data_term_from_name(const std::string& name) {
  if (name == "bt") return DataTerm::kBirchfieldTomasi;
  if (name == "census") return DataTerm::kCensus;
  if (name == "rank") return DataTerm::kRank;
  if (name == "zncc") return DataTerm::kZncc;
  VP_THROW("unknown data term '" << name << "' (bt, census, rank or zncc)");
}

namespace {

void check_window(const char* term, int window, int smallest, int largest) {
  VP_CHECK(window % 2 == 1 && window >= smallest && window <= largest,
           term << ": the window must be odd in [" << smallest << ", " << largest << "], got " << window);
}

// Calls visit(k, centre, neighbour) for every pixel k (row-major) of `gray` and every other pixel
// of its window x window neighbourhood (replicated border), row by row: census's bit order.
template <class Visit>
void visit_windows(const cv::Mat& gray, int window, Visit&& visit) {
  const int half = window / 2, w = gray.cols, h = gray.rows;
  cv::Mat padded;
  cv::copyMakeBorder(gray, padded, half, half, half, half, cv::BORDER_REPLICATE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * w + x;
      const unsigned char centre = padded.at<unsigned char>(y + half, x + half);
      for (int dy = 0; dy < window; ++dy) {
        const unsigned char* p = padded.ptr<unsigned char>(y + dy) + x;
        for (int dx = 0; dx < window; ++dx)
          if (dy != half || dx != half) visit(k, centre, p[dx]);
      }
    }
}

}  // namespace

void census_transform(const cv::Mat& gray, int window, std::vector<std::uint64_t>& out) {
  VP_CHECK(gray.type() == CV_8UC1 && !gray.empty(), "census: the image must be non-empty 8-bit grey");
  check_window("census", window, kMinCensusWindow, kMaxCensusWindow);
  out.assign(gray.total(), 0);
  visit_windows(gray, window, [&out](std::size_t k, unsigned char centre, unsigned char neighbour) {
    out[k] = (out[k] << 1) | static_cast<std::uint64_t>(neighbour < centre);
  });
}

void rank_transform(const cv::Mat& gray, int window, std::vector<std::uint8_t>& out) {
  VP_CHECK(gray.type() == CV_8UC1 && !gray.empty(), "rank: the image must be non-empty 8-bit grey");
  check_window("rank", window, kMinRankWindow, kMaxRankWindow);
  out.assign(gray.total(), 0);
  visit_windows(gray, window, [&out](std::size_t k, unsigned char centre, unsigned char neighbour) {
    out[k] = static_cast<std::uint8_t>(out[k] + (neighbour < centre));
  });
}

namespace {

// The replicated-border image, and per pixel its window's sum and sqrt(n sum I^2 - (sum I)^2)
// (n = window^2): the parts of ZNCC that do not depend on the other view.
void window_statistics(const cv::Mat& gray, int window, cv::Mat& padded, std::vector<std::int32_t>& sums,
                       std::vector<float>& norms) {
  const int half = window / 2, w = gray.cols, h = gray.rows, n = window * window;
  cv::copyMakeBorder(gray, padded, half, half, half, half, cv::BORDER_REPLICATE);
  const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  sums.resize(pixels);
  norms.resize(pixels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::int64_t sum = 0, squares = 0;
      for (int dy = 0; dy < window; ++dy) {
        const unsigned char* p = padded.ptr<unsigned char>(y + dy) + x;
        for (int dx = 0; dx < window; ++dx) {
          sum += p[dx];
          squares += p[dx] * p[dx];
        }
      }
      const std::size_t k = static_cast<std::size_t>(y) * w + x;
      sums[k] = static_cast<std::int32_t>(sum);
      const std::int64_t variance_n2 = n * squares - sum * sum;  // n^2 times the variance
      // Less than a quarter grey level of standard deviation: flat, no correlation to measure.
      norms[k] = 16 * variance_n2 < std::int64_t{n} * n ? 0.0f : static_cast<float>(std::sqrt(double(variance_n2)));
    }
}

const cv::Mat& gray_of(const cv::Mat& image, cv::Mat& scratch) {
  if (image.channels() == 1) return image;
  cv::cvtColor(image, scratch, cv::COLOR_BGR2GRAY);
  return scratch;
}

// 2 I and the extremes of I interpolated half a pixel either way (half grey levels), per channel.
void interpolated_extremes(const cv::Mat& image, std::vector<std::int16_t>& twice, std::vector<std::int16_t>& low,
                           std::vector<std::int16_t>& high) {
  const int w = image.cols, h = image.rows, channels = image.channels();
  const std::size_t n = image.total() * static_cast<std::size_t>(channels);
  twice.resize(n);
  low.resize(n);
  high.resize(n);
  for (int y = 0; y < h; ++y) {
    const unsigned char* row = image.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const int i = row[x * channels + c];
        const int before = x > 0 ? row[(x - 1) * channels + c] : i;
        const int after = x + 1 < w ? row[(x + 1) * channels + c] : i;
        const std::size_t k = (static_cast<std::size_t>(y) * w + x) * channels + c;
        twice[k] = static_cast<std::int16_t>(2 * i);
        low[k] = static_cast<std::int16_t>(std::min({2 * i, i + before, i + after}));
        high[k] = static_cast<std::int16_t>(std::max({2 * i, i + before, i + after}));
      }
  }
}

// I(x + 1, y) - I(x - 1, y) of an 8-bit grey image (twice the central difference), the replicated
// border at both ends of a row.
void row_derivatives(const cv::Mat& gray, std::vector<std::int16_t>& out) {
  const int w = gray.cols, h = gray.rows;
  out.resize(gray.total());
  for (int y = 0; y < h; ++y) {
    const unsigned char* row = gray.ptr<unsigned char>(y);
    std::int16_t* d = &out[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) d[x] = static_cast<std::int16_t>(row[std::min(x + 1, w - 1)] - row[std::max(x - 1, 0)]);
  }
}

}  // namespace

void MatchingCost::prepare(const cv::Mat& left, const cv::Mat& right, DataTerm term, const DataTermWindows& windows,
                           const GradientTerm& gradient) {
  VP_CHECK(!left.empty() && left.size() == right.size() && left.type() == right.type() &&
               (left.type() == CV_8UC1 || left.type() == CV_8UC3),
           "matching cost: the pair must be two non-empty 8-bit gray or BGR images of one size and type");
  term_ = term;
  width_ = left.cols;
  height_ = left.rows;
  channels_ = left.channels();
  if (term == DataTerm::kCensus) {
    census_transform(gray_of(left, gray_left_), windows.census, census_left_);
    census_transform(gray_of(right, gray_right_), windows.census, census_right_);
    max_cost_ = census_bits(windows.census);
  } else if (term == DataTerm::kRank) {
    rank_transform(gray_of(left, gray_left_), windows.rank, rank_left_);
    rank_transform(gray_of(right, gray_right_), windows.rank, rank_right_);
    max_cost_ = windows.rank * windows.rank - 1;
  } else if (term == DataTerm::kZncc) {
    check_window("zncc", windows.zncc, kMinZnccWindow, kMaxZnccWindow);
    zncc_window_ = windows.zncc;
    window_statistics(gray_of(left, gray_left_), windows.zncc, padded_left_, sum_left_, norm_left_);
    window_statistics(gray_of(right, gray_right_), windows.zncc, padded_right_, sum_right_, norm_right_);
    max_cost_ = 2 * kZnccUnits;
  } else {
    interpolated_extremes(left, left2_, left_min_, left_max_);
    interpolated_extremes(right, right2_, right_min_, right_max_);
    max_cost_ = 510;
  }
  VP_CHECK(gradient.weight >= 0 && gradient.weight <= kMaxGradientWeight && gradient.truncation >= 1 &&
               gradient.truncation <= kMaxGradientTruncation &&
               gradient.weight * gradient.truncation <= kMaxGradientCost,
           "matching cost: the gradient term needs weight in [0, " << kMaxGradientWeight << "], truncation in [1, "
               << kMaxGradientTruncation << "] and weight * truncation <= " << kMaxGradientCost);
  derivative_left_.clear();
  derivative_right_.clear();
  gradient_cost_.clear();
  if (gradient.weight > 0) {
    row_derivatives(gray_of(left, gray_left_), derivative_left_);
    row_derivatives(gray_of(right, gray_right_), derivative_right_);
    // Indexed by g = |2 dL - 2 dR|: weight * min(g / 2, truncation) in the term's unit; bt counts
    // half grey levels, twice that.
    const double per_index = term == DataTerm::kBirchfieldTomasi ? gradient.weight : gradient.weight / 2;
    const int cap = 2 * gradient.truncation;
    gradient_cost_.resize(511);
    for (int g = 0; g <= 510; ++g)
      gradient_cost_[static_cast<std::size_t>(g)] = static_cast<std::int16_t>(std::lround(per_index * std::min(g, cap)));
    max_cost_ += gradient_cost_.back();
  }
}

std::size_t MatchingCost::memory_bytes() const {
  return (census_left_.capacity() + census_right_.capacity()) * sizeof(std::uint64_t) + rank_left_.capacity() +
         rank_right_.capacity() + (sum_left_.capacity() + sum_right_.capacity()) * sizeof(std::int32_t) +
         (norm_left_.capacity() + norm_right_.capacity()) * sizeof(float) + padded_left_.total() +
         padded_right_.total() +
         (left2_.capacity() + left_min_.capacity() + left_max_.capacity() + right2_.capacity() +
          right_min_.capacity() + right_max_.capacity() + derivative_left_.capacity() + derivative_right_.capacity() +
          gradient_cost_.capacity()) * sizeof(std::int16_t) +
         gray_left_.total() + gray_right_.total();
}

void MatchingCost::row_costs(int y, int d, int outside, std::int16_t* out, std::ptrdiff_t stride) const {
  const int w = width_;
  // x - d inside [0, w): x in [first, last).
  const int first = std::clamp(d, 0, w), last = std::clamp(w + d, 0, w);
  const auto out_of = [&](int x) -> std::int16_t& { return out[static_cast<std::ptrdiff_t>(x) * stride]; };
  for (int x = 0; x < first; ++x) out_of(x) = static_cast<std::int16_t>(outside);
  for (int x = last; x < w; ++x) out_of(x) = static_cast<std::int16_t>(outside);
  term_row(y, d, first, last, out, stride);
  if (gradient_cost_.empty()) return;
  const std::size_t row = static_cast<std::size_t>(y) * w;
  const std::int16_t* l = &derivative_left_[row];
  const std::int16_t* r = &derivative_right_[row];
  for (int x = first; x < last; ++x)
    out_of(x) = static_cast<std::int16_t>(out_of(x) + gradient_cost_[static_cast<std::size_t>(std::abs(l[x] - r[x - d]))]);
}

void MatchingCost::term_row(int y, int d, int first, int last, std::int16_t* out, std::ptrdiff_t stride) const {
  const auto out_of = [&](int x) -> std::int16_t& { return out[static_cast<std::ptrdiff_t>(x) * stride]; };
  const std::size_t row = static_cast<std::size_t>(y) * width_;
  if (term_ == DataTerm::kCensus) {
    census_hamming_row(&census_left_[row], &census_right_[row], d, first, last, out, stride);
    return;
  }
  if (term_ == DataTerm::kRank) {
    const std::uint8_t* l = &rank_left_[row];
    const std::uint8_t* r = &rank_right_[row];
    for (int x = first; x < last; ++x) out_of(x) = static_cast<std::int16_t>(std::abs(l[x] - r[x - d]));
    return;
  }
  if (term_ == DataTerm::kZncc) {
    zncc_row(y, d, first, last, out, stride);
    return;
  }
  const int channels = channels_;
  for (int x = first; x < last; ++x) {
    int sum = 0;
    const std::size_t kl0 = (row + x) * channels, kr0 = (row + x - d) * channels;
    for (int c = 0; c < channels; ++c) {
      const std::size_t kl = kl0 + c, kr = kr0 + c;
      const int left_to_right = std::max({0, left2_[kl] - right_max_[kr], right_min_[kr] - left2_[kl]});
      const int right_to_left = std::max({0, right2_[kr] - left_max_[kl], left_min_[kl] - right2_[kr]});
      sum += std::min(left_to_right, right_to_left);
    }
    out_of(x) = static_cast<std::int16_t>((sum + channels / 2) / channels);
  }
}

void MatchingCost::zncc_row(int y, int d, int first, int last, std::int16_t* out, std::ptrdiff_t stride) const {
  if (first >= last) return;
  const int window = zncc_window_, half = window / 2, n = window * window, w = width_;
  // Column sums of L(x + i, y + j) R(x - d + i, y + j) over j for the padded columns the row's
  // windows cover, then a running sum along the row: window multiplications per pixel, not n.
  const int columns = last - first + 2 * half;
  std::vector<std::int32_t> column(static_cast<std::size_t>(columns), 0);
  for (int j = 0; j < window; ++j) {
    const unsigned char* l = padded_left_.ptr<unsigned char>(y + j) + first;       // padded x = x - half + half
    const unsigned char* r = padded_right_.ptr<unsigned char>(y + j) + first - d;
    for (int c = 0; c < columns; ++c) column[c] += l[c] * r[c];
  }
  const std::size_t row = static_cast<std::size_t>(y) * w;
  std::int64_t cross = 0;
  for (int c = 0; c < window - 1; ++c) cross += column[c];
  for (int x = first; x < last; ++x) {
    cross += column[x - first + window - 1];
    const std::size_t kl = row + x, kr = row + x - d;
    const float norms = norm_left_[kl] * norm_right_[kr];
    int cost = kZnccUnits;  // a flat window: nothing to correlate
    if (norms > 0) {
      const double covariance_n2 = double(n) * double(cross) - double(sum_left_[kl]) * double(sum_right_[kr]);
      const double zncc = std::clamp(covariance_n2 / norms, -1.0, 1.0);
      cost = static_cast<int>(std::lround(kZnccUnits * (1.0 - zncc)));
    }
    out[static_cast<std::ptrdiff_t>(x) * stride] = static_cast<std::int16_t>(cost);
    cross -= column[x - first];
  }
}

}  // namespace visionpipe::stereo
