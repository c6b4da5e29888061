// The pixel-wise matching costs (data terms) the stereo matchers share: stereo.gc and stereo.sgm
// compute their cost volumes here, so both compare a left pixel (x, y) with the right pixel
// (x - d, y) in the same way.
//
//   bt      Birchfield–Tomasi: the smaller of the two one-sided distances between a pixel and the
//           other image's intensities interpolated half a pixel either way; mean over colour
//           channels. Unit: half grey levels (0..510). Compares raw intensities, so an exposure or
//           gain change between the views shows up as cost everywhere.
//   census  Census transform (Zabih & Woodfill 1994) of the grey image: one bit per pixel of a
//           square window (centre excluded), set when that pixel is darker than the centre; the
//           cost is the Hamming distance of the two bit strings. Unit: differing bits (0 ..
//           window^2 - 1). Depends only on the order of intensities inside the window, so any
//           monotonic change of the response (gain, gamma, black level, slow vignetting) leaves it
//           unchanged except where values clip. BGR input is converted to grey (cv::COLOR_BGR2GRAY)
//           first; outside the image the window reads the replicated border.
//   rank    Rank transform (Zabih & Woodfill 1994) of the grey image: per pixel, how many pixels of
//           a square window (centre excluded) are darker than the centre; the cost is the absolute
//           difference of the two ranks. Unit: rank levels (0 .. window^2 - 1). Invariant to the
//           same monotonic changes as census (it is census's bit count), with less detail: two
//           different patterns of one count look alike.
//   zncc    Zero-mean normalised cross-correlation of the two grey windows (window x window):
//           cost = round(32 * (1 - ZNCC)). Unit: 1/32 of (1 - ZNCC) (0 .. 64: 0 identical up to
//           gain and offset, 32 uncorrelated, 64 inverted). Invariant to an affine change of the
//           response inside the window; a window of (nearly) constant intensity in either view has
//           no correlation and costs 32. Replicated border, as census.
//
// Gradient term (optional, any of the four; off at weight 0, the costs then exactly the term's):
//   cost += round(gradient_weight * min(|dL(x, y) - dR(x - d, y)|, gradient_truncation))
// with dI(x, y) = (I(x + 1, y) - I(x - 1, y)) / 2 the central difference of the grey image along
// the row (grey levels per px; the replicated border at the image's ends). Central, not Sobel: it
// sits on the pixel itself, as the pixel-wise terms compare, and adds no vertical smoothing that
// would mix rows of different disparity. The weight is in the term's unit per grey level of
// derivative (a differing census bit, a rank level, 1/32 of 1 - ZNCC, or a grey level for bt);
// gradient_weight * gradient_truncation <= kMaxGradientCost. It adds what a sign-and-slope
// comparison sees that census and rank do not: the strength of an edge (both are blind to it),
// and it is invariant to an offset between the views (not to a gain).
//
// The costs are raw: each matcher scales and truncates them into its own energy (gc_matcher.hpp,
// sgm_matcher.hpp say how).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace visionpipe::stereo {

enum class DataTerm { kBirchfieldTomasi, kCensus, kRank, kZncc };

// "bt" | "census" | "rank" | "zncc" (the stage parameter's spelling); anything else is a
// visionpipe::Error naming the choices.
DataTerm data_term_from_name(const std::string& name);

inline constexpr int kMinCensusWindow = 3;
inline constexpr int kMaxCensusWindow = 7;  // 48 bits: one std::uint64_t per pixel

inline constexpr int kMinRankWindow = 3;
inline constexpr int kMaxRankWindow = 15;  // ranks 0..224: one byte per pixel
inline constexpr int kMinZnccWindow = 3;
inline constexpr int kMaxZnccWindow = 15;
inline constexpr int kZnccUnits = 32;      // cost units per unit of (1 - ZNCC)

// The term's window: census_window, rank_window or zncc_window; unused ones are ignored.
struct DataTermWindows {
  int census = 5, rank = 7, zncc = 5;
};

// The gradient term (see above); weight 0 = off.
struct GradientTerm {
  double weight = 0;    // term units per grey level of derivative difference, [0, kMaxGradientWeight]
  int truncation = 16;  // grey levels per px, [1, kMaxGradientTruncation]
};
inline constexpr double kMaxGradientWeight = 16;
inline constexpr int kMaxGradientTruncation = 255;
inline constexpr int kMaxGradientCost = 255;  // weight * truncation at most: the term adds <= 255 units

