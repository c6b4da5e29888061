// calib.stereo_calibrate — calibrates a stereo pair from chessboard views (Zhang's method, OpenCV).
//
// Purpose: one frame = one view of a chessboard seen by both cameras. Each frame the inner corners
//          are found in both images (cv::findChessboardCorners + cornerSubPix); a frame where
//          either image does not show the whole board is logged (a warning; the log names the frame)
//          and skipped. At close() both cameras and their relative pose are estimated
//          (cv::stereoCalibrate; with `intrinsics: refine` or `fixed`, each camera is calibrated
//          alone first with cv::calibrateCamera; with `intrinsics: file` the cameras' K and D come
//          from `intrinsics_file` and stay fixed), the Bouguet rectification is computed
//          (cv::stereoRectify with `alpha`) and everything is written to `calibration`
//          atomically, in the layout described in calibration_file.hpp:
//          K1 D1 K2 D2 (k1 k2 p1 p2 k3) R T E F, image size, per-view and total RMS, R1 R2 P1 P2 Q;
//          with camera_info_left/right, also as the two cameras' ROS camera_info files (which
//          stereo.rectify reads back as the same pair).
//          T and the baseline are in metres, because square_size_m is (> 0.5 m warns "did you
//          give millimetres?"). Views whose RMS exceeds `outlier_factor` x the median view's are
//          logged (a warning naming their files) and listed in the file as outlier_views; they
//          are still used.
// Input:   8-bit gray or BGR pairs, one size for the whole run. The ports are optional only so
//          that a view without its partner is refused instead of skipped. left_rms_px /
//          right_rms_px are the per-camera calibrations' errors, 0 with intrinsics: joint.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe calib.stereo_calibrate`.
// Errors:  process: a left view without a right one or the reverse (the inputs have different
//          numbers of views), left/right of different sizes or a size different from the first
//          view or from intrinsics_file's (names the frame), images that are not 8-bit. open: a
//          bad intrinsics_file (names file and key), or one of fisheye cameras (this stage fits
//          Brown-Conrady only; its output file says camera_model: pinhole). close: fewer usable views than min_views
//          (says how many were seen and skipped), the file cannot be written.
//
//   - id: calibrate
//     stage: calib.stereo_calibrate
//     params: {board_columns: 9, board_rows: 6, square_size_m: 0.025, calibration: stereo.yaml}
//     inputs: {left: left.image, right: right.image}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include <visionpipe/common/calibration_file.hpp>

namespace visionpipe::calib {

class StereoCalibrate final : public Stage {
 public:
  static constexpr std::string_view kName = "calib.stereo_calibrate";
  static constexpr std::string_view kSummary =
      "stereo calibration from chessboard views: intrinsics, R, T, rectification, RMS, to a YAML file";
  // Optional so that a view without its partner reaches process() and is refused (see there).
  static constexpr InputPort<Image> kLeft{"left", "left camera view of the chessboard", false};
  static constexpr InputPort<Image> kRight{"right", "right camera view of the same board pose", false};

  struct Params {
    int board_columns = 9;
    int board_rows = 6;
    double square_size_m = 0.025;
    std::string calibration = "stereo_calibration.yaml";
    std::string camera_info_left;   // ROS camera_info files of the two cameras; empty = not written
    std::string camera_info_right;
    int min_views = 5;
    int subpixel_window = 11;
    bool adaptive_threshold = true;
    bool normalize_image = true;
    bool fast_check = false;
    std::string intrinsics = "refine";
    std::string intrinsics_file;
    bool fix_aspect_ratio = false;
    bool zero_tangent_dist = false;
    bool same_focal_length = false;
    bool fix_k3 = false;
    int max_iterations = 100;
    double epsilon = 1e-6;
    double alpha = 0.0;
    double outlier_factor = 3.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight)
        .metric("views_seen_count", "count", MetricGoal::kNone, "view pairs seen")
        .metric("views_used_count", "count", MetricGoal::kNone, "view pairs with the pattern found in both")
        .metric("views_skipped_count", "count", MetricGoal::kNone, "view pairs without the pattern in both")
        .metric("rms_px", "px", MetricGoal::kLower, "stereo reprojection error (RMS)")
        .metric("left_rms_px", "px", MetricGoal::kLower, "left camera's reprojection error (RMS)")
        .metric("right_rms_px", "px", MetricGoal::kLower, "right camera's reprojection error (RMS)")
        .metric("baseline_m", "m", MetricGoal::kNone, "calibrated baseline")
        .metric("outlier_views_count", "count", MetricGoal::kLower,
                "used views whose RMS exceeds outlier_factor x the median view's (warned, still used)")
        .metric("frame{frame}_rms_px", "px", MetricGoal::kLower, "one used view's reprojection error, both cameras (RMS)");
  }
  explicit StereoCalibrate(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  bool find_corners(const cv::Mat& image, std::vector<cv::Point2f>& corners) const;

  Params params_;
  std::string node_id_;
  cv::Size image_size_;
  std::vector<std::vector<cv::Point2f>> left_points_, right_points_;
  std::vector<std::string> view_names_;
  std::vector<std::uint64_t> view_frames_;  // frame index of each used view
  std::vector<double> view_rms_px_;         // per used view, both cameras
  std::vector<size_t> outliers_;            // indices into the used views
  common::StereoCalibration fixed_;         // intrinsics: file
  const OpenContext* log_ = nullptr;        // open()'s context, valid until close() returns
  cv::Mat gray_;  // scratch
  int views_seen_ = 0;
  int views_skipped_ = 0;
  bool calibrated_ = false;
  double rms_px_ = 0, left_rms_px_ = 0, right_rms_px_ = 0, baseline_m_ = 0;
};

}  // namespace visionpipe::calib
