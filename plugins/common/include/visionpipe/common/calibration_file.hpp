// Stereo calibration files: writing ours (and ROS camera_info), reading the formats people have.
//
// Our file (written by calib.stereo_calibrate) is one cv::FileStorage YAML document:
//   image_width, image_height          pixels
//   camera_model                       pinhole (the default when absent: Brown-Conrady, D 1x4..1x14
//                                      as OpenCV orders it) or fisheye (equidistant, cv::fisheye:
//                                      D exactly 1x4, k1 k2 k3 k4); any other name is an error
//   K1 D1 K2 D2                        intrinsics (3x3) and distortion (1x5: k1 k2 p1 p2 k3)
//   R T                                p_right = R * p_left + T; T in metres
//   E F                                essential and fundamental matrices
//   R1 R2 P1 P2 Q                      Bouguet rectification (cv::stereoRectify) for `alpha`
//   rms_px, per_view_rms_px (Nx2: left, right), views ("<left file> | <right file>" or "frame N"),
//   outlier_views (views whose error is far above the median), board_columns,
//   board_rows, square_size_m, length_unit ("m")
// Read, by what the file holds (all with yaml-cpp, errors naming file, line and key):
//   - ours, and OpenCV's stereo_calib sample's two files: intrinsics.yml (M1 D1 M2 D2) and
//     extrinsics.yml (R T R1 R2 P1 P2 Q; T in units of its square size); K1/M1, K2/M2 are synonyms;
//     when the first file has no R/T they come from `extrinsics` (default: extrinsics.yml beside it);
//   - ROS camera_info (camera_calibration_parsers: image_width, camera_matrix, distortion_model
//     plumb_bob, rational_polynomial or equidistant (fisheye), distortion_coefficients, rectification_matrix,
//     projection_matrix): one file per camera; the right one is `extrinsics`, or the file beside the
//     left one with "left" in its name changed to "right" (ROS saves left.yaml and right.yaml). R and
//     T follow from the rectification: R = R2^T R1, T = R2^T t with P2 = K2' [I | t];
//   - Kalibr camchain.yaml (cam0, cam1: pinhole + radtan or equidistant, intrinsics [fu fv pu pv], resolution;
//     cam1.T_cn_cnm1 = the transform cam0 -> cam1);
//   - a EuRoC/ASL recording: its folder, or its mav0/cam0/sensor.yaml (euroc_calibration.hpp).
// Used by calib.stereo_calibrate (writes), stereo.rectify and geometry.stereo_calibration (read).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>

namespace visionpipe::common {

struct StereoCalibration {
  LensModel lens = LensModel::kPinhole;  // both cameras' (camera_model)
  cv::Mat K1, D1, K2, D2;  // CV_64F, 3x3 and 1xN (1x4 for a fisheye)
  cv::Mat R, T;            // CV_64F 3x3 and 3x1
  cv::Mat E, F;            // optional (empty when the file has none)
  cv::Mat R1, R2, P1, P2, Q;  // optional rectification stored in the file
  cv::Size image_size;     // 0x0 when the file does not say (OpenCV's files)
  double rms_px = -1.0;    // < 0 when unknown
  cv::Mat per_view_rms_px; // Nx2 CV_64F (left, right), optional
  std::vector<std::string> views;          // one name per row of per_view_rms_px
  std::vector<std::string> outlier_views;  // views whose error is far above the median
  int board_columns = 0, board_rows = 0;
  double square_size_m = 0.0;
  std::string source;      // file(s) it was read from, for messages
};

// Serialise to our YAML layout (see the top of this file); returns the document text.
std::string calibration_to_yaml(const StereoCalibration& calibration);

enum class CameraSide { kLeft, kRight };

// One camera of the pair as a ROS camera_info YAML document (K, D, R1/R2, P1/P2 and the image
// size; plumb_bob for 5 distortion values, rational_polynomial for 8, equidistant for a fisheye). Throws when the calibration
// has no rectification or image size, or another number of distortion values.
std::string camera_info_to_yaml(const StereoCalibration& calibration, CameraSide side, const std::string& camera_name);

// Read any layout above (chosen by the keys the file holds). Throws visionpipe::Error naming the file and the key when a
// required matrix is missing, has the wrong shape or a non-finite value, when T is zero, when a
// file is empty or cannot be parsed, or when camera_model is unknown or a fisheye's D is not 1x4.
StereoCalibration load_stereo_calibration(const std::filesystem::path& file,
                                          const std::filesystem::path& extrinsics = {});

// Only the intrinsics K1 D1 K2 D2 (and the image size when stated) of ours or OpenCV's
// intrinsics.yml (the other layouts are read whole), for calibrating a pair with cameras calibrated before; R and T are not needed.
// Same errors as load_stereo_calibration (non-finite values included).
StereoCalibration load_intrinsics(const std::filesystem::path& file);

// A lens model by its name in our files ("pinhole", "fisheye"); nullopt for any other.
std::optional<LensModel> lens_model_from_name(const std::string& name);

}  // namespace visionpipe::common
