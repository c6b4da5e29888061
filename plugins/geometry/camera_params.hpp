// geometry: the parameters of a stage that looks through one calibrated camera placed in the frame
// tree (geometry.ceiling_localize, geometry.object_angle): the file with its intrinsics, its name
// there and its optical frame. One declaration, so the two say it alike.
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

// P has std::string calibration, camera, camera_frame.
template <class P>
void declare_camera_in_tree(ParamBinder<P>& b) {
  b.field("calibration", &P::calibration,
          "rig file, sim scene file (their rig.cameras) or stereo calibration file with the camera's intrinsics")
      .path().required();
  b.field("camera", &P::camera, "the camera's name in the file (left or right for a stereo calibration)")
      .required().check(checks::non_empty());
  b.field("camera_frame", &P::camera_frame, "the camera's optical frame (x right, y down, z forward) in the frame tree")
      .required().check(checks::non_empty()).frame_name();
}

}  // namespace visionpipe::geometry
