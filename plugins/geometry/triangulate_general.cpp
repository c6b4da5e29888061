#include "triangulate_general.hpp"

#include <vector>

#include "targets.hpp"

namespace visionpipe::geometry {

void TriangulateGeneral::Params::declare(ParamBinder<Params>& b) {
  b.field("equation", &Params::equation,
          "horizontal: Z from the right image's x (the paper's); vertical: from y; best: larger denominator")
      .choices({"horizontal", "vertical", "best"});
  b.field("undistort", &Params::undistort, "remove the lens distortion D1, D2 from the centres first");
  b.field("first_id", &Params::first_id, "id of the output point").range(0, 1e6);
}

TriangulateGeneral::TriangulateGeneral(const Params& params)
    : params_(params),
      equation_(params.equation == "horizontal" ? GeneralEquation::kHorizontal
                : params.equation == "vertical" ? GeneralEquation::kVertical
                                                : GeneralEquation::kBestConditioned) {}

void TriangulateGeneral::process(ProcessContext& ctx) {
  const Detections& left = ctx.require(kLeft);
  const Detections& right = ctx.require(kRight);
  const StereoGeometry& g = ctx.require(kGeometry);
  ++frames_;
  if (!(g.K1(0, 0) > 0) || !(g.K1(1, 1) > 0) || !(g.K2(0, 0) > 0) || !(g.K2(1, 1) > 0) || !(cv::norm(g.T) > 0))
    VP_THROW("frame " << ctx.frame_index() << ": the stereo geometry has no usable calibration (K1 focal "
                      << g.K1(0, 0) << " px, K2 focal " << g.K2(0, 0) << " px, |T| = " << cv::norm(g.T)
                      << " m); connect the output of the calibration or rectification stage");
  Points3D points;
  points.frame = points_frame(g.left_camera, "left_camera", ctx.frame_index());
  const auto best_left = best_first(left, 1);
  const auto best_right = best_first(right, 1);
  if (!best_left.empty() && !best_right.empty()) {
    static const std::vector<double> kNoDistortion;
    const auto& d1 = params_.undistort ? g.D1 : kNoDistortion;
    const auto& d2 = params_.undistort ? g.D2 : kNoDistortion;
    const LensModel lens = params_.undistort ? g.lens : LensModel::kPinhole;
    const cv::Point2d a = normalise_pixel(g.K1, d1, box_center(left.items[best_left[0]].box), lens);
    const cv::Point2d b = normalise_pixel(g.K2, d2, box_center(right.items[best_right[0]].box), lens);
    try {
      points.points.push_back(triangulate_general(g.K1(0, 0), a, g.K2(0, 0), b, g.R, g.T, equation_));
    } catch (const Error& e) {
      VP_THROW("frame " << ctx.frame_index() << ": " << e.what());
    }
    points.ids.push_back(params_.first_id);
    ++triangulated_;
  }
  ctx.put(kPoints, std::move(points));
}

Metrics TriangulateGeneral::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"triangulated_count", static_cast<double>(triangulated_)}}};
}

}  // namespace visionpipe::geometry
