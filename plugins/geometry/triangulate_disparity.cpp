#include "triangulate_disparity.hpp"

#include <visionpipe/common/box_border.hpp>

#include <algorithm>
#include <cmath>

#include "targets.hpp"

namespace visionpipe::geometry {

void TriangulateDisparity::Params::declare(ParamBinder<Params>& b) {
  b.field("statistic", &Params::statistic, "robust statistic of the valid disparities in a region")
      .choices({"median", "mean", "trimmed_mean"});
  b.field("trim_fraction", &Params::trim_fraction, "trimmed_mean: share of the values cut at each end")
      .range(0.0, 0.49);
  b.field("region", &Params::region, "shape of the region inside a detection box: the inscribed ellipse or the box")
      .choices({"ellipse", "box"});
  b.field("region_scale", &Params::region_scale, "region size as a share of the box, about the box centre")
      .range(0.01, 1.0);
  b.field("min_valid_fraction", &Params::min_valid_fraction,
          "fewer valid disparities than this share of the region's pixels: no point for the target")
      .range(0.0, 1.0);
  b.field("method", &Params::method, "direct: X = B·x/d, Y = B·y/d, Z = B·f/d; q: through the matrix Q")
      .choices({"direct", "q"});
  b.field("max_targets", &Params::max_targets, "number of detections triangulated, best score first")
      .range(1, 1000);
  b.field("first_id", &Params::first_id, "id of the best target; the k-th best gets first_id + k").range(0, 1e6);
  b.field("border_margin_px", &Params::border_margin_px,
          "a box this close to the image border is cut by it and gets no point; -1 = use every box")
      .range(-1, 1000)
      .unit("px");
  b.field("sphere_radius_m", &Params::sphere_radius_m,
          "radius of a spherical target: move the point from its visible surface to its centre; 0 = off")
      .range(0.0, 10.0).unit("m");
  // Chosen on the panoramic test scenes (tests/pipelines/panoramic): SGBM's median disparity over
  // a textured sphere was within 0.2 px of the truth at 1.4-1.7 m; the box centre of a detector is
  // good to about a pixel.
  b.field("disparity_sigma_px", &Params::disparity_sigma_px,
          "standard deviation of a region's disparity statistic, for the points' covariance")
      .range(0.0, 100.0).unit("px");
  b.field("center_sigma_px", &Params::center_sigma_px,
          "standard deviation of a region's centre in x and y, for the points' covariance")
      .range(0.0, 1000.0).unit("px");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!(p.sphere_radius_m > 0)) return;
    // The correction integrates the visible depth over an inscribed disc, for these statistics.
    if (p.region != "ellipse")
      issues.push_back({"sphere_radius_m", "needs region: ellipse (the correction assumes a disc), got region box"});
    if (p.statistic == "trimmed_mean")
      issues.push_back({"sphere_radius_m", "needs statistic median or mean, got trimmed_mean"});
  });
}

namespace {

// The pixel of the ray bisecting the angles of the box's left/right and top/bottom edges (pixel
// coordinates as the box's; the rectified camera is a pinhole with focal_px and principal_left).
cv::Point2d sphere_center_pixel(const cv::Rect2d& box, const RectifiedPair& pair) {
  const double f = pair.focal_px, cx = pair.principal_left.x, cy = pair.principal_left.y;
  const auto bisect = [f](double a, double b, double c) {
    return std::tan(0.5 * (std::atan((a - c) / f) + std::atan((b - c) / f))) * f + c;
  };
  return {bisect(box.x, box.x + box.width, cx), bisect(box.y, box.y + box.height, cy)};
}

}  // namespace

TriangulateDisparity::TriangulateDisparity(const Params& params)
    : params_(params), statistic_(parse_statistic(params.statistic)) {
  const double r = params.sphere_radius_m, s2 = params.region_scale * params.region_scale;
  // Orthographic sphere, pixels uniform over a disc of relative radius s: the visible depth in
  // front of the centre is r·sqrt(1 - u) with u = ρ² uniform in [0, s²].
  if (r > 0)
    surface_to_center_m_ = statistic_ == Statistic::kMedian ? r * std::sqrt(1 - s2 / 2)
                                                            : r * 2 * (1 - std::pow(1 - s2, 1.5)) / (3 * s2);
}

