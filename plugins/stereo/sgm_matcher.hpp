// The semi-global matcher stereo.sgm runs (Hirschmüller, PAMI 2008): a library of its own so that
// tests and the benchmark call it directly.
//
// Cost volume C(p, d): the data term of data_terms.hpp of left pixel p = (x, y) against right
// pixel (x - d, y): census (Hamming distance, in bits), rank (difference of ranks), zncc (1/32 of
// 1 - ZNCC) or Birchfield–Tomasi (bt, in grey levels, rounded up, capped at data_truncation), plus
// the optional gradient term (gradient_weight > 0, data_terms.hpp; for bt inside the cap, for the
// others capped at kMaxSgmDataCost). A right pixel outside the image costs the largest value.
// Aggregation along 8 paths r (horizontal, vertical and both diagonals, each both ways):
//   L_r(p, d) = C(p, d) + min(L_r(p-r, d), L_r(p-r, d±1) + P1, min_k L_r(p-r, k) + P2_r(p))
//               - min_k L_r(p-r, k)
//   P2_r(p) = max(P1, P2 * T / (T + |I(p) - I(p-r)|)), T = p2_intensity_scale grey levels of the
//   left grey image (0: P2 everywhere): a disparity jump is cheaper across an intensity edge.
//   S(p, d) = sum_r L_r(p, d).
// Prior (optional, stereo.support_points): where a pixel has a valid prior disparity mu (and a
// spread s, the reach of its triangle's points, 0 without one), every C(p, d) with |d - mu| >
// prior_radius + s is raised by prior_penalty before the aggregation, so the search is narrowed
// to mu ± (prior_radius + s) unless the data and the paths outweigh the penalty
// (a soft band: a wrong prior costs a penalty, not a wrong disparity for sure). Pixels without a
// prior keep the full range; without a prior at all the matcher is the one above, unchanged.
// Winner-take-all on S, then: invalid when another disparity more than 1 px away has
// S * (100 - uniqueness_ratio) / 100 below the best (as cv::StereoSGBM's uniquenessRatio);
// sub-pixel by the parabola through S at best - 1, best, best + 1; with median_filter, every valid
// pixel becomes the median of the valid values of its 3x3 neighbourhood (Hirschmüller 2008: it
// removes isolated outliers; invalid pixels stay invalid and are not counted). Pixels none of
// whose candidates x - d lies inside the right image are invalid.
//
// Arithmetic: path costs are uint16 (L <= C_max + P2, C_max including the prior's penalty; the sum of 8 paths <= 8 (C_max + P2) <=
// 65535, which the P2 limit guarantees), disparities padded to a multiple of 8 so the inner loop
// over d runs 8 lanes at a time with OpenCV's universal intrinsics (saturating adds; a scalar
// loop where there is no SIMD). Threads (cv::parallel_for_, i.e. the run's thread count): the
// cost volume and the winner-take-all by rows; the aggregation as two passes run side by side,
// the 4 paths coming from above and the left, the 4 from below and the right, each into its
// own sum. Every sum is an exact integer sum, so the map is bit-identical at any thread count.
// Memory: 6 bytes per pixel per (padded) disparity (the cost volume and the two sums), plus row
// buffers, the data term's prepared images and, with median_filter, 4 bytes per pixel; kept
// between frames of one size.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "data_terms.hpp"

namespace visionpipe::stereo::sgm {

// The defaults are stereo.sgm's (see sgm.hpp for how they were chosen).
struct SgmOptions {
  int min_disparity = 0;
  int num_disparities = 64;
  DataTerm data_term = DataTerm::kCensus;
  int census_window = 5;        // odd, 3..7 (census only)
  int rank_window = 5;          // odd, 3..15 (rank only)
  int zncc_window = 5;          // odd, 3..15 (zncc only)
  GradientTerm gradient;        // added to the term (data_terms.hpp); weight 0 = off
  int data_truncation = 20;     // grey levels (bt only)
  int p1 = 20;                  // cost units of the data term
  int p2 = 64;
  int p2_intensity_scale = 16;  // grey levels; 0 = constant P2
  int uniqueness_ratio = 0;     // %, 0 = off
  bool subpixel = true;
  bool median_filter = true;    // 3x3 median of the valid disparities (Hirschmüller 2008, sec. 3.4)
  int prior_radius = 6;         // px: with a prior, disparities within this (+ spread) of it cost nothing extra
  int prior_penalty = 8;        // cost units added to every other disparity of a pixel with a prior
};

inline constexpr int kMaxSgmPenalty = 7000;  // P1, P2: C_max + P2 <= 8191 keeps 8 path sums in uint16
// C_max: every term alone stays below it (rank 15x15: 224); a term plus its gradient term is
// capped here.
inline constexpr int kMaxSgmDataCost = 255;
// The prior's penalty: C_max (<= 255) + prior_penalty + P2 (<= kMaxSgmPenalty) <= 8191 still.
inline constexpr int kMaxPriorPenalty = 900;

class SgmMatcher {
 public:
  // Matches a rectified 8-bit pair (gray or BGR, one size and type; VP_CHECK, as the options) into
  // `disparity` (CV_32FC1, Disparity::kInvalid where invalid). Returns the pixels the uniqueness
  // test invalidated. `prior` (optional, CV_32FC1 of the images' size, VP_CHECK): a pixel with a
  // valid prior value mu has prior_penalty added to C(p, d) for every |d - mu| > prior_radius +
  // spread (`spread`: optional, CV_32FC1 of that size, px; 0 without it); pixels whose prior is
  // invalid keep their costs (the full range).
  std::int64_t match(const cv::Mat& left, const cv::Mat& right, const SgmOptions& options, cv::Mat& disparity,
                     const cv::Mat* prior = nullptr, const cv::Mat* spread = nullptr);
  std::size_t memory_bytes() const;

 private:
  struct PassScratch {
    std::vector<std::uint16_t> rows[2][3];   // previous / current row: diagonal from x - dir, vertical, diagonal from x + dir
    std::vector<std::uint16_t> row_min[2][3];
    std::vector<std::uint16_t> horizontal[2];
  };
  void aggregate_pass(int dir, std::vector<std::uint16_t>& sum, PassScratch& scratch) const;

  SgmOptions options_;
  int width_ = 0, height_ = 0, padded_ = 0;  // padded_: disparities rounded up to a multiple of 8
  MatchingCost cost_;
  cv::Mat gray_, filtered_;
  std::vector<std::uint16_t> volume_, forward_sum_, backward_sum_;
  std::vector<std::uint16_t> p2_of_gradient_;  // P2_r by |I(p) - I(p-r)|, 0..255
  PassScratch passes_[2];
};

}  // namespace visionpipe::stereo::sgm
