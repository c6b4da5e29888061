// stereo.rectify — undistorts and rectifies a stereo pair (Bouguet: cv::stereoRectify + remap).
//
// Purpose: makes epipolar lines horizontal so that the matchers can search along rows. The
//          calibration is read at open() (ours from calib.stereo_calibrate, OpenCV's
//          intrinsics.yml + extrinsics.yml, or, when `calibration` names a EuRoC recording's folder,
//          its cam0/cam1 sensor.yaml files; see visionpipe/common/calibration_file.hpp), the
//          rectification is computed with cv::stereoRectify for `alpha` and the output size, and
//          the undistort-rectify maps are built once (cv::initUndistortRectifyMap, fixed-point
//          CV_16SC2 maps) and reused for every frame (cv::remap). A view whose map is the identity
//          (every pixel maps onto itself, no fraction: a distortion-free camera already rectified,
//          such as the panoramic rig's parallel pinhole pairs in air) is passed through unchanged,
//          the same packet, without resampling: remap would copy it exactly. When the file gives no image
//          size (OpenCV's files), the first frame's size is taken and later frames must match.
//          The rectification stored in the file, if any, is not used: it was made for the
//          calibrating run's alpha; this stage's alpha and size decide.
//          `rectified_focal_px` sets the rectified views' focal length instead (principal point at
//          their centre): for a lens model that only holds inside the image, such as a flat port's
//          fitted rational model, where alpha's search of the border runs off (alpha 1 gives a
//          43 px focal length on share/rigs/panoramic_pair_underwater.yaml, alpha 0 crops to 686 px).
//          A fisheye calibration (camera_model: fisheye, the equidistant model, D = k1..k4) is
//          rectified with cv::fisheye::stereoRectify and its maps built by
//          cv::fisheye::initUndistortRectifyMap: `alpha` is then its balance and `fov_scale`
//          widens the field it chose; a rectified (pinhole) view cannot hold 180 deg, and holds a
//          130 deg lens's field only with a focal length of half-width / tan 65 deg
//          (rectified_focal_px: 200 at 858 px, as share/rigs/panoramic_fisheye_pair.yaml's pipelines do).
//          Reconfigurable (runtime profiles): calibration, extrinsics, translation_scale,
//          rectified_focal_px. The new
//          file is read and the maps rebuilt before the next frame (for its size when the file
//          gives none); the geometry packet changes from that frame on.
//          The calibration may come as a packet instead (the optional `calibration` input, a
//          stereo.geometry from geometry.stereo_calibration or calib.perturb): its original K, D,
//          R and T (T already in metres: translation_scale is not applied) replace the file's,
//          and the maps are rebuilt whenever a different packet arrives. `calibration` (the file)
//          may then be empty; with neither, the first frame fails.
// Output:  rectified images of the input's type with the camera names kept, and the geometry (P1 P2
//          Q baseline focal ..., visionpipe/geometry_types.hpp), the same shared value every frame.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.rectify`.
// Errors:  open: file missing / unparsable / without a matrix, an unknown camera_model, a fisheye
//          D that is not 1x4 (names the file, line and key).
//          process: left and right of different sizes, or a size other than the calibration's
//          (names the frame, both sizes and the file).
//
//   - id: rectify
//     stage: stereo.rectify
//     params: {calibration: stereo_calibration.yaml, alpha: 0}
//     inputs: {left: left.image, right: right.image}
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include <visionpipe/common/calibration_file.hpp>

namespace visionpipe::stereo {

class Rectify final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.rectify";
  static constexpr std::string_view kSummary =
      "undistort + rectify a stereo pair (Bouguet), maps cached; emits the rectified geometry";
  static constexpr InputPort<Image> kLeftIn{"left", "left camera image"};
  static constexpr InputPort<Image> kRightIn{"right", "right camera image"};
  static constexpr OutputPort<Image> kLeftOut{"left", "rectified left image"};
  static constexpr OutputPort<Image> kRightOut{"right", "rectified right image"};
  static constexpr InputPort<StereoGeometry> kCalibrationIn{
      "calibration", "optional: the calibration as a packet (its K, D, R, T), instead of the file", false};
  static constexpr OutputPort<StereoGeometry> kGeometry{"geometry", "rectified projection matrices, Q, baseline"};

  struct Params {
    std::string calibration;
    std::string extrinsics;
    double alpha = 0.0;
    double rectified_focal_px = 0.0;
    double fov_scale = 1.0;
    int output_width = 0;
    int output_height = 0;
    bool zero_disparity = true;
    std::string interpolation = "linear";
    double translation_scale = 1.0;
    std::string frame = "left_rectified";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeftIn).input(kRightIn).input(kCalibrationIn).output(kLeftOut).output(kRightOut).output(kGeometry)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("passed_through_count", "count", MetricGoal::kNone,
                "views passed through unchanged because their map is the identity (left and right counted)")
        .metric("baseline_m", "m", MetricGoal::kNone, "baseline of the rectified pair (when calibrated)")
        .metric("focal_px", "px", MetricGoal::kNone, "focal length of the rectified views (when calibrated)");
  }
  explicit Rectify(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void reconfigure(const OpenContext& ctx, const Params& params);
  Metrics metrics() const override;

 private:
  void load();
  void build(cv::Size image_size);
  void take_calibration_packet(const Packet& packet, std::uint64_t frame);

  Params params_;
  common::StereoCalibration calibration_;
  cv::Size image_size_;  // input size the maps are for; empty until built
  cv::Mat map_left_x_, map_left_y_, map_right_x_, map_right_y_;
  bool left_identity_ = false, right_identity_ = false;  // the map sends every pixel onto itself
  std::shared_ptr<const StereoGeometry> geometry_;
  const void* calibration_packet_ = nullptr;  // the `calibration` input the maps are for, if any
  bool have_calibration_ = false;
  std::uint64_t frames_ = 0, passed_through_ = 0;
};

}  // namespace visionpipe::stereo