TriangulateDisparity::RegionResult TriangulateDisparity::measure_region(const cv::Mat& disparity,
                                                                        const cv::Rect2d& box) {
  RegionResult result;
  result.center = box_center(box);
  const double half_w = params_.region_scale * box.width / 2.0;
  const double half_h = params_.region_scale * box.height / 2.0;
  if (!(half_w > 0) || !(half_h > 0)) return result;
  // Pixel k covers [k - 0.5, k + 0.5]; a pixel belongs to the region when its centre does.
  const int x0 = std::max(0, static_cast<int>(std::ceil(result.center.x - half_w)));
  const int x1 = std::min(disparity.cols - 1, static_cast<int>(std::floor(result.center.x + half_w)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(result.center.y - half_h)));
  const int y1 = std::min(disparity.rows - 1, static_cast<int>(std::floor(result.center.y + half_h)));
  const bool ellipse = params_.region == "ellipse";
  scratch_.clear();
  size_t region_pixels = 0;
  for (int y = y0; y <= y1; ++y) {
    const float* row = disparity.ptr<float>(y);
    const double dy = (y - result.center.y) / half_h;
    for (int x = x0; x <= x1; ++x) {
      if (ellipse) {
        const double dx = (x - result.center.x) / half_w;
        if (dx * dx + dy * dy > 1.0) continue;
      }
      ++region_pixels;
      if (Disparity::is_valid(row[x]) && row[x] > 0.0f) scratch_.push_back(row[x]);
    }
  }
  if (region_pixels == 0 || scratch_.empty()) return result;
  result.valid_fraction = static_cast<double>(scratch_.size()) / static_cast<double>(region_pixels);
  if (result.valid_fraction < params_.min_valid_fraction) return result;
  result.disparity = robust_statistic(scratch_, statistic_, params_.trim_fraction);
  result.ok = true;
  return result;
}

void TriangulateDisparity::process(ProcessContext& ctx) {
  const Disparity& disparity = ctx.require(kDisparity);
  const Detections& detections = ctx.require(kDetections);
  const StereoGeometry& geometry = ctx.require(kGeometry);
  if (disparity.values.type() != CV_32FC1)
    VP_THROW("frame " << ctx.frame_index() << ": disparity must be CV_32FC1 (float pixels), got type "
                      << cv::typeToString(disparity.values.type()));
  if (geometry.image_size.area() > 0 && disparity.values.size() != geometry.image_size)
    VP_THROW("frame " << ctx.frame_index() << ": disparity map is " << disparity.values.cols << "x"
                      << disparity.values.rows << " but the rectified geometry is for "
                      << geometry.image_size.width << "x" << geometry.image_size.height << " images");
  check_rectified_geometry(geometry, ctx.frame_index());

  RectifiedPair pair;
  pair.focal_px = geometry.focal_px;
  pair.baseline = geometry.baseline_m;
  pair.principal_left = geometry.principal_left;
  pair.principal_right_x = geometry.principal_right.x;

  Points3D points;
  points.frame = points_frame(geometry.frame, "frame", ctx.frame_index());
  Metrics frame_metrics;
  const std::vector<size_t> order = best_first(detections, static_cast<size_t>(params_.max_targets));
  size_t triangulated = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    if (common::box_cut_by_border(detections.items[order[k]].box, disparity.values.size(), params_.border_margin_px)) {
      ++truncated_total_;
      continue;
    }
    const RegionResult r = measure_region(disparity.values, detections.items[order[k]].box);
    if (k == 0) {
      frame_metrics.values["valid_fraction"] = r.valid_fraction;
      if (r.ok) frame_metrics.values["disparity_px"] = r.disparity;
    }
    if (!r.ok) continue;
    // A statistic at or below the principal-point offset is no point in front of the cameras:
    // the target is not triangulated this frame rather than the run stopping.
    if (!(r.disparity - (pair.principal_left.x - pair.principal_right_x) > 0)) continue;
    // A sphere: the ray through its centre bisects the angles of the box's opposite edges (the box
    // centre does not: off the axis a sphere images as an ellipse centred away from its centre's
    // projection, 0.1 m at 54 deg on the panoramic rig's 130 deg cameras).
    const cv::Point2d through = surface_to_center_m_ > 0 ? sphere_center_pixel(detections.items[order[k]].box, pair) : r.center;
    cv::Point3d p = params_.method == "q" ? triangulate_with_q(geometry.Q, through, r.disparity)
                                          : triangulate_rectified(pair, through, r.disparity);
    cv::Matx33d covariance =
        rectified_point_covariance(pair, through, r.disparity, params_.center_sigma_px, params_.disparity_sigma_px);
    // From the visible surface to the centre along that ray (surface_to_center_m_ along the ray, not
    // along z: the two differ by the ray's 1 / cos of its angle off the axis); the covariance scales
    // with the point.
    if (surface_to_center_m_ > 0) {
      const double scale = (cv::norm(p) + surface_to_center_m_) / cv::norm(p);
      p *= scale;
      covariance = covariance * (scale * scale);
    }
    points.points.push_back(p);
    points.covariance.push_back(covariance);
    points.ids.push_back(params_.first_id + static_cast<int>(k));
    ++triangulated;
  }
  targets_total_ += order.size();
  triangulated_total_ += triangulated;
  frame_metrics.values["targets_count"] = static_cast<double>(order.size());
  frame_metrics.values["triangulated_count"] = static_cast<double>(triangulated);
  ctx.put(kPoints, std::move(points));
  ctx.put(kMetrics, std::move(frame_metrics));
}

Metrics TriangulateDisparity::metrics() const {
  return {{{"truncated_count", static_cast<double>(truncated_total_)},
           {"targets_count", static_cast<double>(targets_total_)},
           {"triangulated_count", static_cast<double>(triangulated_total_)}}};
}

}  // namespace visionpipe::geometry
