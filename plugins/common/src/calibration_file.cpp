#include "visionpipe/common/calibration_file.hpp"

#include <algorithm>
#include <string>
#include <system_error>

#include <opencv2/core/persistence.hpp>

#include <visionpipe/error.hpp>

#include "visionpipe/common/euroc_calibration.hpp"
#include "yaml_file.hpp"

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

constexpr const char* kKind = "calibration file";

void write_matrix(cv::FileStorage& fs, const char* key, const cv::Mat& m) {
  if (!m.empty()) fs << key << m;
}

// One matrix by any of its names; empty when absent. Checks the shape when present; distortion
// vectors come as 1xN or Nx1 and T as 3x1 or 1x3.
cv::Mat read_matrix(const YamlFile& file, std::initializer_list<const char*> keys, int rows, int cols_min,
                    int cols_max, bool required, const char* what) {
  for (const char* key : keys) {
    const YAML::Node node = file.root()[key];
    if (!node.IsDefined() || node.IsNull()) continue;
    cv::Mat m = file.matrix(node, key, what, 64);
    if (rows == 1 && m.cols == 1 && m.rows > 1) m = m.t();
    if (rows == 3 && cols_min == 1 && m.rows == 1 && m.cols == 3) m = m.t();
    if (rows > 1 && m.rows == 1 && m.cols == rows * cols_min && cols_min == cols_max) m = m.reshape(1, rows).clone();
    if (m.rows != rows || m.cols < cols_min || m.cols > cols_max) {
      std::string expected = std::to_string(rows) + "x" + std::to_string(cols_min);
      if (cols_max != cols_min) expected += ".." + std::to_string(cols_max);
      file.fail(node, "key '" + std::string(key) + "' (" + what + ") is " + std::to_string(m.rows) + "x" +
                          std::to_string(m.cols) + ", expected " + expected);
    }
    return m;
  }
  if (required) {
    std::string names;
    for (const char* key : keys) names += std::string(names.empty() ? "'" : " or '") + key + "'";
    file.fail("has no " + names + " (" + what + ")");
  }
  return {};
}

bool has(const YamlFile& file, const char* key) {
  const YAML::Node node = file.root()[key];
  return node.IsDefined() && !node.IsNull();
}

// per_view_rms_px: one row (left, right) per calibration view, so no fixed row count.
cv::Mat read_per_view_errors(const YamlFile& file) {
  constexpr const char* kKey = "per_view_rms_px";
  if (!has(file, kKey)) return {};
  const YAML::Node node = file.root()[kKey];
  cv::Mat m = file.matrix(node, kKey, "reprojection error per view", 200000);
  if (m.cols != 2)
    file.fail(node, std::string("key '") + kKey + "' is " + std::to_string(m.rows) + "x" + std::to_string(m.cols) +
                        ", expected Nx2 (left, right reprojection error per view)");
  return m;
}

void read_optional_rectification(const YamlFile& file, StereoCalibration& c) {
  c.R1 = read_matrix(file, {"R1"}, 3, 3, 3, false, "left rectification rotation");
  c.R2 = read_matrix(file, {"R2"}, 3, 3, 3, false, "right rectification rotation");
  c.P1 = read_matrix(file, {"P1"}, 3, 4, 4, false, "left rectified projection");
  c.P2 = read_matrix(file, {"P2"}, 3, 4, 4, false, "right rectified projection");
  c.Q = read_matrix(file, {"Q"}, 4, 4, 4, false, "disparity-to-depth matrix");
}

constexpr const char* kCameraModel = "camera_model";

