#include "head_kinematics.hpp"

#include <cmath>

namespace visionpipe::geometry {

RigidTransform head_camera_to_head(double tilt_rad, double pan_rad, const cv::Vec3d& offset_m) {
  const double ct = std::cos(tilt_rad), st = std::sin(tilt_rad);
  const double cp = std::cos(pan_rad), sp = std::sin(pan_rad);
  const cv::Matx33d tilt(1, 0, 0, 0, ct, st, 0, -st, ct);
  const cv::Matx33d pan(cp, 0, -sp, 0, 1, 0, sp, 0, cp);
  RigidTransform t;
  t.rotation = pan * tilt;
  t.translation = pan * offset_m;
  return t;
}

}  // namespace visionpipe::geometry
