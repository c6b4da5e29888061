// The service-robot paper's head kinematics (its Eqs. 7-8), for geometry.head_transform and tests.
#pragma once

#include <opencv2/core.hpp>

#include <visionpipe/types.hpp>

namespace visionpipe::geometry {

// The transform of the stereo camera's optical frame into the head frame for tilt α and pan θ
// (radians): p_head = R_pan(θ) · (R_tilt(α) · p_camera + offset_m). Optical axes (x right, y down,
// z forward): a positive tilt (looking down) takes a point ahead towards +y, a positive pan
// (turning left) towards -x. Frame names are left empty.
RigidTransform head_camera_to_head(double tilt_rad, double pan_rad, const cv::Vec3d& offset_m);

}  // namespace visionpipe::geometry
