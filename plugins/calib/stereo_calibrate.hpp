// calib.stereo_calibrate — calibrates a stereo pair from chessboard views (Zhang's method, OpenCV).
//
// Purpose: one frame = one view of a chessboard seen by both cameras. Each frame the inner corners
//          are found in both images (cv::findChessboardCorners + cornerSubPix); a frame where
//          either image does not show the whole board is logged (a warning; the log names the frame)
//          and skipped. At close() both cameras and their relative pose are estimated
//          (cv::stereoCalibrate; with `intrinsics: refine` or `fixed`, each camera is calibrated
//          alone first with cv::calibrateCamera; with `intrinsics: file` the cameras' K and D come
//          from `intrinsics_file` and stay fixed), the Bouguet rectification is computed
//          (cv::stereoRectify with `rectify_alpha`) and everything is written to `output`
//          atomically, in the layout described in calibration_file.hpp:
//          K1 D1 K2 D2 (k1 k2 p1 p2 k3) R T E F, image size, per-view and total RMS, R1 R2 P1 P2 Q.
//          T and the baseline are in metres, because square_size_m is. Views whose RMS exceeds
//          `outlier_factor` x the median view's are logged (a warning naming them) and listed in
//          the file as outlier_views; they are still used.
// Ports:   in left (image), right (image)   8-bit, gray or BGR, both of the same size every frame;
//                                           optional only so that a view without its partner is
//                                           refused instead of skipped
// Params:  board_columns       int 2..100     inner corners per board row               default 9
//          board_rows          int 2..100     inner corners per board column            default 6
//          square_size_m       double (0, 10] side of one square (m); > 0.5 warns
//                                             "did you give millimetres?"               default 0.025
//          square_size         double [0, 10] deprecated name of square_size_m; 0 = not
//                                             given; warns                              default 0
//          output              output_path    calibration file (.yaml)                  default "stereo_calibration.yaml"
//          min_views           int 1..10000   fewest usable views to calibrate          default 5
//          subpixel_window     int 1..50      half side of the cornerSubPix window (px) default 11
//          adaptive_threshold  bool           CALIB_CB_ADAPTIVE_THRESH                  default true
//          normalize_image     bool           CALIB_CB_NORMALIZE_IMAGE                  default true
//          fast_check          bool           CALIB_CB_FAST_CHECK (quick reject)        default false
//          intrinsics          enum           joint | refine | fixed | file: estimate intrinsics
//                                             inside stereoCalibrate from scratch, refine
//                                             per-camera results, keep them fixed, or read them
//                                             from intrinsics_file and keep them        default refine
//          intrinsics_file     path           K1 D1 K2 D2 for intrinsics: file (ours or
//                                             OpenCV's intrinsics.yml)                  default ""
//          fix_aspect_ratio    bool           CALIB_FIX_ASPECT_RATIO                    default false
//          zero_tangent_dist   bool           CALIB_ZERO_TANGENT_DIST (p1 = p2 = 0)     default false
//          same_focal_length   bool           CALIB_SAME_FOCAL_LENGTH (stereo step)     default false
//          fix_k3              bool           CALIB_FIX_K3 (k3 = 0)                     default false
//          max_iterations      int 1..10000   optimiser iterations                      default 100
//          epsilon             double > 0     optimiser convergence threshold           default 1e-6
//          rectify_alpha       double -1..1   cv::stereoRectify alpha for R1..Q: 0 = only valid
//                                             pixels, 1 = all source pixels, -1 = OpenCV's default
//                                             scaling                                   default 0
//          outlier_factor      double 0..1000 views above this x the median view RMS are
//                                             warned about; 0 = off                     default 3
// Errors:  process: a left view without a right one or the reverse (the inputs have different
//          numbers of views), left/right of different sizes or a size different from the first
//          view or from intrinsics_file's (names the frame), images that are not 8-bit. open: a
//          bad intrinsics_file (names file and key). close: fewer usable views than min_views
//          (says how many were seen and skipped), the file cannot be written.
// Metrics: views_seen_count, views_used_count, views_skipped_count, rms_px, left_rms_px,
//          right_rms_px (per-camera calibration; only with intrinsics refine or fixed), baseline_m,
//          outlier_views_count, frame{frame}_rms_px (each used view, both cameras).
//
//   - id: calibrate
//     stage: calib.stereo_calibrate
//     params: {board_columns: 9, board_rows: 6, square_size_m: 0.025, output: stereo.yaml}
//     inputs: {left: left.image, right: right.image}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include "calibration_file.hpp"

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
    double square_size = 0;  // deprecated name of square_size_m; 0 = not given
    std::string output = "stereo_calibration.yaml";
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
    double rectify_alpha = 0.0;
    double outlier_factor = 3.0;
    double effective_square_size_m() const;  // square_size when given, else square_size_m
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kLeft).input(kRight); }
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
  StereoCalibration fixed_;                 // intrinsics: file
  const OpenContext* log_ = nullptr;        // open()'s context, valid until close() returns
  cv::Mat gray_;  // scratch
  int views_seen_ = 0;
  int views_skipped_ = 0;
  bool calibrated_ = false;
  double rms_px_ = 0, left_rms_px_ = 0, right_rms_px_ = 0, baseline_m_ = 0;
};

}  // namespace visionpipe::calib
