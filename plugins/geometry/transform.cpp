#include "transform.hpp"

#include <algorithm>

namespace visionpipe::geometry {

void TransformStage::Params::declare(ParamBinder<Params>& b) {
  b.field("target_frame", &Params::target_frame, "frame the outputs are expressed in")
      .required()
      .check(checks::non_empty())
      .frame_name();
  b.field("source_frame", &Params::source_frame,
          "frame the points must arrive in (validate checks a chain joins it to target_frame); empty = any")
      .frame_name();
}

void TransformStage::open(const OpenContext& ctx) {
  tree_ = ctx.frames();
  calls_ = points_ = poses_ = 0;
  max_age_ns_ = 0;
}

RigidTransform TransformStage::lookup(const std::string& source, std::int64_t timestamp_ns, const char* what) {
  if (source.empty())
    VP_THROW("the " << what << " name no frame (the stage that made them must set it), so they cannot be moved to frame '"
                    << params_.target_frame << "'");
  std::int64_t age = 0;
  RigidTransform t = tree_.lookup(params_.target_frame, source, timestamp_ns, &age);
  max_age_ns_ = std::max(max_age_ns_, age);
  return t;
}

void TransformStage::process(ProcessContext& ctx) {
  set_call_transforms(tree_, ctx);
  const Points3D& in = ctx.require(kPoints);
  if (!params_.source_frame.empty() && in.frame != params_.source_frame)
    VP_THROW("the points are in frame '" << in.frame << "', but source_frame says they arrive in '"
                                         << params_.source_frame << "'");
  const RigidTransform to_target = lookup(in.frame, ctx.timestamp_ns(), "points");
  Points3D out;
  out.points.reserve(in.points.size());
  for (const cv::Point3d& p : in.points) out.points.push_back(to_target.apply(p));
  // A covariance turns with the frame (R S R^T); a translation does not change it.
  out.covariance.reserve(in.covariance.size());
  for (const cv::Matx33d& c : in.covariance) out.covariance.push_back(to_target.rotation * c * to_target.rotation.t());
  out.ids = in.ids;
  out.frame = params_.target_frame;
  points_ += out.points.size();
  ++calls_;
  ctx.put(kPointsOut, std::move(out));
  if (const auto pose = ctx.get(kPose)) {
    if (pose->from_frame.empty())
      VP_THROW("the pose names no frame of its own (from_frame is empty; it is expressed in '" << pose->to_frame << "')");
    ctx.put(kPoseOut, lookup(pose->to_frame, ctx.timestamp_ns(), "pose's parent frame").compose(*pose));
    ++poses_;
  }
}

Metrics TransformStage::metrics() const {
  Metrics m;
  m.values["calls_count"] = static_cast<double>(calls_);
  m.values["points_count"] = static_cast<double>(points_);
  m.values["poses_count"] = static_cast<double>(poses_);
  m.values["max_transform_age_ms"] = static_cast<double>(max_age_ns_) / 1e6;
  return m;
}

}  // namespace visionpipe::geometry
