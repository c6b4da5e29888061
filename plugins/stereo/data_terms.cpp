#include "data_terms.hpp"

#include <algorithm>
#include <bit>

#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::stereo {

DataTerm data_term_from_name(const std::string& name) {
  if (name == "bt") return DataTerm::kBirchfieldTomasi;
  if (name == "census") return DataTerm::kCensus;
  VP_THROW("unknown data term '" << name << "' (bt or census)");
}

void census_transform(const cv::Mat& gray, int window, std::vector<std::uint64_t>& out) {
  VP_CHECK(gray.type() == CV_8UC1 && !gray.empty(), "census: the image must be non-empty 8-bit grey");
  VP_CHECK(window % 2 == 1 && window >= kMinCensusWindow && window <= kMaxCensusWindow,
           "census: the window must be odd in [" << kMinCensusWindow << ", " << kMaxCensusWindow << "], got "
                                                 << window);
  const int half = window / 2, w = gray.cols, h = gray.rows;
  cv::Mat padded;
  cv::copyMakeBorder(gray, padded, half, half, half, half, cv::BORDER_REPLICATE);
  out.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    std::uint64_t* row = &out[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) {
      const unsigned char centre = padded.at<unsigned char>(y + half, x + half);
      std::uint64_t bits = 0;
      for (int dy = 0; dy < window; ++dy) {
        const unsigned char* p = padded.ptr<unsigned char>(y + dy) + x;
        for (int dx = 0; dx < window; ++dx) {
          if (dy == half && dx == half) continue;
          bits = (bits << 1) | static_cast<std::uint64_t>(p[dx] < centre);
        }
      }
      row[x] = bits;
    }
  }
}

namespace {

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

}  // namespace

void MatchingCost::prepare(const cv::Mat& left, const cv::Mat& right, DataTerm term, int census_window) {
  VP_CHECK(!left.empty() && left.size() == right.size() && left.type() == right.type() &&
               (left.type() == CV_8UC1 || left.type() == CV_8UC3),
           "matching cost: the pair must be two non-empty 8-bit gray or BGR images of one size and type");
  term_ = term;
  width_ = left.cols;
  height_ = left.rows;
  channels_ = left.channels();
  if (term == DataTerm::kCensus) {
    census_transform(gray_of(left, gray_left_), census_window, census_left_);
    census_transform(gray_of(right, gray_right_), census_window, census_right_);
    max_cost_ = census_bits(census_window);
  } else {
    interpolated_extremes(left, left2_, left_min_, left_max_);
    interpolated_extremes(right, right2_, right_min_, right_max_);
    max_cost_ = 510;
  }
}

std::size_t MatchingCost::memory_bytes() const {
  return (census_left_.capacity() + census_right_.capacity()) * sizeof(std::uint64_t) +
         (left2_.capacity() + left_min_.capacity() + left_max_.capacity() + right2_.capacity() +
          right_min_.capacity() + right_max_.capacity()) * sizeof(std::int16_t) +
         gray_left_.total() + gray_right_.total();
}

void MatchingCost::row_costs(int y, int d, int outside, std::int16_t* out, std::ptrdiff_t stride) const {
  const int w = width_;
  // x - d inside [0, w): x in [first, last).
  const int first = std::clamp(d, 0, w), last = std::clamp(w + d, 0, w);
  const auto out_of = [&](int x) -> std::int16_t& { return out[static_cast<std::ptrdiff_t>(x) * stride]; };
  for (int x = 0; x < first; ++x) out_of(x) = static_cast<std::int16_t>(outside);
  for (int x = last; x < w; ++x) out_of(x) = static_cast<std::int16_t>(outside);
  const std::size_t row = static_cast<std::size_t>(y) * w;
  if (term_ == DataTerm::kCensus) {
    const std::uint64_t* l = &census_left_[row];
    const std::uint64_t* r = &census_right_[row];
    for (int x = first; x < last; ++x) out_of(x) = static_cast<std::int16_t>(std::popcount(l[x] ^ r[x - d]));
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

}  // namespace visionpipe::stereo
