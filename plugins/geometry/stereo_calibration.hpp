// geometry.stereo_calibration — a stereo calibration file as a stereo.geometry packet, without
// resampling any image.
//
// Purpose: the triangulators that work on UNRECTIFIED images (geometry.triangulate_general, and
//          geometry.triangulate_pixel_offset with projection: original, which undistorts just the
//          two target centres) need the calibration — K1, D1, K2, D2, R, T — but not rectified
//          images; stereo.rectify would remap two full images every frame for nothing. This stage
//          reads the same files as stereo.rectify (ours from calib.stereo_calibrate, or OpenCV's
//          intrinsics.yml + extrinsics.yml; visionpipe/common/calibration_file.hpp) at open(), checks
//          every frame's pair against the calibrated size, and emits the geometry: the original
//          calibration, plus the Bouguet rectification (cv::stereoRectify for `alpha`) in P1, P2,
//          Q, R1, R2 so that the packet is complete. The camera names are the images' names.
//          Of the images only their sizes and camera names are used; the geometry is the same
//          shared value every frame.
//          Reconfigurable (runtime profiles): calibration, extrinsics, translation_scale. The new
//          file is read before the next frame and the triangulators get its geometry from then on.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.stereo_calibration`.
// Errors:  open: file missing, unparsable or without a matrix (names the file and the key);
//          process: left and right of different sizes, or not the calibrated size (names the frame,
//          both sizes and the file).
//
//   - id: calibration
//     stage: geometry.stereo_calibration
//     params: {calibration: stereo_calibration.yaml}
//     inputs: {left: camera_left.image, right: camera_right.image}
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include <visionpipe/common/calibration_file.hpp>

namespace visionpipe::geometry {

class StereoCalibrationStage final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.stereo_calibration";
  static constexpr std::string_view kSummary =
      "a stereo calibration file as stereo.geometry (K, D, R, T and P1/P2/Q), no image resampled";
  static constexpr InputPort<Image> kLeft{"left", "raw left image (its size and camera name)"};
  static constexpr InputPort<Image> kRight{"right", "raw right image (its size and camera name)"};
  static constexpr OutputPort<StereoGeometry> kGeometry{"geometry", "the calibration of the pair"};

  struct Params {
    std::string calibration;
    std::string extrinsics;
    double alpha = 0.0;
    bool zero_disparity = true;
    double translation_scale = 1.0;
    std::string frame = "left_rectified";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).output(kGeometry)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("baseline_m", "m", MetricGoal::kNone, "baseline of the calibrated pair (when calibrated)");
  }
  explicit StereoCalibrationStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void reconfigure(const OpenContext& ctx, const Params& params);
  Metrics metrics() const override;

 private:
  void build(cv::Size image_size, const std::string& left_camera, const std::string& right_camera);
  Params params_;
  common::StereoCalibration calibration_;
  std::shared_ptr<const StereoGeometry> geometry_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::geometry
