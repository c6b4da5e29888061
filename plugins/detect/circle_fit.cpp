#include "circle_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::detect {

namespace {

constexpr double kSampleStep = 0.25;  // px along a ray
constexpr int kRejectionRounds = 3;
constexpr int kPasses = 4;             // refinement passes at most
constexpr double kConverged = 0.005;   // px: a pass that moves the circle less ends the refinement

// Bilinear sample of a CV_32FC1 image; the caller keeps (x, y) inside [0, cols-1] x [0, rows-1].
double sample(const cv::Mat& image, double x, double y) {
  const int x0 = std::min(static_cast<int>(x), image.cols - 2);
  const int y0 = std::min(static_cast<int>(y), image.rows - 2);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = image.ptr<float>(y0);
  const float* r1 = image.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

double median_of(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::optional<Circle> fit_circle(const std::vector<cv::Point2d>& points) {
  if (points.size() < 3) return std::nullopt;
  // Kåsa: x² + y² + D·x + E·y + F = 0 in coordinates centred on the points' mean (conditioning).
  cv::Point2d mean(0, 0);
  for (const auto& p : points) mean += p;
  mean *= 1.0 / static_cast<double>(points.size());
  cv::Matx33d AtA = cv::Matx33d::zeros();
  cv::Vec3d Atb(0, 0, 0);
  for (const auto& p : points) {
    const double x = p.x - mean.x, y = p.y - mean.y;
    const cv::Vec3d row(x, y, 1.0);
    AtA += row * row.t();
    Atb += row * (-(x * x + y * y));
  }
  cv::Vec3d def;
  if (!cv::solve(AtA, Atb, def, cv::DECOMP_SVD)) return std::nullopt;
  double a = -def[0] / 2, b = -def[1] / 2;
  const double r2 = a * a + b * b - def[2];
  if (!(r2 > 0)) return std::nullopt;
  double r = std::sqrt(r2);
  // Gauss-Newton on the geometric residuals |p - c| - r: the algebraic fit is biased on short arcs.
  for (int iteration = 0; iteration < 20; ++iteration) {
    cv::Matx33d JtJ = cv::Matx33d::zeros();
    cv::Vec3d Jtr(0, 0, 0);
    for (const auto& p : points) {
      const double dx = p.x - mean.x - a, dy = p.y - mean.y - b;
      const double d = std::hypot(dx, dy);
      if (!(d > 0)) continue;
      const cv::Vec3d J(-dx / d, -dy / d, -1.0);
      JtJ += J * J.t();
      Jtr += J * (d - r);
    }
    cv::Vec3d step;
    if (!cv::solve(JtJ, -Jtr, step, cv::DECOMP_CHOLESKY)) break;
    a += step[0];
    b += step[1];
    r += step[2];
    if (cv::norm(step) < 1e-10) break;
  }
  if (!(r > 0) || !std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
  return Circle{{a + mean.x, b + mean.y}, r};
}

namespace {

// Steps 0-2 of the header, once, from `coarse`.
std::optional<RefineResult> refine_once(const cv::Mat& image, const Circle& coarse, const RefineOptions& options) {
  // Work on a float patch just big enough for every ray (one pixel spare for the interpolation).
  const double reach = coarse.radius + options.band_px + 2.0;
  const cv::Rect wanted(static_cast<int>(std::floor(coarse.center.x - reach)),
                        static_cast<int>(std::floor(coarse.center.y - reach)),
                        static_cast<int>(std::ceil(2 * reach)) + 2, static_cast<int>(std::ceil(2 * reach)) + 2);
  const cv::Rect bounds = wanted & cv::Rect(0, 0, image.cols, image.rows);
  if (bounds.width < 3 || bounds.height < 3) return std::nullopt;
  cv::Mat patch;
  image(bounds).convertTo(patch, CV_32F);
  if (options.smoothing_sigma_px > 0) cv::GaussianBlur(patch, patch, cv::Size(), options.smoothing_sigma_px);
  const cv::Point2d origin(bounds.x, bounds.y);
  const cv::Point2d c = coarse.center - origin;

  const int samples = static_cast<int>(std::floor(2 * options.band_px / kSampleStep)) + 1;
  std::vector<double> profile(static_cast<size_t>(samples));
  std::vector<double> gradient(static_cast<size_t>(samples), 0.0);
  std::vector<cv::Point2d> edges;
  edges.reserve(static_cast<size_t>(options.rays));
  for (int k = 0; k < options.rays; ++k) {
    const double angle = 2.0 * CV_PI * k / options.rays;
    const cv::Point2d dir(std::cos(angle), std::sin(angle));
    const double r_first = std::max(0.0, coarse.radius - options.band_px);
    bool inside = true;
    for (int s = 0; s < samples && inside; ++s) {
      const cv::Point2d p = c + dir * (r_first + s * kSampleStep);
      inside = p.x >= 0 && p.y >= 0 && p.x <= patch.cols - 1 && p.y <= patch.rows - 1;
      if (inside) profile[static_cast<size_t>(s)] = sample(patch, p.x, p.y);
    }
    if (!inside) continue;
    // |dI/dr| by central differences; the peak must be inside the band, not on its ends.
    int best = -1;
    double best_gradient = 0;
    for (int s = 1; s + 1 < samples; ++s) {
      gradient[static_cast<size_t>(s)] =
          std::abs(profile[static_cast<size_t>(s + 1)] - profile[static_cast<size_t>(s - 1)]) / (2 * kSampleStep);
      if (gradient[static_cast<size_t>(s)] > best_gradient) {
        best_gradient = gradient[static_cast<size_t>(s)];
        best = s;
      }
    }
    if (best < 2 || best > samples - 3 || best_gradient < options.min_edge_strength) continue;
    const double g0 = gradient[static_cast<size_t>(best - 1)], g1 = gradient[static_cast<size_t>(best)],
                 g2 = gradient[static_cast<size_t>(best + 1)];
    const double curvature = g0 - 2 * g1 + g2;
    const double shift = curvature < 0 ? 0.5 * (g0 - g2) / curvature : 0.0;  // in samples, |shift| <= 0.5
    edges.push_back(c + dir * (r_first + (best + shift) * kSampleStep));
  }

  const int min_points = std::max(5, static_cast<int>(std::ceil(options.min_inlier_fraction * options.rays)));
  if (static_cast<int>(edges.size()) < min_points) return std::nullopt;
  std::vector<cv::Point2d> inliers = edges;
  std::optional<Circle> fit = fit_circle(inliers);
  for (int round = 0; round < kRejectionRounds && fit; ++round) {
    std::vector<double> residuals;
    residuals.reserve(inliers.size());
    for (const auto& p : inliers) residuals.push_back(std::abs(cv::norm(p - fit->center) - fit->radius));
    const double mad = median_of(residuals);
    const double limit = std::max(3.0 * 1.4826 * mad, 0.25);
    std::vector<cv::Point2d> kept;
    for (size_t i = 0; i < inliers.size(); ++i)
      if (residuals[i] <= limit) kept.push_back(inliers[i]);
    if (kept.size() == inliers.size()) break;
    if (static_cast<int>(kept.size()) < min_points) return std::nullopt;
    inliers.swap(kept);
    fit = fit_circle(inliers);
  }
  if (!fit) return std::nullopt;
  RefineResult result;
  result.circle = {fit->center + origin, fit->radius};
  result.edge_points = static_cast<int>(edges.size());
  result.inliers = static_cast<int>(inliers.size());
  double sum = 0;
  for (const auto& p : inliers) {
    const double e = cv::norm(p - fit->center) - fit->radius;
    sum += e * e;
  }
  result.rms_px = std::sqrt(sum / static_cast<double>(inliers.size()));
  return result;
}

}  // namespace

std::optional<RefineResult> refine_circle(const cv::Mat& image, const Circle& coarse, const RefineOptions& options) {
  VP_CHECK(image.channels() == 1 && !image.empty(),
           "circle refinement needs a non-empty single-channel image, got " << image.channels() << " channels");
  // Rays cast from a better centre cross the edge more squarely and sample it more evenly: repeat
  // from each fit until it stops moving, so the result hardly depends on the Hough start.
  std::optional<RefineResult> result;
  Circle start = coarse;
  for (int pass = 0; pass < kPasses; ++pass) {
    auto r = refine_once(image, start, options);
    if (!r) break;  // keep the last pass that found the circle (or none)
    const double moved = cv::norm(r->circle.center - start.center) + std::abs(r->circle.radius - start.radius);
    result = r;
    start = r->circle;
    if (moved < kConverged) break;
  }
  return result;
}

}  // namespace visionpipe::detect
