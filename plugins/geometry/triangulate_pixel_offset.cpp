#include "triangulate_pixel_offset.hpp"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/undistort_points.hpp>

#include "targets.hpp"

namespace visionpipe::geometry {

void TriangulatePixelOffset::Params::declare(ParamBinder<Params>& b) {
  b.field("projection", &Params::projection,
          "rectified: P1, P2 of the rectified pair; original: K1[I|0], K2[R|T] with undistorted centres")
      .choices({"rectified", "original"});
  b.field("max_row_difference_px", &Params::max_row_difference_px,
          "rectified only: larger |v1 - v2| means two different targets, no point (0 = no check)")
      .range(0.0, 1e4).unit("px");
  b.field("sphere_radius_m", &Params::sphere_radius_m,
          "radius of a spherical target: correct the perspective shift of its image centre; 0 = off")
      .range(0.0, 10.0).unit("m");
  b.field("first_id", &Params::first_id, "id of the output point").range(0, 1e6);
}

std::optional<cv::Point2d> TriangulatePixelOffset::full_image_center(const Detections& detections,
                                                                     const Roi* roi,
                                                                     const cv::Size& image_size,
                                                                     const char* side,
                                                                     std::uint64_t frame) const {
  cv::Point2d offset{0, 0};
  if (roi) {
    // The detector crops the same way (ROI ∩ image), so both agree on the offset.
    const cv::Rect clipped =
        image_size.area() > 0 ? (roi->rect & cv::Rect(cv::Point(0, 0), image_size)) : roi->rect;
    if (clipped.empty()) return std::nullopt;
    if (detections.image_size.area() > 0 && detections.image_size != clipped.size())
      VP_THROW("frame " << frame << ": the " << side << " detections are for a " << detections.image_size.width
                        << "x" << detections.image_size.height << " image but the " << side << " ROI is "
                        << clipped.width << "x" << clipped.height
                        << "; with an ROI connected, the detections must be ROI-local (detect.hough_circle "
                           "with the same ROI and coordinates: roi), or the offset would be added twice");
    offset = {static_cast<double>(clipped.x), static_cast<double>(clipped.y)};  // (Δu, Δv)
  }
  const std::vector<size_t> best = best_first(detections, 1);
  if (best.empty()) return std::nullopt;
  // Eq. 20: x' = (u' + Δu, v' + Δv).
  return box_center(detections.items[best[0]].box) + offset;
}

void TriangulatePixelOffset::process(ProcessContext& ctx) {
  const Detections& left = ctx.require(kLeft);
  const Detections& right = ctx.require(kRight);
  const StereoGeometry& geometry = ctx.require(kGeometry);
  const auto left_roi = ctx.get(kLeftRoi);
  const auto right_roi = ctx.get(kRightRoi);
  const bool rectified = params_.projection == "rectified";
  const std::uint64_t frame = ctx.frame_index();
  ++frames_;

  cv::Matx34d P1, P2;
  cv::Size image_size;
  std::string frame_name;
  if (rectified) {
    check_rectified_geometry(geometry, frame);
    P1 = geometry.P1;
    P2 = geometry.P2;
    image_size = geometry.image_size;
    frame_name = geometry.frame;
  } else {
    if (!(geometry.K1(0, 0) > 0) || !(geometry.K2(0, 0) > 0) || !(cv::norm(geometry.T) > 0))
      VP_THROW("frame " << frame << ": projection 'original' needs the calibration's K1, K2 and T in the "
                           "stereo geometry (focal lengths " << geometry.K1(0, 0) << ", " << geometry.K2(0, 0)
                        << " px, |T| = " << cv::norm(geometry.T) << " m)");
    cv::Matx34d left_pose = cv::Matx34d::eye(), right_pose;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) right_pose(r, c) = geometry.R(r, c);
      right_pose(r, 3) = geometry.T[r];
    }
    P1 = geometry.K1 * left_pose;
    P2 = geometry.K2 * right_pose;
    image_size = geometry.calibration_image_size;
    frame_name = geometry.left_camera;
  }

  Points3D points;
  points.frame = points_frame(frame_name, rectified ? "frame" : "left_camera", frame);
  Metrics m;
  auto u1 = full_image_center(left, left_roi.get(), image_size, "left", frame);
  auto u2 = full_image_center(right, right_roi.get(), image_size, "right", frame);
  bool ok = u1 && u2;
  if (ok && !rectified) {
    // The projection matrices describe ideal pinhole cameras: remove the lens distortion first.
    const auto undistort = [&](cv::Point2d p, const cv::Matx33d& K, const std::vector<double>& D) {
      if (D.empty() && geometry.lens == LensModel::kPinhole) return p;
      return common::undistort_pixels({p}, cv::Mat(K), cv::Mat(D), geometry.lens, cv::Mat(K), "the pair's camera")[0];
    };
    *u1 = undistort(*u1, geometry.K1, geometry.D1);
    *u2 = undistort(*u2, geometry.K2, geometry.D2);
  }
  if (ok && rectified && params_.max_row_difference_px > 0 &&
      std::abs(u1->y - u2->y) > params_.max_row_difference_px) {
    ++rejected_rows_;
    ok = false;
    m.values["row_difference_px"] = u1->y - u2->y;
  }
  if (ok) {
    double residual = 0;
    points.points.push_back(params_.sphere_radius_m > 0
                                ? triangulate_sphere_center(P1, P2, *u1, *u2, params_.sphere_radius_m, &residual)
                                : triangulate_pixel_offset(P1, P2, *u1, *u2, &residual));
    points.ids.push_back(params_.first_id);
    ++triangulated_;
    m.values["residual_px"] = residual;
    m.values["row_difference_px"] = u1->y - u2->y;
    m.values["disparity_px"] = u1->x - u2->x;
    m.values["left_u_px"] = u1->x;
    m.values["left_v_px"] = u1->y;
  }
  m.values["triangulated"] = ok ? 1.0 : 0.0;
  ctx.put(kPoints, std::move(points));
  ctx.put(kMetrics, std::move(m));
}

Metrics TriangulatePixelOffset::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"triangulated_count", static_cast<double>(triangulated_)},
           {"rejected_row_difference_count", static_cast<double>(rejected_rows_)}}};
}

}  // namespace visionpipe::geometry
