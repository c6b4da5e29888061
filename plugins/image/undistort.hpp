// image.undistort — removes the lens distortion of one camera's images (radial-tangential or fisheye model).
//
// Purpose: mono undistortion for any camera of a rig, a sim scene or a stereo calibration (the
//          stereo pair has stereo.rectify, which undistorts and rectifies together). The camera
//          is read at open() from `calibration` (visionpipe/common/camera_intrinsics.hpp): a rig or
//          scene file and a camera name of its `rig.cameras`, or a stereo calibration file and
//          `camera: left` or `right`. The undistortion maps are built once
//          (cv::initUndistortRectifyMap, fixed-point CV_16SC2; cv::fisheye::initUndistortRectifyMap
//          for a fisheye camera, `model: fisheye` or camera_model: fisheye) and reused for every frame
//          (cv::remap, BORDER_CONSTANT black outside the source image).
//          The output's camera matrix: the input's K (alpha -1, the default: pixel coordinates
//          stay those of a pinhole camera with the calibrated K, so pinhole geometry downstream
//          reads the same file), or cv::getOptimalNewCameraMatrix's for alpha in [0, 1] (0 = only
//          valid pixels, 1 = every source pixel kept; for a fisheye
//          cv::fisheye::estimateNewCameraMatrixForUndistortRectify's with alpha as its balance);
//          its focal length and principal point are
//          the metrics.
// Output:  the undistorted image, of the input's type and size, with the input's camera name.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.undistort`.
// Errors:  open: file missing or unreadable, a camera it does not have (names the file, line and
//          the cameras it has). process: an image of another size than the camera's, or (rig and
//          scene files) an image named after another camera (names the frame).
//
//   - id: undistort
//     stage: image.undistort
//     params: {calibration: ../../share/scenes/service_robot.yaml, camera: ceiling}
//     inputs: {image: scene.image.2}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include <visionpipe/common/camera_intrinsics.hpp>

namespace visionpipe::image {

class Undistort final : public Stage {
 public:
  static constexpr std::string_view kName = "image.undistort";
  static constexpr std::string_view kSummary =
      "removes one camera's lens distortion (rig, scene or stereo calibration file), maps cached";
  static constexpr InputPort<Image> kIn{"image", "image of the camera, any type cv::remap takes"};
  static constexpr OutputPort<Image> kOut{"image", "undistorted image, same size and type"};

  struct Params {
    std::string calibration;
    std::string camera;
    double alpha = -1.0;
    std::string interpolation = "linear";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("fx_px", "px", MetricGoal::kNone, "focal length (x) of the undistorted images")
        .metric("fy_px", "px", MetricGoal::kNone, "focal length (y) of the undistorted images")
        .metric("cx_px", "px", MetricGoal::kNone, "principal point (x) of the undistorted images")
        .metric("cy_px", "px", MetricGoal::kNone, "principal point (y) of the undistorted images");
  }
  explicit Undistort(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The camera matrix of the output (after open, or after the first frame for files without a size).
  const cv::Mat& output_camera_matrix() const { return new_K_; }

 private:
  void build(cv::Size image_size);

  Params params_;
  common::CameraIntrinsics camera_;
  cv::Size image_size_;
  cv::Mat new_K_, map_x_, map_y_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::image
