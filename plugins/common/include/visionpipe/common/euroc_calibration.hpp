// The stereo calibration of a EuRoC/ASL recording, from its cameras' sensor.yaml files.
//
// mav0/cam0/sensor.yaml and mav0/cam1/sensor.yaml each give a pinhole camera with radial-tangential
// distortion:
//   T_BS                     {rows: 4, cols: 4, data: [16 values, row-major]}: sensor -> body
//   resolution               [width, height]
//   intrinsics               [fu, fv, cu, cv]
//   distortion_coefficients  [k1, k2, p1, p2]
// The pair's extrinsics follow from the two poses in the body frame: T_c1_c0 = inv(T_B_c1) T_B_c0,
// i.e. R = R_B_c1^T R_B_c0 and T = R_B_c1^T (t_B_c0 - t_B_c1), OpenCV's p_right = R p_left + T
// with cam0 the left camera. T is in metres (EuRoC's baseline is 0.110 m).
#pragma once

#include <filesystem>

#include "visionpipe/common/calibration_file.hpp"

namespace visionpipe::common {

// True when `folder` is a EuRoC recording's mav0 folder or holds one (mav0/cam0/sensor.yaml).
bool is_euroc_folder(const std::filesystem::path& folder);

// The calibration of cam0 (left) and cam1 (right) of the recording in `folder` (mav0 or the folder
// holding it); `source` names both files. Throws naming the file and the key when a key is missing
// or malformed, the model is not pinhole + radial-tangential, T_BS is not a rigid transform, the
// two resolutions differ or the cameras coincide.
StereoCalibration load_euroc_stereo_calibration(const std::filesystem::path& folder);

}  // namespace visionpipe::common