// Bits per census string: window^2 - 1 (the centre is not compared).
constexpr int census_bits(int window) { return window * window - 1; }

// Census transform of an 8-bit grey image into `out` (row-major, one word per pixel). `window`
// odd in [kMinCensusWindow, kMaxCensusWindow] (VP_CHECK).
void census_transform(const cv::Mat& gray, int window, std::vector<std::uint64_t>& out);

// Hamming distances of two rows of census strings, x in [first, last) against x - d:
// census_hamming_row writes out[x * stride] = popcount(left[x] ^ right[x - d]);
// add_census_hamming_row adds it to sums[x]. The build targets baseline x86-64, where
// std::popcount is a bit-twiddling routine about 4x slower than the POPCNT instruction, so on x86
// a copy compiled for POPCNT runs where the CPU has it (checked once); the counts are the same.
void census_hamming_row(const std::uint64_t* left, const std::uint64_t* right, int d, int first, int last,
                        std::int16_t* out, std::ptrdiff_t stride);
void add_census_hamming_row(const std::uint64_t* left, const std::uint64_t* right, int d, int first, int last,
                            int* sums);

// Rank transform of an 8-bit grey image (row-major, one byte per pixel). `window` odd in
// [kMinRankWindow, kMaxRankWindow] (VP_CHECK).
void rank_transform(const cv::Mat& gray, int window, std::vector<std::uint8_t>& out);

// One pair's data term, prepared once (census strings, ranks, window means and norms, or
// Birchfield–Tomasi's interpolated extremes of both images), then read a row and a disparity at a
// time (row_costs is const and may be called from several threads at once).
class MatchingCost {
 public:
  // `left` and `right`: 8-bit gray or BGR, one size and type (VP_CHECK). Only the term's own
  // window is read (VP_CHECK on its range); `gradient` (VP_CHECK on its ranges) is added to
  // every cost when its weight is > 0.
  void prepare(const cv::Mat& left, const cv::Mat& right, DataTerm term, const DataTermWindows& windows,
               const GradientTerm& gradient = {});

  // The largest cost the term can give (510 for bt, census_bits for census, window^2 - 1 for rank,
  // 2 * kZnccUnits for zncc), plus the gradient term's largest when it is on.
  int max_cost() const { return max_cost_; }
  int width() const { return width_; }
  // Bytes held between calls (the prepared strings or extremes, the grey conversions).
  std::size_t memory_bytes() const;
  int height() const { return height_; }

  // Costs of row y at disparity d for every x: out[x * stride] = cost of (x, y) against
  // (x - d, y); `outside` where x - d lies outside the right image.
  void row_costs(int y, int d, int outside, std::int16_t* out, std::ptrdiff_t stride) const;

 private:
  void term_row(int y, int d, int first, int last, std::int16_t* out, std::ptrdiff_t stride) const;
  void zncc_row(int y, int d, int first, int last, std::int16_t* out, std::ptrdiff_t stride) const;

  DataTerm term_ = DataTerm::kCensus;
  int width_ = 0, height_ = 0, channels_ = 1, max_cost_ = 0;
  cv::Mat gray_left_, gray_right_;
  std::vector<std::uint64_t> census_left_, census_right_;
  std::vector<std::uint8_t> rank_left_, rank_right_;
  // ZNCC: the replicated-border grey images, and per pixel the window's sum and
  // sqrt(n sum I^2 - (sum I)^2) (0 where the window is flat).
  int zncc_window_ = 0;
  cv::Mat padded_left_, padded_right_;
  std::vector<std::int32_t> sum_left_, sum_right_;
  std::vector<float> norm_left_, norm_right_;
  // Birchfield–Tomasi, per pixel and channel, in half grey levels: 2 I, and the min / max of I
  // interpolated half a pixel either way.
  std::vector<std::int16_t> left2_, left_min_, left_max_, right2_, right_min_, right_max_;
  // The gradient term: 2 dI per pixel (I(x + 1) - I(x - 1), -255..255) of both grey images, and
  // the cost added by |2 dL - 2 dR| (0..510), in the term's raw unit (half grey levels for bt).
  // Empty when the term is off.
  std::vector<std::int16_t> derivative_left_, derivative_right_, gradient_cost_;
};

}  // namespace visionpipe::stereo
