#include "stereo_calibrate.hpp"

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

}  // namespace

void StereoCalibrate::Params::declare(ParamBinder<Params>& b) {
  b.field("board_columns", &Params::board_columns, "inner corners per chessboard row").range(2, 100);
  b.field("board_rows", &Params::board_rows, "inner corners per chessboard column").range(2, 100);
  b.field("square_size", &Params::square_size, "side of one chessboard square")
      .unit("m").max(100).check(strictly_positive());
  b.field("output", &Params::output, "calibration file to write (YAML, cv::FileStorage)").output_path()
      .check(checks::non_empty());
  b.field("min_views", &Params::min_views, "fewest views with the board found in both images").range(1, 10000);
  b.field("subpixel_window", &Params::subpixel_window, "half side of the cornerSubPix search window")
      .unit("px").range(1, 50);
  b.field("adaptive_threshold", &Params::adaptive_threshold, "findChessboardCorners: CALIB_CB_ADAPTIVE_THRESH");
  b.field("normalize_image", &Params::normalize_image, "findChessboardCorners: CALIB_CB_NORMALIZE_IMAGE");
  b.field("fast_check", &Params::fast_check, "findChessboardCorners: CALIB_CB_FAST_CHECK (quick reject)");
  b.field("intrinsics", &Params::intrinsics,
          "joint: estimate intrinsics in stereoCalibrate from scratch; refine: calibrate each camera "
          "first, then refine; fixed: calibrate each camera first and keep them")
      .choices({"joint", "refine", "fixed"});
  b.field("fix_aspect_ratio", &Params::fix_aspect_ratio, "CALIB_FIX_ASPECT_RATIO: fx / fy stays as first estimated");
  b.field("zero_tangent_dist", &Params::zero_tangent_dist, "CALIB_ZERO_TANGENT_DIST: p1 = p2 = 0");
  b.field("same_focal_length", &Params::same_focal_length, "CALIB_SAME_FOCAL_LENGTH in the stereo step");
  b.field("fix_k3", &Params::fix_k3, "CALIB_FIX_K3: k3 = 0");
  b.field("max_iterations", &Params::max_iterations, "optimiser iterations (termination criterion)").range(1, 10000);
  b.field("epsilon", &Params::epsilon, "optimiser convergence threshold (termination criterion)")
      .max(1).check(strictly_positive());
  b.field("rectify_alpha", &Params::rectify_alpha,
          "stereoRectify alpha for the stored R1 R2 P1 P2 Q: 0 = valid pixels only, 1 = all pixels, "
          "-1 = OpenCV's default")
      .range(-1, 1);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.board_columns == p.board_rows)
      issues.push_back({"board_rows", "a square board (" + std::to_string(p.board_rows) + "x" +
                                          std::to_string(p.board_rows) +
                                          " inner corners) is ambiguous under rotation; use a board with "
                                          "different numbers of inner corners per row and column"});
  });
}

void StereoCalibrate::open(const OpenContext& ctx) {
  node_id_ = ctx.node_id();
  image_size_ = {};
  left_points_.clear();
  right_points_.clear();
  view_names_.clear();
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
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const auto frame = ctx.frame_index();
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
       << " inner corners) not found in the " << (left_found ? "right" : "left") << " image; view skipped";
    ctx.log(LogLevel::kWarning, os.str());
    return;
  }
  left_points_.push_back(std::move(left_corners));
  right_points_.push_back(std::move(right_corners));
  view_names_.push_back("frame " + std::to_string(frame));
}

void StereoCalibrate::close() {
  if (calibrated_) return;  // close() is called once; guard anyway against a second call
  const int used = static_cast<int>(left_points_.size());
  if (used < params_.min_views)
    VP_THROW("only " << used << " of " << views_seen_ << " view(s) show the " << params_.board_columns << "x"
                     << params_.board_rows << " chessboard in both images (" << views_skipped_
                     << " skipped, see the warnings); at least min_views = " << params_.min_views
                     << " are needed; nothing was written to '" << params_.output << "'");

  std::vector<cv::Point3f> board;
  for (int r = 0; r < params_.board_rows; ++r)
    for (int c = 0; c < params_.board_columns; ++c)
      board.emplace_back(static_cast<float>(c * params_.square_size), static_cast<float>(r * params_.square_size), 0.f);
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
  try {
    if (params_.intrinsics != "joint") {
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
                      cv::CALIB_ZERO_DISPARITY, params_.rectify_alpha);
  } catch (const cv::Exception& e) {
    VP_THROW("calibration from " << used << " view(s) failed in OpenCV: " << e.err
                                 << "; nothing was written to '" << params_.output << "'");
  }
  if (!std::isfinite(rms_px_))
    VP_THROW("calibration from " << used << " view(s) did not converge (RMS is not finite); nothing was written to '"
                                 << params_.output << "'");
  c.rms_px = rms_px_;
  c.views = view_names_;
  c.board_columns = params_.board_columns;
  c.board_rows = params_.board_rows;
  c.square_size_m = params_.square_size;
  baseline_m_ = cv::norm(c.T);
  write_file_atomically(params_.output, common::calibration_to_yaml(c));
  calibrated_ = true;
}

Metrics StereoCalibrate::metrics() const {
  Metrics m;
  m.values["views_seen_count"] = views_seen_;
  m.values["views_used_count"] = static_cast<double>(left_points_.size());
  m.values["views_skipped_count"] = views_skipped_;
  if (calibrated_) {
    m.values["rms_px"] = rms_px_;
    m.values["left_rms_px"] = left_rms_px_;
    m.values["right_rms_px"] = right_rms_px_;
    m.values["baseline_m"] = baseline_m_;
  }
  return m;
}

}  // namespace visionpipe::calib
