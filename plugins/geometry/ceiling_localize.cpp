#include "ceiling_localize.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/undistort_points.hpp>

#include "camera_params.hpp"

namespace visionpipe::geometry {

void CeilingLocalize::Params::declare(ParamBinder<Params>& b) {
  declare_camera_in_tree(b);
  b.field("target_frame", &Params::target_frame, "the room frame (z up) the points are given in")
      .required().check(checks::non_empty()).frame_name();
  b.field("mark_height_m", &Params::mark_height_m, "height of the mark's seen face above target_frame's z = 0")
      .unit("m").range(-1e3, 1e3);
  b.field("pixels", &Params::pixels,
          "undistorted: the detections are in images undistorted with the camera matrix kept (image.undistort, "
          "alpha -1); distorted: raw images, the lens distortion is removed here")
      .choices({"undistorted", "distorted"});
  b.field("label", &Params::label, "only detections of this label; -1 = any").range(-1, 1 << 20);
  b.field("max_marks", &Params::max_marks, "highest-scoring detections kept per frame").range(1, 1000);
  b.field("border_margin_px", &Params::border_margin_px,
          "detections whose box comes this close to the image border are dropped (partly outside); 0 = keep all")
      .unit("px").range(0, 1 << 16);
  b.field("id", &Params::id, "id of the first point (the next ones count up)").range(-(1 << 20), 1 << 20);
}

void CeilingLocalize::open(const OpenContext& ctx) {
  camera_ = common::load_camera_intrinsics(params_.calibration, params_.camera);
  tree_ = ctx.frames();
  frames_ = located_ = without_mark_ = missing_plane_ = cut_by_border_ = 0;
}

std::optional<cv::Point3d> CeilingLocalize::on_plane(const cv::Point2d& pixel, const cv::Matx33d& K,
                                                     const RigidTransform& camera_to_target, double height) {
  // The ray through the pixel, in the camera's optical frame, then in the target frame.
  const cv::Vec3d ray_camera((pixel.x - K(0, 2)) / K(0, 0), (pixel.y - K(1, 2)) / K(1, 1), 1.0);
  const cv::Vec3d direction = camera_to_target.rotation * ray_camera;
  const cv::Vec3d origin = camera_to_target.translation;
  constexpr double kParallel = 1e-12;
  if (std::abs(direction[2]) < kParallel) return std::nullopt;
  const double s = (height - origin[2]) / direction[2];
  if (!(s > 0)) return std::nullopt;
  const cv::Vec3d p = origin + s * direction;
  return cv::Point3d(p[0], p[1], p[2]);
}

void CeilingLocalize::process(ProcessContext& ctx) {
  const Detections& in = ctx.require(kDetections);
  const std::uint64_t frame = ctx.frame_index();
  if (camera_.named_camera && !in.camera.empty() && in.camera != camera_.camera)
    VP_THROW("frame " << frame << ": the detections are in camera '" << in.camera << "' but the stage locates marks of camera '"
                      << camera_.camera << "' of '" << camera_.source << "'");
  if (!camera_.image_size.empty() && !in.image_size.empty() && in.image_size != camera_.image_size)
    VP_THROW("frame " << frame << ": the detections are in a " << in.image_size.width << "x" << in.image_size.height
                      << " image but camera '" << camera_.camera << "' of '" << camera_.source << "' is "
                      << camera_.image_size.width << "x" << camera_.image_size.height);
  std::vector<const Detection*> kept;
  const cv::Size size = in.image_size.empty() ? camera_.image_size : in.image_size;
  const int margin = params_.border_margin_px;
  for (const Detection& d : in.items) {
    if (params_.label >= 0 && d.label != params_.label) continue;
    const bool cut = margin > 0 && !size.empty() &&
                     (d.box.x < margin || d.box.y < margin || d.box.x + d.box.width > size.width - margin ||
                      d.box.y + d.box.height > size.height - margin);
    if (cut) {
      ++cut_by_border_;
      continue;
    }
    kept.push_back(&d);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const Detection* a, const Detection* b) { return a->score > b->score; });
  if (kept.size() > static_cast<size_t>(params_.max_marks)) kept.resize(static_cast<size_t>(params_.max_marks));

  Points3D out;
  out.frame = params_.target_frame;
  if (!kept.empty()) {
    const RigidTransform camera_to_target = tree_.lookup(params_.target_frame, params_.camera_frame, ctx.timestamp_ns());
    std::vector<cv::Point2d> centres, pixels;
    for (const Detection* d : kept) centres.emplace_back(d->box.x + d->box.width / 2, d->box.y + d->box.height / 2);
    if (params_.pixels == "distorted")
      pixels = common::undistort_pixels(centres, camera_.K, camera_.D, camera_.lens, camera_.K,
                                        "camera '" + camera_.camera + "' of '" + camera_.source + "'");
    else
      pixels = centres;
    const cv::Matx33d K(camera_.K);
    for (size_t k = 0; k < pixels.size(); ++k) {
      const auto p = on_plane(pixels[k], K, camera_to_target, params_.mark_height_m);
      if (!p) {
        ++missing_plane_;
        continue;
      }
      out.points.push_back(*p);
      out.ids.push_back(params_.id + static_cast<int>(k));
    }
  }
  located_ += out.points.size();
  if (kept.empty()) ++without_mark_;
  ++frames_;
  ctx.put(kPoints, std::move(out));
}

Metrics CeilingLocalize::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["located_count"] = static_cast<double>(located_);
  m.values["frames_without_mark_count"] = static_cast<double>(without_mark_);
  m.values["cut_by_border_count"] = static_cast<double>(cut_by_border_);
  m.values["rays_missing_plane_count"] = static_cast<double>(missing_plane_);
  return m;
}

}  // namespace visionpipe::geometry
