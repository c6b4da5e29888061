// The support points and the disparity prior stereo.support_points computes (after ELAS, Geiger,
// Roser and Urtasun, "Efficient Large-Scale Stereo Matching", ACCV 2010): a library of its own so
// that tests and the benchmark call it directly.
//
// Support points: candidates on a grid of grid_step px (x, y = h, h + grid_step, ... with h =
// match_window / 2), each matched over the whole range [min_disparity, min_disparity +
// num_disparities - 1] by the sum of census Hamming distances (census_window) over a match_window
// x match_window box (ELAS sums descriptor differences the same way; census keeps the points
// robust to an exposure or response change between the views). Only disparities whose box lies
// inside both images are tried. A candidate is kept when
//   - texture: the grey-level standard deviation of its left box is at least min_texture (a flat
//     box matches anything);
//   - uniqueness: the best cost times 100 is below every other cost more than 1 px away times
//     (100 - uniqueness_ratio) (ELAS's support_threshold 0.85 is a ratio of 15 %);
//   - left-right: matching the right pixel x - d back over the range (with the same uniqueness
//     test) gives a disparity within max_lr_difference of d;
//   - not isolated: at least min_neighbours other kept points within neighbourhood grid cells
//     (each way) have disparities within neighbour_difference of its own (ELAS's
//     removeInconsistentSupportPoints: incon_window_size, incon_min_support, incon_threshold).
// Border points (border): the four image corners (corners, as ELAS's add_corners), or points every
// grid_step px along the four edges as well (edges), get the disparity of the nearest kept point,
// so that the triangulation reaches the image border. With the corners alone cv::Subdiv2D drops
// the slivers between them and the outermost points (a few % of the pixels along the edges keep
// no prior); edges covers every pixel but extrapolates more guesses (teddy: 5.95 -> 6.13 % with
// corners, 7.35 % with edges, stereo.sgm's defaults).
// Integer disparities (no sub-pixel refinement, as ELAS's support points).
//
// Prior: the Delaunay triangulation of the support points (cv::Subdiv2D); every pixel inside a
// triangle gets the plane through its three vertices (x, y, d) evaluated there; pixels in no
// triangle (outside the points' convex hull, or fewer than three points) are Disparity::kInvalid.
// Spread (optional): per pixel of a triangle, max(prior - lowest, highest - prior) of its three
// points' disparities (0 elsewhere): how far a search band must reach to hold all three.
//
// Threads: the grid rows are matched side by side (cv::parallel_for_); the points and the prior
// do not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "data_terms.hpp"

namespace visionpipe::stereo::support {

// The defaults are stereo.support_points' (see support_points.hpp for how they were chosen).
enum class BorderPoints { kNone, kCorners, kEdges };

struct SupportOptions {
  int min_disparity = 0;
  int num_disparities = 64;
  int grid_step = 5;              // px between candidates (ELAS candidate_stepsize 5)
  int census_window = 5;          // odd, 3..7
  int match_window = 5;           // odd, 3..15: box of census costs summed
  double min_texture = 4.0;       // grey levels (standard deviation of the left box)
  int uniqueness_ratio = 15;      // %, 0..99
  int max_lr_difference = 2;      // px
  int neighbourhood = 5;          // grid cells each way
  int neighbour_difference = 5;   // px
  int min_neighbours = 5;         // 0 = no isolated-point removal
  BorderPoints border = BorderPoints::kCorners;
};

struct SupportPoint {
  int x = 0, y = 0;
  float disparity = 0;
};

// How many candidates each test removed (a candidate counts once, at the first test it fails).
struct SupportCounts {
  std::int64_t candidates = 0, textureless = 0, ambiguous = 0, inconsistent = 0, isolated = 0, kept = 0;
  SupportCounts& operator+=(const SupportCounts& o) {
    candidates += o.candidates;
    textureless += o.textureless;
    ambiguous += o.ambiguous;
    inconsistent += o.inconsistent;
    isolated += o.isolated;
    kept += o.kept;
    return *this;
  }
};

class SupportMatcher {
 public:
  // Matches the support points of the left view of a rectified 8-bit pair (gray or BGR, one size
  // and type; VP_CHECK, as the options). `points` holds the kept points (and the border points, not
  // counted in counts.kept): the kept ones by row, then column, then the border's.
  SupportCounts match(const cv::Mat& left, const cv::Mat& right, const SupportOptions& options,
                      std::vector<SupportPoint>& points);

 private:
  cv::Mat gray_, gray_right_, mean_, mean_of_squares_;
  std::vector<std::uint64_t> census_left_, census_right_;
};

// The prior of `points` over an image of `size` (CV_32FC1, kInvalid outside every triangle) into
// `prior`, and its spread into `spread` when given. Points must lie inside the image (VP_CHECK).
void triangulated_prior(const std::vector<SupportPoint>& points, cv::Size size, cv::Mat& prior,
                        cv::Mat* spread = nullptr);

// The points as a sparse map (CV_32FC1: the disparity at each point, kInvalid elsewhere).
void support_map(const std::vector<SupportPoint>& points, cv::Size size, cv::Mat& map);

}  // namespace visionpipe::stereo::support
