#include "object_angle.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "camera_params.hpp"
#include "ceiling_localize.hpp"
#include "targets.hpp"

namespace visionpipe::geometry {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
// Edge pixels this close to a Hough segment refit it: Canny's edge of a straight border wanders by a
// pixel at most.
constexpr double kRefineBandPx = 1.5;

ValueCheck right_angle_or_straight() {
  return {"90 or 180", [](const ParamValue& v) -> std::string {
            const auto* d = std::get_if<double>(&v);
            if (d && *d != 90.0 && *d != 180.0) return "must be 90 (a rectangle's edges fold onto one angle) or 180, got " + std::to_string(*d);
            return {};
          }};
}

}  // namespace

void ObjectAngle::Params::declare(ParamBinder<Params>& b) {
  declare_camera_in_tree(b);
  b.field("target_frame", &Params::target_frame, "frame (z up) whose horizontal plane the angle is measured in")
      .required().check(checks::non_empty()).frame_name();
  b.field("label", &Params::label, "only detections of this label; -1 = any (the highest score is the region)").range(-1, 1 << 20);
  b.field("point_id", &Params::point_id, "the object's point among `points` by id; -1 = the first point").range(-1, 1 << 20);
  b.field("dilate_px", &Params::dilate_px, "the region grown by this on every side (the paper's expansion), so its outline is inside")
      .unit("px").range(0, 1000);
  b.field("canny_low", &Params::canny_low, "Canny's lower hysteresis threshold (gradient magnitude)").range(0, 10000);
  b.field("canny_high", &Params::canny_high, "Canny's upper hysteresis threshold (gradient magnitude)").range(0, 10000);
  b.field("hough_theta_deg", &Params::hough_theta_deg, "angle step of the Hough accumulator").unit("deg").range(0.05, 10);
  b.field("hough_votes", &Params::hough_votes, "accumulator votes a line needs (edge pixels on it)").range(1, 100000);
  b.field("max_gap_px", &Params::max_gap_px, "largest gap between edge pixels joined into one segment").unit("px").range(0, 1000);
  b.field("min_length_px", &Params::min_length_px, "segments shorter than this are dropped (the paper's threshold filter)")
      .unit("px").range(1, 100000);
  b.field("period_deg", &Params::period_deg,
          "angles are taken mod this: 90 for a rectangle (all four edges vote), 180 for one edge family")
      .unit("deg").check(right_angle_or_straight());
  b.field("family_tolerance_deg", &Params::family_tolerance_deg,
          "segments within this of the dominant direction are averaged, the others dropped")
      .unit("deg").range(0.1, 45);
  b.field("plane_offset_m", &Params::plane_offset_m,
          "the edges' plane above the object's point (the point is a mark on top; the edges a rim below)")
      .unit("m").range(-10, 10);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.canny_low > p.canny_high)
      issues.push_back({"canny_low", "must not exceed canny_high (" + std::to_string(p.canny_high) + "), got " +
                                         std::to_string(p.canny_low)});
  });
}

void ObjectAngle::open(const OpenContext& ctx) {
  camera_ = common::load_camera_intrinsics(params_.calibration, params_.camera);
  tree_ = ctx.frames();
  frames_ = measured_ = without_region_ = lines_found_ = lines_kept_ = 0;
}

