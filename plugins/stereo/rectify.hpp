// stereo.rectify — undistorts and rectifies a stereo pair (Bouguet: cv::stereoRectify + remap).
//
// Purpose: makes epipolar lines horizontal so that the matchers can search along rows. The
//          calibration is read at open() (ours from calib.stereo_calibrate, or OpenCV's
//          intrinsics.yml + extrinsics.yml; see visionpipe/common/calibration_file.hpp), the
//          rectification is computed with cv::stereoRectify for `alpha` and the output size, and
//          the undistort-rectify maps are built once (cv::initUndistortRectifyMap, fixed-point
//          CV_16SC2 maps) and reused for every frame (cv::remap). When the file gives no image
//          size (OpenCV's files), the first frame's size is taken and later frames must match.
//          The rectification stored in the file, if any, is not used: it was made for the
//          calibrating run's alpha; this stage's alpha and size decide.
// Ports:   in  left (image), right (image)        raw camera images, the calibrated size
//          out left (image), right (image)        rectified images (same type; camera names kept)
//              geometry (stereo.geometry)         P1 P2 Q baseline focal ... (visionpipe/types.hpp),
//                                                 the same shared value every frame
// Params:  calibration        path            calibration file (ours, or OpenCV's intrinsics.yml) required
//          extrinsics         path            OpenCV's extrinsics.yml when `calibration` has no
//                                             R/T; "" = extrinsics.yml beside it      default ""
//          alpha              double -1..1    0 = only valid pixels, 1 = every source pixel,
//                                             -1 = OpenCV's default scaling           default 0
//          output_width       int 0..32768    rectified width; 0 = input width (px)    default 0
//          output_height      int 0..32768    rectified height; 0 = input height (px)  default 0
//          zero_disparity     bool            CALIB_ZERO_DISPARITY: same principal point in both
//                                             views, so points at infinity have d = 0  default true
//          interpolation      enum            nearest | linear | cubic | lanczos4      default linear
//          translation_scale  double > 0      metres per unit of T in the file: 1 for our files;
//                                             for OpenCV's sample files their square size default 1
//          frame              string          coordinate frame name of the rectified left camera
//                                                                                      default left_rectified
// Errors:  open: file missing / unparsable / without a matrix (names the file and the key).
//          process: left and right of different sizes, or a size other than the calibration's
//          (names the frame, both sizes and the file).
// Metrics: frames_count, baseline_m, focal_px.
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
  static constexpr OutputPort<StereoGeometry> kGeometry{"geometry", "rectified projection matrices, Q, baseline"};

  struct Params {
    std::string calibration;
    std::string extrinsics;
    double alpha = 0.0;
    int output_width = 0;
    int output_height = 0;
    bool zero_disparity = true;
    std::string interpolation = "linear";
    double translation_scale = 1.0;
    std::string frame = "left_rectified";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeftIn).input(kRightIn).output(kLeftOut).output(kRightOut).output(kGeometry);
  }
  explicit Rectify(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  void build(cv::Size image_size);

  Params params_;
  common::StereoCalibration calibration_;
  cv::Size image_size_;  // input size the maps are for; empty until built
  cv::Mat map_left_x_, map_left_y_, map_right_x_, map_right_y_;
  std::shared_ptr<const StereoGeometry> geometry_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::stereo
