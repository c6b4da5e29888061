// detect: sub-pixel refinement of a circle found by the Hough transform.
//
// cv::HoughCircles votes in an accumulator of cells dp pixels wide, so its centres are quantised to
// the cell grid (up to dp/2 px off) and its radii to whole pixels. refine_circle moves a coarse
// circle onto the image's edge with sub-pixel accuracy:
//   0. a patch around the circle is smoothed with a Gaussian of `smoothing_sigma_px` (noise);
//   1. along `rays` rays from the coarse centre, the intensity profile is sampled (bilinear, every
//      quarter pixel) over [r - band, r + band]; the edge on each ray is where |dI/dr| peaks, located
//      between samples by fitting a parabola through the peak and its two neighbours. Rays that
//      leave the image, whose peak lies on the end of the band (no edge inside it) or whose peak is
//      weaker than `min_edge_strength` are dropped;
//   2. a circle is fitted to those edge points: algebraic least squares (Kåsa) to start, then
//      Gauss-Newton on the geometric distance |p - c| - r; points farther than
//      max(3 · 1.4826 · MAD, 0.25 px) from the circle (clutter, an occluder's edge) are dropped and
//      the fit repeated, up to three times;
//   3. steps 0-2 are repeated from the fitted circle (at most 4 passes, until a pass moves it by
//      less than 0.005 px), so the result hardly depends on where the Hough transform put it.
// On a clean, antialiased edge this puts the centre within a few hundredths of a pixel (see the
// detect tests); it does not model the perspective ellipse of a sphere, whose centre lies
// x·(R/D)² outward of the projected sphere centre (see geometry.triangulate_pixel_offset).
#pragma once

#include <optional>

#include <opencv2/core.hpp>

namespace visionpipe::detect {

struct Circle {
  cv::Point2d center;  // pixels, origin at the centre of the top-left pixel
  double radius = 0;   // pixels
};

struct RefineOptions {
  double band_px = 4.0;            // search half-width around the coarse radius
  int rays = 180;
  double min_edge_strength = 4.0;  // grey levels per pixel of |dI/dr| at the edge
  double min_inlier_fraction = 0.3;  // of the rays; fewer: no refinement
  double smoothing_sigma_px = 1.0;   // Gaussian smoothing of the patch first; 0 = none
};

struct RefineResult {
  Circle circle;
  int edge_points = 0;  // rays that found an edge
  int inliers = 0;      // points the final fit used
  double rms_px = 0;    // RMS geometric residual of the inliers
};

// `image`: single-channel, any depth (converted to float internally).
// Returns none when too few edge points support a circle.
std::optional<RefineResult> refine_circle(const cv::Mat& image, const Circle& coarse, const RefineOptions& options);

// Least-squares circle through points: algebraic fit then geometric Gauss-Newton (exposed for tests).
std::optional<Circle> fit_circle(const std::vector<cv::Point2d>& points);

}  // namespace visionpipe::detect
