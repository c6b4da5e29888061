#include "stereo_calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/calibration_file.hpp>

namespace visionpipe::calib {
namespace {

ValueCheck strictly_positive() {
  return {"> 0", [](const ParamValue& v) -> std::string {
            if (auto* d = std::get_if<double>(&v); d && !(*d > 0)) return "must be > 0, got " + format_value(v);
            return {};
          }};
}

constexpr double kMaxSquareSizeM = 10;        // beyond any board: refused
constexpr double kPlausibleSquareSizeM = 0.5;  // beyond a hand-held or wall board: warned

double median_of(std::vector<double> values) {
  if (values.empty()) return 0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2 == 1) return *mid;
  return (*mid + *std::max_element(values.begin(), mid)) / 2;
}

// One RMS per view over both cameras, from stereoCalibrate's Nx2 per-view errors.
std::vector<double> view_rms(const cv::Mat& per_view) {
  std::vector<double> out;
  for (int v = 0; v < per_view.rows; ++v) {
    const double l = per_view.at<double>(v, 0), r = per_view.at<double>(v, 1);
    out.push_back(std::sqrt((l * l + r * r) / 2));
  }
  return out;
}

// Views whose RMS exceeds factor x the median view's (none when factor is 0).
std::vector<size_t> outlier_views(const std::vector<double>& rms, double factor) {
  std::vector<size_t> out;
  if (factor <= 0 || rms.empty()) return out;
  const double limit = factor * median_of(rms);
  for (size_t v = 0; v < rms.size(); ++v)
    if (rms[v] > limit) out.push_back(v);
  return out;
}

// A view by its files when the source says them ("left03.png | right03.png"), else by its frame.
std::string view_name(const Image& left, const Image& right, std::uint64_t frame) {
  if (left.source.empty() || right.source.empty()) return "frame " + std::to_string(frame);
  return left.source + " | " + right.source;
}

}  // namespace

void StereoCalibrate::Params::declare(ParamBinder<Params>& b) {
  b.field("board_columns", &Params::board_columns, "inner corners per chessboard row").range(2, 100);
  b.field("board_rows", &Params::board_rows, "inner corners per chessboard column").range(2, 100);
  b.field("square_size_m", &Params::square_size_m, "side of one chessboard square, in metres (25 mm = 0.025)")
      .unit("m").max(kMaxSquareSizeM).check(strictly_positive()).deprecated_alias("square_size");
  b.field("calibration", &Params::calibration, "calibration file to write (YAML, cv::FileStorage)").output_path()
      .check(checks::non_empty()).deprecated_alias("output");
  b.field("camera_info_left", &Params::camera_info_left,
          "also write the left camera as a ROS camera_info YAML file; empty = not written").output_path();
  b.field("camera_info_right", &Params::camera_info_right,
          "also write the right camera as a ROS camera_info YAML file; empty = not written").output_path();
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.camera_info_left.empty() != p.camera_info_right.empty())
      issues.push_back({p.camera_info_left.empty() ? "camera_info_left" : "camera_info_right",
                        "must be given with " + std::string(p.camera_info_left.empty() ? "camera_info_right" : "camera_info_left") +
                            ": a ROS stereo calibration is the two cameras' files"});
  });
  b.field("min_views", &Params::min_views, "fewest views with the board found in both images").range(1, 10000);
  b.field("subpixel_window", &Params::subpixel_window, "half side of the cornerSubPix search window")
      .unit("px").range(1, 50);
  b.field("adaptive_threshold", &Params::adaptive_threshold, "findChessboardCorners: CALIB_CB_ADAPTIVE_THRESH");
  b.field("normalize_image", &Params::normalize_image, "findChessboardCorners: CALIB_CB_NORMALIZE_IMAGE");
  b.field("fast_check", &Params::fast_check, "findChessboardCorners: CALIB_CB_FAST_CHECK (quick reject)");
  b.field("intrinsics", &Params::intrinsics,
          "joint: estimate intrinsics in stereoCalibrate from scratch; refine: calibrate each camera "
          "first, then refine; fixed: calibrate each camera first and keep them")
      .choices({"joint", "refine", "fixed", "file"});
  b.field("intrinsics_file", &Params::intrinsics_file,
          "intrinsics: file: K1 D1 K2 D2 of cameras calibrated before (ours or OpenCV's intrinsics.yml), kept "
          "fixed (CALIB_FIX_INTRINSIC) while the pair's R and T are estimated")
      .path();
  b.field("outlier_factor", &Params::outlier_factor,
          "a view whose reprojection RMS exceeds this many times the median view's is reported (warning); 0 = off")
      .range(0, 1000);
  b.field("fix_aspect_ratio", &Params::fix_aspect_ratio, "CALIB_FIX_ASPECT_RATIO: fx / fy stays as first estimated");
  b.field("zero_tangent_dist", &Params::zero_tangent_dist, "CALIB_ZERO_TANGENT_DIST: p1 = p2 = 0");
  b.field("same_focal_length", &Params::same_focal_length, "CALIB_SAME_FOCAL_LENGTH in the stereo step");
  b.field("fix_k3", &Params::fix_k3, "CALIB_FIX_K3: k3 = 0");
  b.field("max_iterations", &Params::max_iterations, "optimiser iterations (termination criterion)").range(1, 10000);
  b.field("epsilon", &Params::epsilon, "optimiser convergence threshold (termination criterion)")
      .max(1).check(strictly_positive());
  b.field("alpha", &Params::alpha,
          "stereoRectify alpha for the stored R1 R2 P1 P2 Q: 0 = valid pixels only, 1 = all pixels, "
          "-1 = OpenCV's default")
      .range(-1, 1).deprecated_alias("rectify_alpha");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.intrinsics == "file" && p.intrinsics_file.empty())
      issues.push_back({"intrinsics_file", "intrinsics: file needs intrinsics_file (K1 D1 K2 D2 of both cameras)"});
    if (p.intrinsics != "file" && !p.intrinsics_file.empty())
      issues.push_back({"intrinsics_file", "is read only with intrinsics: file (intrinsics is '" + p.intrinsics + "')"});
    if (p.board_columns == p.board_rows)
      issues.push_back({"board_rows", "a square board (" + std::to_string(p.board_rows) + "x" +
                                          std::to_string(p.board_rows) +
                                          " inner corners) is ambiguous under rotation; use a board with "
                                          "different numbers of inner corners per row and column"});
  });
  b.warn_check([](const Params& p, const ParamValues&, std::vector<ParamIssue>& issues) {
    // A board's squares are millimetres to a few centimetres wide; half a metre is far more likely
    // millimetres given as metres (24.23 for 24.23 mm), which scales T and the baseline 1000 times.
    const double size = p.square_size_m;
    if (size > kPlausibleSquareSizeM)
      issues.push_back({"square_size_m",
                        "is " + format_value(size) + " m per square; did you give millimetres? (25 mm = 0.025)",
                        IssueSeverity::kWarning});
  });
}