void read_intrinsics(const YamlFile& file, StereoCalibration& c) {
  if (has(file, kCameraModel)) {
    const YAML::Node node = file.root()[kCameraModel];
    const std::string name = file.text(node, kCameraModel);
    const std::optional<LensModel> lens = lens_model_from_name(name);
    if (!lens)
      file.fail(node, "key 'camera_model' is '" + name + "'; expected pinhole (Brown-Conrady, D 1x4..1x14) or "
                      "fisheye (equidistant, D 1x4: k1 k2 k3 k4)");
    c.lens = *lens;
  }
  const bool fisheye = c.lens == LensModel::kFisheye;
  // A fisheye has exactly k1..k4: a 1x5 D there is a pinhole's vector under the wrong model.
  const int d_min = 4, d_max = fisheye ? 4 : 14;
  const char* left_what = fisheye ? "left fisheye distortion k1 k2 k3 k4" : "left distortion";
  const char* right_what = fisheye ? "right fisheye distortion k1 k2 k3 k4" : "right distortion";
  c.K1 = read_matrix(file, {"K1", "M1"}, 3, 3, 3, true, "left camera matrix");
  c.D1 = read_matrix(file, {"D1"}, 1, d_min, d_max, true, left_what);
  c.K2 = read_matrix(file, {"K2", "M2"}, 3, 3, 3, true, "right camera matrix");
  c.D2 = read_matrix(file, {"D2"}, 1, d_min, d_max, true, right_what);
}

cv::Size read_image_size(const YamlFile& file, const char* width_key, const char* height_key) {
  const bool w = has(file, width_key), h = has(file, height_key);
  if (!w && !h) return {};
  if (w != h) file.fail(std::string("gives '") + (w ? width_key : height_key) + "' without '" + (w ? height_key : width_key) + "'");
  return {file.whole_number(file.root()[width_key], width_key, 1, 65536),
          file.whole_number(file.root()[height_key], height_key, 1, 65536)};
}

