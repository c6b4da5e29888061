// One camera's intrinsics and lens distortion, read from a file that describes several cameras:
//   - a rig file or a sim scene file (share/rigs/*.yaml, share/scenes/*.yaml): `rig.cameras`, each
//     {name, intrinsics: {fx, fy, cx, cy, width, height}, distortion: {k1, k2, p1, p2, k3}}
//     (distortion optional, = 0; the renderer's model is OpenCV's radial-tangential one), or
//     {model: fisheye, fisheye: {k1, k2, k3, k4}} (the equidistant model, cv::fisheye's); a scene
//     whose rig is `rig: {file: ...}` is followed to that rig file;
//   - a stereo calibration file in any layout load_stereo_calibration reads (calibration_file.hpp):
//     camera "left" is K1 D1, "right" is K2 D2.
// Used by image.undistort, geometry.ceiling_localize, depth.at_detections. Errors (visionpipe::Error) name the file and, for rig files, the line:
// a camera the file does not have (listing the ones it has), a missing or non-positive fx/fy,
// missing width/height, an unknown distortion key, an unknown model, `fisheye` without model: fisheye.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>

namespace visionpipe::common {

struct CameraIntrinsics {
  std::string camera;   // as asked for
  LensModel lens = LensModel::kPinhole;
  cv::Mat K;            // 3x3 CV_64F
  cv::Mat D;            // 1x5 CV_64F: k1 k2 p1 p2 k3 (or the calibration file's 1xN); a fisheye's 1x4 k1..k4
  cv::Size image_size;  // 0x0 when the file does not say (OpenCV's calibration files)
  bool named_camera = false;  // true for rig/scene files, whose camera names images carry
  std::string source;   // the file, for messages
};

CameraIntrinsics load_camera_intrinsics(const std::filesystem::path& file, const std::string& camera);

}  // namespace visionpipe::common