void StereoCalibrate::open(const OpenContext& ctx) {
  node_id_ = ctx.node_id();
  log_ = &ctx;
  fixed_ = {};
  if (params_.intrinsics == "file") {
    fixed_ = common::load_intrinsics(params_.intrinsics_file);
    // cv::stereoCalibrate fits Brown-Conrady: fixing a fisheye's k1..k4 there would be silently wrong.
    if (fixed_.lens == LensModel::kFisheye)
      VP_THROW("intrinsics_file '" << params_.intrinsics_file << "' holds fisheye (equidistant) cameras; "
               << kName << " calibrates pinhole (Brown-Conrady) cameras only");
  }
  image_size_ = {};
  left_points_.clear();
  right_points_.clear();
  view_names_.clear();
  view_frames_.clear();
  view_rms_px_.clear();
  outliers_.clear();
  views_seen_ = views_skipped_ = 0;
  calibrated_ = false;
}

bool StereoCalibrate::find_corners(const cv::Mat& image, std::vector<cv::Point2f>& corners) const {
  int flags = 0;
  if (params_.adaptive_threshold) flags |= cv::CALIB_CB_ADAPTIVE_THRESH;
  if (params_.normalize_image) flags |= cv::CALIB_CB_NORMALIZE_IMAGE;
  if (params_.fast_check) flags |= cv::CALIB_CB_FAST_CHECK;
  const cv::Size board(params_.board_columns, params_.board_rows);
  if (!cv::findChessboardCorners(image, board, corners, flags)) return false;
  cv::cornerSubPix(image, corners, cv::Size(params_.subpixel_window, params_.subpixel_window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

void StereoCalibrate::process(ProcessContext& ctx) {
  const auto frame = ctx.frame_index();
  // Both ports are optional so that a view without its partner reaches the stage: with required
  // ports the executor would skip it, and a right list one image shorter (or shifted) would pair
  // the rest wrongly without a word.
  const auto left_packet = ctx.get(kLeft);
  const auto right_packet = ctx.get(kRight);
  if (!left_packet || !right_packet)
    VP_THROW("frame " << frame << ": a " << (left_packet ? "left" : "right") << " view without a "
                      << (left_packet ? "right" : "left") << " one, after " << views_seen_
                      << " pair(s): the left and right inputs have different numbers of views; "
                      << "nothing was written to '" << params_.calibration << "'");
  const Image& left = *left_packet;
  const Image& right = *right_packet;
  for (const Image* img : {&left, &right}) {
    if (img->mat.empty()) VP_THROW("frame " << frame << ": the " << (img == &left ? "left" : "right") << " image is empty");
    if (img->mat.depth() != CV_8U || (img->mat.channels() != 1 && img->mat.channels() != 3))
      VP_THROW("frame " << frame << ": the " << (img == &left ? "left" : "right")
                        << " image must be 8-bit gray or BGR, got depth " << img->mat.depth() << " with "
                        << img->mat.channels() << " channels");
  }
  if (left.mat.size() != right.mat.size())
    VP_THROW("frame " << frame << ": left image is " << left.mat.cols << "x" << left.mat.rows << " but right is "
                      << right.mat.cols << "x" << right.mat.rows << "; a stereo view needs both of one size");
  if (image_size_.empty()) image_size_ = left.mat.size();
  if (!fixed_.image_size.empty() && left.mat.size() != fixed_.image_size)
    VP_THROW("frame " << frame << ": images are " << left.mat.cols << "x" << left.mat.rows << " but the intrinsics in '"
                      << params_.intrinsics_file << "' are for " << fixed_.image_size.width << "x"
                      << fixed_.image_size.height);
  if (left.mat.size() != image_size_)
    VP_THROW("frame " << frame << ": images are " << left.mat.cols << "x" << left.mat.rows << " but earlier views were "
                      << image_size_.width << "x" << image_size_.height << "; one calibration needs one image size");
  ++views_seen_;

  std::vector<cv::Point2f> left_corners, right_corners;
  auto gray = [this](const cv::Mat& m) -> const cv::Mat& {
    if (m.channels() == 1) return m;
    cv::cvtColor(m, gray_, cv::COLOR_BGR2GRAY);
    return gray_;
  };
  const bool left_found = find_corners(gray(left.mat), left_corners);
  const bool right_found = left_found && find_corners(gray(right.mat), right_corners);
  if (!left_found || !right_found) {
    ++views_skipped_;
    std::ostringstream os;
    os << "chessboard (" << params_.board_columns << "x" << params_.board_rows
       << " inner corners) not found in the " << (left_found ? "right" : "left") << " image; view " << view_name(left, right, frame)
       << " skipped";
    ctx.log(LogLevel::kWarning, os.str());
    return;
  }
  left_points_.push_back(std::move(left_corners));
  right_points_.push_back(std::move(right_corners));
  view_names_.push_back(view_name(left, right, frame));
  view_frames_.push_back(frame);
}

void StereoCalibrate::close() {
  if (calibrated_) return;  // close() is called once; guard anyway against a second call
  const int used = static_cast<int>(left_points_.size());
  if (used < params_.min_views)
    VP_THROW("only " << used << " of " << views_seen_ << " view(s) show the " << params_.board_columns << "x"
                     << params_.board_rows << " chessboard in both images (" << views_skipped_
                     << " skipped, see the warnings); at least min_views = " << params_.min_views
                     << " are needed; nothing was written to '" << params_.calibration << "'");

  const double square_size_m = params_.square_size_m;
  std::vector<cv::Point3f> board;
  for (int r = 0; r < params_.board_rows; ++r)
    for (int c = 0; c < params_.board_columns; ++c)
      board.emplace_back(static_cast<float>(c * square_size_m), static_cast<float>(r * square_size_m), 0.f);
  const std::vector<std::vector<cv::Point3f>> object_points(static_cast<size_t>(used), board);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, params_.max_iterations,
                                  params_.epsilon);

  int mono_flags = 0;
  if (params_.fix_aspect_ratio) mono_flags |= cv::CALIB_FIX_ASPECT_RATIO;
  if (params_.zero_tangent_dist) mono_flags |= cv::CALIB_ZERO_TANGENT_DIST;
  if (params_.fix_k3) mono_flags |= cv::CALIB_FIX_K3;

  common::StereoCalibration c;
  c.image_size = image_size_;
  c.K1 = cv::Mat::eye(3, 3, CV_64F);
  c.K2 = cv::Mat::eye(3, 3, CV_64F);
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  int stereo_flags = mono_flags;
  if (params_.intrinsics == "file") {
    c.K1 = fixed_.K1.clone();
    c.D1 = fixed_.D1.clone();
    c.K2 = fixed_.K2.clone();
    c.D2 = fixed_.D2.clone();
    stereo_flags |= cv::CALIB_FIX_INTRINSIC;
  }
  try {
    if (params_.intrinsics == "refine" || params_.intrinsics == "fixed") {
      std::vector<cv::Mat> rvecs, tvecs;
      left_rms_px_ = cv::calibrateCamera(object_points, left_points_, image_size_, c.K1, c.D1, rvecs, tvecs,
                                         mono_flags, criteria);
      right_rms_px_ = cv::calibrateCamera(object_points, right_points_, image_size_, c.K2, c.D2, rvecs, tvecs,
                                          mono_flags, criteria);
      stereo_flags |= params_.intrinsics == "fixed" ? cv::CALIB_FIX_INTRINSIC : cv::CALIB_USE_INTRINSIC_GUESS;
    }
    if (params_.same_focal_length) stereo_flags |= cv::CALIB_SAME_FOCAL_LENGTH;
    cv::Mat per_view;
    rms_px_ = cv::stereoCalibrate(object_points, left_points_, right_points_, c.K1, c.D1, c.K2, c.D2, image_size_,
                                  c.R, c.T, c.E, c.F, per_view, stereo_flags, criteria);
    per_view.convertTo(c.per_view_rms_px, CV_64F);
    cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, image_size_, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                      cv::CALIB_ZERO_DISPARITY, params_.alpha);
  } catch (const cv::Exception& e) {
    VP_THROW("calibration from " << used << " view(s) failed in OpenCV: " << e.err
                                 << "; nothing was written to '" << params_.calibration << "'");
  }
  if (!std::isfinite(rms_px_))
    VP_THROW("calibration from " << used << " view(s) did not converge (RMS is not finite); nothing was written to '"
                                 << params_.calibration << "'");
  c.rms_px = rms_px_;
  c.views = view_names_;
  c.board_columns = params_.board_columns;
  c.board_rows = params_.board_rows;
  c.square_size_m = square_size_m;
  view_rms_px_ = view_rms(c.per_view_rms_px);
  outliers_ = outlier_views(view_rms_px_, params_.outlier_factor);
  for (size_t v : outliers_) c.outlier_views.push_back(view_names_[v]);
  baseline_m_ = cv::norm(c.T);
  // Every text is made before any file is written, so a refusal leaves nothing half-written.
  const std::string ours = common::calibration_to_yaml(c);
  std::string left_info, right_info;
  if (!params_.camera_info_left.empty()) {
    left_info = common::camera_info_to_yaml(c, common::CameraSide::kLeft, "left");
    right_info = common::camera_info_to_yaml(c, common::CameraSide::kRight, "right");
  }
  write_file_atomically(params_.calibration, ours);
  if (!params_.camera_info_left.empty()) {
    write_file_atomically(params_.camera_info_left, left_info);
    write_file_atomically(params_.camera_info_right, right_info);
  }
  calibrated_ = true;
  if (!outliers_.empty() && log_) {
    const double median = median_of(view_rms_px_);
    std::ostringstream os;
    os << outliers_.size() << " view(s) with a reprojection RMS above " << params_.outlier_factor << " x the median ("
       << median << " px), perhaps a blurred board or a mismatched pair:";
    for (size_t v : outliers_) os << " " << view_names_[v] << " (" << view_rms_px_[v] << " px)";
    log_->log(LogLevel::kWarning, os.str());
  }
}

Metrics StereoCalibrate::metrics() const {
  Metrics m;
  m.values["views_seen_count"] = views_seen_;
  m.values["views_used_count"] = static_cast<double>(left_points_.size());
  m.values["views_skipped_count"] = views_skipped_;
  if (calibrated_) {
    m.values["rms_px"] = rms_px_;
    // The per-camera calibrations run with intrinsics refine and fixed only.
    if (params_.intrinsics == "refine" || params_.intrinsics == "fixed") {
      m.values["left_rms_px"] = left_rms_px_;
      m.values["right_rms_px"] = right_rms_px_;
    }
    m.values["baseline_m"] = baseline_m_;
    m.values["outlier_views_count"] = static_cast<double>(outliers_.size());
    for (size_t v = 0; v < view_rms_px_.size(); ++v)
      m.values["frame" + std::to_string(view_frames_[v]) + "_rms_px"] = view_rms_px_[v];
  }
  return m;
}

}  // namespace visionpipe::calib