std::vector<std::string> read_texts(const YamlFile& file, const char* key) {
  std::vector<std::string> out;
  if (!has(file, key)) return out;
  const YAML::Node list = file.root()[key];
  if (!is_list(list)) file.fail(list, std::string("key '") + key + "' must be a list of names");
  for (size_t i = 0; i < list.size(); ++i) out.push_back(file.text(list[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

// T = 0 puts both cameras in one place: no baseline, no depth (OpenCV only says "nt > 0.0").
void refuse_zero_baseline(const StereoCalibration& c, const std::string& named) {
  if (cv::norm(c.T) == 0)
    VP_THROW(named << ": key 'T' (translation left -> right) is zero; a stereo pair needs cameras apart "
                      "(a non-zero baseline)");
}

// --- ROS camera_info ------------------------------------------------------------------------

struct CameraInfo {
  LensModel lens = LensModel::kPinhole;
  cv::Size size;
  cv::Mat K, D, R, P;
  std::string name;
};

CameraInfo read_camera_info(const YamlFile& file) {
  CameraInfo info;
  info.size = read_image_size(file, "image_width", "image_height");
  if (info.size.empty()) file.fail("has no 'image_width' and 'image_height'");
  if (has(file, "camera_name")) info.name = file.text(file.root()["camera_name"], "camera_name");
  info.K = read_matrix(file, {"camera_matrix"}, 3, 3, 3, true, "camera matrix");
  const std::string model = has(file, "distortion_model") ? file.text(file.root()["distortion_model"], "distortion_model") : "plumb_bob";
  if (model != "plumb_bob" && model != "rational_polynomial" && model != "equidistant")
    file.fail(file.root()["distortion_model"], "'distortion_model' is '" + model +
                                                   "'; read are plumb_bob (k1 k2 p1 p2 k3), rational_polynomial (8 values) "
                                                   "and equidistant (fisheye, k1 k2 k3 k4)");
  if (model == "equidistant") info.lens = LensModel::kFisheye;
  const int d_max = info.lens == LensModel::kFisheye ? 4 : 14;
  info.D = read_matrix(file, {"distortion_coefficients"}, 1, 4, d_max, true, "distortion");
  info.R = read_matrix(file, {"rectification_matrix"}, 3, 3, 3, true, "rectification rotation");
  info.P = read_matrix(file, {"projection_matrix"}, 3, 4, 4, true, "rectified projection");
  if (!(info.P.at<double>(0, 0) > 0) || !(info.P.at<double>(1, 1) > 0))
    file.fail(file.root()["projection_matrix"], "'projection_matrix' needs positive focal lengths");
  return info;
}

// The right camera's camera_info beside `left`: the last "left" in its name becomes "right"
// (ROS camera_calibration saves left.yaml and right.yaml).
fs::path right_camera_info_beside(const fs::path& left, const YamlFile& file) {
  std::string name = left.filename().string();
  const size_t at = name.rfind("left");
  if (at == std::string::npos)
    file.fail("is a ROS camera_info file of one camera; name the right camera's file in 'extrinsics', or call "
              "the files ...left... and ...right...");
  name.replace(at, 4, "right");
  return left.parent_path() / name;
}

// p_rect_left = R1 p_left, p_rect_right = R2 p_right, and the rectified right camera sits at
// -t in the rectified left frame, P2 = K' [I | t] (ROS: Tx = P2[0][3] = -fx' B), so
// p_right = R2^T (R1 p_left + t): R = R2^T R1, T = R2^T t.
StereoCalibration stereo_from_camera_infos(const YamlFile& left_file, const YamlFile& right_file) {
  const CameraInfo left = read_camera_info(left_file), right = read_camera_info(right_file);
  if (left.size != right.size)
    VP_THROW(left_file.named() << " and " << right_file.named() << " give different image sizes: " << left.size.width
                               << "x" << left.size.height << " and " << right.size.width << "x" << right.size.height);
  if (left.lens != right.lens)
    VP_THROW(left_file.named() << " and " << right_file.named() << " give different distortion models ("
                               << lens_model_name(left.lens) << ", " << lens_model_name(right.lens) << ")");
  StereoCalibration c;
  c.lens = left.lens;
  c.K1 = left.K;
  c.D1 = left.D;
  c.K2 = right.K;
  c.D2 = right.D;
  c.R1 = left.R;
  c.R2 = right.R;
  c.P1 = left.P;
  c.P2 = right.P;
  c.image_size = left.size;
  const cv::Matx33d R1(left.R), R2(right.R);
  const cv::Mat& P = right.P;  // K' [I | t]: P[0][3] = fx' tx + cx' tz, P[1][3] = fy' ty + cy' tz
  const double tz = P.at<double>(2, 3);
  const cv::Vec3d t((P.at<double>(0, 3) - P.at<double>(0, 2) * tz) / P.at<double>(0, 0),
                    (P.at<double>(1, 3) - P.at<double>(1, 2) * tz) / P.at<double>(1, 1), tz);
  c.R = cv::Mat(cv::Matx33d(R2.t() * R1), true);
  c.T = cv::Mat(cv::Vec3d(R2.t() * t), true);
  c.source = left_file.path().string() + " + " + right_file.path().string();
  if (cv::norm(c.T) == 0)
    VP_THROW(right_file.named() << ": 'projection_matrix' has no baseline (P[0][3] = P[1][3] = 0); that is a left "
                                   "camera's file, or the pair was not calibrated as a pair");
  return c;
}

// --- Kalibr camchain ------------------------------------------------------------------------

// camchain.yaml: cam0 and cam1 with camera_model pinhole, intrinsics [fu fv pu pv],
// distortion_model radtan, distortion_coeffs [k1 k2 r1 r2], resolution [w h]; cam1.T_cn_cnm1 is the
// 4x4 transform cam0 -> cam1, OpenCV's p_right = R p_left + T.
struct KalibrCamera {
  LensModel lens = LensModel::kPinhole;
  cv::Mat K, D;
  cv::Size size;
};

KalibrCamera read_kalibr_camera(const YamlFile& file, const YAML::Node& cam, const std::string& name) {
  if (!is_map(cam)) file.fail(cam, "'" + name + "' must be a mapping (a camera)");
  const std::string model = file.text(cam["camera_model"], name + ".camera_model");
  if (model != "pinhole")
    file.fail(cam["camera_model"], "'" + name + ".camera_model' is '" + model + "'; only pinhole cameras are read");
  const std::string distortion = file.text(cam["distortion_model"], name + ".distortion_model");
  if (distortion != "radtan" && distortion != "radial-tangential" && distortion != "equidistant")
    file.fail(cam["distortion_model"], "'" + name + ".distortion_model' is '" + distortion +
                                           "'; read are radtan (k1 k2 p1 p2) and equidistant (fisheye, k1 k2 k3 k4)");
  KalibrCamera out;
  if (distortion == "equidistant") out.lens = LensModel::kFisheye;
  const std::vector<double> k = file.numbers(cam["intrinsics"], name + ".intrinsics", 4);
  if (!(k[0] > 0) || !(k[1] > 0)) file.fail(cam["intrinsics"], "'" + name + ".intrinsics' [fu, fv, pu, pv] needs positive focal lengths");
  out.K = (cv::Mat_<double>(3, 3) << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const std::vector<double> d = file.numbers(cam["distortion_coeffs"], name + ".distortion_coeffs", 4);
  out.D = (cv::Mat_<double>(1, 4) << d[0], d[1], d[2], d[3]);
  const YAML::Node resolution = cam["resolution"];
  if (!is_list(resolution) || resolution.size() != 2)
    file.fail(cam, "'" + name + ".resolution' must be [width, height]");
  out.size = {file.whole_number(resolution[0], name + ".resolution[0]", 1, 65536),
              file.whole_number(resolution[1], name + ".resolution[1]", 1, 65536)};
  return out;
}

StereoCalibration stereo_from_kalibr(const YamlFile& file) {
  const KalibrCamera left = read_kalibr_camera(file, file.root()["cam0"], "cam0");
  const KalibrCamera right = read_kalibr_camera(file, file.root()["cam1"], "cam1");
  if (left.size != right.size) file.fail("cam0 and cam1 give different resolutions");
  if (left.lens != right.lens) file.fail("cam0 and cam1 give different distortion models");
  const YAML::Node transform = file.root()["cam1"]["T_cn_cnm1"];
  if (!transform.IsDefined()) file.fail(file.root()["cam1"], "'cam1' has no 'T_cn_cnm1' (the transform cam0 -> cam1)");
  const cv::Mat m = file.matrix(transform, "cam1.T_cn_cnm1", "transform cam0 -> cam1", 16);
  if (m.rows != 4 || m.cols != 4) file.fail(transform, "'cam1.T_cn_cnm1' must be 4x4");
  const cv::Matx33d R(m(cv::Rect(0, 0, 3, 3)).clone());
  const double orthonormality = cv::norm(R.t() * R - cv::Matx33d::eye(), cv::NORM_INF);
  if (m.at<double>(3, 0) != 0 || m.at<double>(3, 1) != 0 || m.at<double>(3, 2) != 0 || m.at<double>(3, 3) != 1 ||
      orthonormality > 1e-4 || cv::determinant(R) < 0)
    file.fail(transform, "'cam1.T_cn_cnm1' is not a rigid transform (|R^T R - I| = " + std::to_string(orthonormality) + ")");
  StereoCalibration c;
  c.lens = left.lens;
  c.K1 = left.K;
  c.D1 = left.D;
  c.K2 = right.K;
  c.D2 = right.D;
  c.R = m(cv::Rect(0, 0, 3, 3)).clone();
  c.T = m(cv::Rect(3, 0, 1, 3)).clone();
  c.image_size = left.size;
  c.source = file.path().string();
  refuse_zero_baseline(c, file.named());
  return c;
}

// --- ours and OpenCV's ----------------------------------------------------------------------

StereoCalibration stereo_from_ours(const YamlFile& file, const fs::path& extrinsics) {
  StereoCalibration c;
  c.source = file.path().string();
  read_intrinsics(file, c);
  std::string extrinsics_named = file.named();
  if (has(file, "R") || has(file, "T")) {
    c.R = read_matrix(file, {"R"}, 3, 3, 3, true, "rotation left -> right");
    c.T = read_matrix(file, {"T"}, 3, 1, 1, true, "translation left -> right");
    read_optional_rectification(file, c);
  } else {
    // OpenCV's stereo_calib layout: the extrinsics live in a second file.
    const fs::path ext = extrinsics.empty() ? file.path().parent_path() / "extrinsics.yml" : extrinsics;
    std::error_code ec;
    if (!fs::is_regular_file(ext, ec))
      file.fail("has no 'R' and 'T' (rotation and translation left -> right), and the extrinsics file '" +
                ext.string() + "' does not exist");
    const YamlFile ext_file(ext, kKind);
    extrinsics_named = ext_file.named();
    c.source += " + " + ext.string();
    ext_file.guarded([&] {
      c.R = read_matrix(ext_file, {"R"}, 3, 3, 3, true, "rotation left -> right");
      c.T = read_matrix(ext_file, {"T"}, 3, 1, 1, true, "translation left -> right");
      read_optional_rectification(ext_file, c);
    });
  }
  refuse_zero_baseline(c, extrinsics_named);
  c.E = read_matrix(file, {"E"}, 3, 3, 3, false, "essential matrix");
  c.F = read_matrix(file, {"F"}, 3, 3, 3, false, "fundamental matrix");
  c.image_size = read_image_size(file, "image_width", "image_height");
  if (has(file, "rms_px")) c.rms_px = file.number(file.root()["rms_px"], "rms_px");
  c.per_view_rms_px = read_per_view_errors(file);
  if (has(file, "board_columns")) c.board_columns = file.whole_number(file.root()["board_columns"], "board_columns", 0, 1000);
  if (has(file, "board_rows")) c.board_rows = file.whole_number(file.root()["board_rows"], "board_rows", 0, 1000);
  if (has(file, "square_size_m")) c.square_size_m = file.number(file.root()["square_size_m"], "square_size_m");
  c.views = read_texts(file, "views");
  c.outlier_views = read_texts(file, "outlier_views");
  return c;
}

// A folder is a EuRoC recording's cameras, or a mistake worth naming.
bool names_euroc_folder(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_directory(file, ec)) return false;
  if (!is_euroc_folder(file))
    VP_THROW("calibration '" << file.string() << "' is a folder, not a calibration file; a EuRoC recording would hold "
                             << "mav0/cam0/sensor.yaml and mav0/cam1/sensor.yaml");
  return true;
}

enum class Layout { kOurs, kRosCameraInfo, kKalibr, kEurocSensor };

Layout layout_of(const YamlFile& file) {
  if (has(file, "cam0") && has(file, "cam1")) return Layout::kKalibr;
  if (has(file, "camera_matrix")) return Layout::kRosCameraInfo;
  if (has(file, "T_BS") && has(file, "intrinsics")) return Layout::kEurocSensor;
  return Layout::kOurs;
}

// A EuRoC camera's sensor.yaml stands for its recording (…/mav0/cam0/sensor.yaml).
StereoCalibration stereo_from_euroc_sensor(const YamlFile& file) {
  const fs::path mav0 = file.path().parent_path().parent_path();
  if (file.path().parent_path().filename() != "cam0" || !is_euroc_folder(mav0))
    file.fail("is a EuRoC sensor file, but not .../mav0/cam0/sensor.yaml of a recording with cam1; name the "
              "recording's folder instead");
  return load_euroc_stereo_calibration(mav0);
}

}  // namespace

std::string calibration_to_yaml(const StereoCalibration& c) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
  fs << "length_unit" << "m";
  fs << kCameraModel << lens_model_name(c.lens);
  write_matrix(fs, "K1", c.K1);
  write_matrix(fs, "D1", c.D1);
  write_matrix(fs, "K2", c.K2);
  write_matrix(fs, "D2", c.D2);
  write_matrix(fs, "R", c.R);
  write_matrix(fs, "T", c.T);
  write_matrix(fs, "E", c.E);
  write_matrix(fs, "F", c.F);
  write_matrix(fs, "R1", c.R1);
  write_matrix(fs, "R2", c.R2);
  write_matrix(fs, "P1", c.P1);
  write_matrix(fs, "P2", c.P2);
  write_matrix(fs, "Q", c.Q);
  if (c.rms_px >= 0) fs << "rms_px" << c.rms_px;
  write_matrix(fs, "per_view_rms_px", c.per_view_rms_px);
  if (!c.views.empty()) {
    fs << "views" << "[";
    for (const auto& v : c.views) fs << v;
    fs << "]";
  }
  if (!c.outlier_views.empty()) {
    fs << "outlier_views" << "[";
    for (const auto& v : c.outlier_views) fs << v;
    fs << "]";
  }
  if (c.board_columns > 0) fs << "board_columns" << c.board_columns << "board_rows" << c.board_rows;
  if (c.square_size_m > 0) fs << "square_size_m" << c.square_size_m;
  return fs.releaseAndGetString();
}

std::string camera_info_to_yaml(const StereoCalibration& c, CameraSide side, const std::string& camera_name) {
  const bool right = side == CameraSide::kRight;
  const cv::Mat& K = right ? c.K2 : c.K1;
  const cv::Mat& D = right ? c.D2 : c.D1;
  const cv::Mat& R = right ? c.R2 : c.R1;
  const cv::Mat& P = right ? c.P2 : c.P1;
  if (c.image_size.empty() || K.empty() || D.empty() || R.empty() || P.empty())
    VP_THROW("a ROS camera_info file needs the image size, the camera matrix, the distortion and the rectification "
             "(R1/R2, P1/P2); the calibration '" << c.source << "' lacks some");
  const bool fisheye = c.lens == LensModel::kFisheye;
  if (fisheye ? D.total() != 4 : (D.total() != 5 && D.total() != 8))
    VP_THROW("ROS camera_info has plumb_bob (5 distortion values), rational_polynomial (8) and equidistant (a "
             "fisheye's 4); the " << lens_model_name(c.lens) << " calibration has " << D.total());
  YAML::Emitter out;
  auto matrix = [&](const char* key, const cv::Mat& m) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << "rows" << YAML::Value << m.rows
        << YAML::Key << "cols" << YAML::Value << m.cols << YAML::Key << "data" << YAML::Value << YAML::Flow
        << YAML::BeginSeq;
    for (int r = 0; r < m.rows; ++r)
      for (int col = 0; col < m.cols; ++col) out << m.at<double>(r, col);
    out << YAML::EndSeq << YAML::EndMap;
  };
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << c.image_size.width;
  out << YAML::Key << "image_height" << YAML::Value << c.image_size.height;
  out << YAML::Key << "camera_name" << YAML::Value << camera_name;
  matrix("camera_matrix", K);
  out << YAML::Key << "distortion_model" << YAML::Value << (fisheye ? "equidistant" : D.total() == 5 ? "plumb_bob" : "rational_polynomial");
  matrix("distortion_coefficients", D.reshape(1, 1));
  matrix("rectification_matrix", R);
  matrix("projection_matrix", P);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

// Any layout, chosen by the keys the file holds; of ours, only the intrinsics when asked.
StereoCalibration load_calibration(const fs::path& path, const fs::path& second_file, bool intrinsics_only) {
  if (names_euroc_folder(path)) return load_euroc_stereo_calibration(path);
  const YamlFile file(path, kKind);
  return file.guarded([&] {
    switch (layout_of(file)) {
      case Layout::kKalibr: return stereo_from_kalibr(file);
      case Layout::kEurocSensor: return stereo_from_euroc_sensor(file);
      case Layout::kRosCameraInfo: {
        const YamlFile right(second_file.empty() ? right_camera_info_beside(path, file) : second_file, kKind);
        return right.guarded([&] { return stereo_from_camera_infos(file, right); });
      }
      case Layout::kOurs: break;
    }
    if (!intrinsics_only) return stereo_from_ours(file, second_file);
    StereoCalibration c;
    c.source = path.string();
    read_intrinsics(file, c);
    c.image_size = read_image_size(file, "image_width", "image_height");
    return c;
  });
}

}  // namespace

StereoCalibration load_intrinsics(const fs::path& path) { return load_calibration(path, {}, true); }

std::optional<LensModel> lens_model_from_name(const std::string& name) {
  if (name == "pinhole") return LensModel::kPinhole;
  if (name == "fisheye") return LensModel::kFisheye;
  return std::nullopt;
}

StereoCalibration load_stereo_calibration(const fs::path& path, const fs::path& extrinsics) {
  return load_calibration(path, extrinsics, false);
}

}  // namespace visionpipe::common