void ObjectAngle::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  ++frames_;
  set_call_transforms(tree_, ctx);

  const Image& image = ctx.require(kImage);
  const Detections& detections = ctx.require(kDetections);
  const Points3D& points = ctx.require(kPoints);
  const cv::Mat& mat = image.mat;
  if (mat.depth() != CV_8U || (mat.channels() != 1 && mat.channels() != 3))
    VP_THROW("frame " << frame << ": the image must be 8-bit grey or BGR, got type " << cv::typeToString(mat.type()));
  for (const cv::Size size : {mat.size(), detections.image_size})
    if (!camera_.image_size.empty() && !size.empty() && size != camera_.image_size)
      VP_THROW("frame " << frame << ": the image or its detections are " << size.width << "x" << size.height
                        << " but camera '" << camera_.camera << "' of '" << camera_.source << "' is "
                        << camera_.image_size.width << "x" << camera_.image_size.height);

  const Detection* region = nullptr;
  for (const Detection& d : detections.items)
    if ((params_.label < 0 || d.label == params_.label) && (!region || d.score > region->score)) region = &d;
  const cv::Point3d* point = point_with_id(points, params_.point_id);
  if (!point && params_.point_id >= 0 && !points.points.empty())
    VP_THROW("frame " << frame << ": point_id " << params_.point_id << " is not among the " << points.points.size()
                      << " points (their ids name the object)");
  if (!region || !point) {
    ++without_region_;
    return;
  }
  if (points.frame.empty())
    VP_THROW("frame " << frame << ": the points name no frame, so the object's plane cannot be put in '"
                      << params_.target_frame << "'");

  // The dilated region, clipped to the image; pixel k spans [k - 0.5, k + 0.5] (types.hpp).
  const cv::Rect2d& box = region->box;
  const int d = params_.dilate_px;
  const cv::Rect roi = cv::Rect(cv::Point(static_cast<int>(std::floor(box.x + 0.5)) - d, static_cast<int>(std::floor(box.y + 0.5)) - d),
                                cv::Point(static_cast<int>(std::ceil(box.x + box.width - 0.5)) + d + 1,
                                          static_cast<int>(std::ceil(box.y + box.height - 0.5)) + d + 1)) &
                       cv::Rect(0, 0, mat.cols, mat.rows);
  if (roi.empty()) {
    ++without_region_;
    return;
  }
  if (mat.channels() == 3) cv::cvtColor(mat(roi), grey_, cv::COLOR_BGR2GRAY);
  else mat(roi).copyTo(grey_);
  cv::Canny(grey_, edges_, params_.canny_low, params_.canny_high, 3, true);
  cv::HoughLinesP(edges_, lines_, 1, params_.hough_theta_deg / kDegPerRad, params_.hough_votes, params_.min_length_px,
                  params_.max_gap_px);
  lines_found_ += lines_.size();

  const RigidTransform camera_to_target = tree_.lookup(params_.target_frame, params_.camera_frame, ctx.timestamp_ns());
  const double height = tree_.lookup(params_.target_frame, points.frame, ctx.timestamp_ns()).apply(*point).z +
                        params_.plane_offset_m;
  const cv::Matx33d K(camera_.K);
  std::vector<PlaneSegment> segments;
  if (!lines_.empty()) cv::findNonZero(edges_, edge_pixels_);
  for (const cv::Vec4i& found : lines_) {
    if (std::hypot(found[2] - found[0], found[3] - found[1]) < params_.min_length_px) continue;
    const cv::Vec4d l = refine_segment(found, edge_pixels_, kRefineBandPx);
    const auto a = CeilingLocalize::on_plane({l[0] + roi.x, l[1] + roi.y}, K, camera_to_target, height);
    const auto b = CeilingLocalize::on_plane({l[2] + roi.x, l[3] + roi.y}, K, camera_to_target, height);
    if (!a || !b) continue;  // a ray parallel to the plane or meeting it behind the camera
    const cv::Point3d v = *b - *a;
    segments.push_back({std::atan2(v.y, v.x) * kDegPerRad, std::hypot(v.x, v.y)});
  }
  size_t kept = 0;
  const auto angle = dominant_mean_angle(segments, params_.period_deg, params_.family_tolerance_deg, &kept);
  lines_kept_ += kept;
  if (!angle) return;
  ++measured_;
  ctx.put(kAngle, Scalar{*angle, "deg"});
}

Metrics ObjectAngle::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["measured_count"] = static_cast<double>(measured_);
  m.values["frames_without_region_count"] = static_cast<double>(without_region_);
  m.values["lines_found_count"] = static_cast<double>(lines_found_);
  m.values["lines_kept_count"] = static_cast<double>(lines_kept_);
  return m;
}

}  // namespace visionpipe::geometry
