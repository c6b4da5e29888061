// A stereo calibration file as the stereo.geometry packet: what stereo.rectify and
// geometry.stereo_calibration share, so that the two stages declare the file alike and fill the
// packet alike.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "visionpipe/common/calibration_file.hpp"

namespace visionpipe::common {

// The parameters naming a calibration file and how to read it, declared once for every stage that
// reads one. P needs the members calibration, extrinsics (std::string), translation_scale (double)
// and frame (std::string). The file's parameters are reconfigurable (a runtime profile swaps the
// land and underwater calibrations): the stage reloads the file in reconfigure(). A stage that can
// also take the calibration as a packet passes file_required = false (empty = from the packet).
template <class P>
void declare_calibration_file_params(ParamBinder<P>& b, bool file_required = true) {
  ParamBuilder calibration = b.field("calibration", &P::calibration,
                              file_required
                                  ? "stereo calibration file: ours (calib.stereo_calibrate), OpenCV's intrinsics.yml, "
                                    "or a EuRoC recording's folder (its mav0/cam0, cam1 sensor.yaml)"
                                  : "stereo calibration file: ours (calib.stereo_calibrate), OpenCV's intrinsics.yml, "
                                    "or a EuRoC recording's folder; empty = from the `calibration` input")
                          .path()
                          .reconfigurable();
  if (file_required) calibration.required();
  b.field("extrinsics", &P::extrinsics,
          "OpenCV's extrinsics.yml (R, T) when `calibration` has none; empty = extrinsics.yml beside it")
      .path().reconfigurable();
  b.field("translation_scale", &P::translation_scale,
          "metres per unit of T in the file: 1 for calib.stereo_calibrate's files; the square size in "
          "metres for OpenCV's stereo_calib sample files")
      .range(1e-9, 1e9).reconfigurable();
  b.field("frame", &P::frame, "coordinate frame name of the rectified left camera").check(checks::non_empty());
}

// cv::stereoRectify's outputs (CV_64F) for one calibration.
struct BouguetRectification {
  cv::Mat R1, R2, P1, P2, Q;
  cv::Rect valid_roi_left, valid_roi_right;
};

// cv::stereoRectify of `calibration` with T = T_m, for images of `image_size` rectified to
// `rectified_size`. Throws naming the calibration file when OpenCV refuses it (both calibrated-pair
// stages call it, so they rectify alike).
// focal_px > 0 replaces the projections stereoRectify chose for `alpha` (R1, R2 stay): both views
// get that focal length and the rectified image's centre as principal point, P2's baseline term
// and Q follow, and the valid ROIs are left empty (not computed). For a lens whose distortion
// model only holds inside the image (a flat port's fitted rational model), where alpha's search
// of the border can run off; zero_disparity must then be true.
// A fisheye calibration (calibration.lens) is rectified with cv::fisheye::stereoRectify: alpha is
// then its `balance` (0 = the focal length that keeps only valid pixels, 1 = the one that keeps
// every source pixel; -1 reads as 0) and fov_scale divides the focal length it chose (> 1 widens
// the rectified field). focal_px > 0 overrides both, as above.
BouguetRectification bouguet_rectify(const StereoCalibration& calibration, const cv::Mat& T_m, cv::Size image_size,
                                     cv::Size rectified_size, bool zero_disparity, double alpha,
                                     double focal_px = 0.0, double fov_scale = 1.0);

// The packet for `calibration` rectified as `rectification`.
//   T_m               the calibration's T in metres (the file's T times the stage's translation_scale)
//   rectified_size    size of the rectified images (stereoRectify's newImageSize)
//   calibration_size  image size the calibration is for
//   baseline_m        the caller's baseline (the stages derive it differently, see each)
// The camera names are left at the packet's defaults.
std::shared_ptr<StereoGeometry> geometry_from_calibration(const StereoCalibration& calibration, const cv::Mat& T_m,
                                                          const BouguetRectification& rectification,
                                                          cv::Size rectified_size, cv::Size calibration_size,
                                                          double baseline_m, const std::string& frame);

// The original calibration a stereo.geometry packet carries (K1 D1 K2 D2 R, T in metres, the
// calibrated image size), for stages that take the calibration as a packet rather than a file
// (stereo.rectify's `calibration` input, calib.perturb). `source` names it in messages.
StereoCalibration calibration_from_geometry(const StereoGeometry& geometry, const std::string& source);

// The frame checks both calibrated-pair stages make before anything else: neither image empty, and
// both the same size. Throws naming the frame.
void check_calibrated_pair(const Image& left, const Image& right, std::uint64_t frame);

}  // namespace visionpipe::common
