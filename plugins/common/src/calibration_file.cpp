#include "visionpipe/common/calibration_file.hpp"

#include <fstream>
#include <string>
#include <system_error>

#include <opencv2/core/persistence.hpp>

#include <visionpipe/error.hpp>

#include "visionpipe/common/euroc_calibration.hpp"

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

void write_matrix(cv::FileStorage& fs, const char* key, const cv::Mat& m) {
  if (!m.empty()) fs << key << m;
}

// The matrix at `node` (present), as CV_64F with one channel and finite values, or an error naming
// `key`. OpenCV's own exceptions (a data list that is not numbers) become that error.
cv::Mat read_node_matrix(const cv::FileNode& node, const fs::path& file, const char* key, const char* what) {
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    VP_THROW("calibration file '" << file.string() << "': key '" << key << "' is not a matrix ("
                                  << e.err << ")");
  }
  if (m.empty() || m.channels() != 1)
    VP_THROW("calibration file '" << file.string() << "': key '" << key << "' is not a matrix");
  cv::Mat out;
  m.convertTo(out, CV_64F);
  // NaN or infinity in a calibration gives images of nothing and distances of nothing, silently.
  cv::Point bad;
  if (!cv::checkRange(out, true, &bad))
    VP_THROW("calibration file '" << file.string() << "': key '" << key << "' (" << what << ") holds "
                                  << out.at<double>(bad) << " at row " << bad.y << ", column " << bad.x
                                  << "; every value must be finite");
  return out;
}

// One matrix by any of its names; empty when absent. Checks shape when present.
cv::Mat read_matrix(const cv::FileStorage& fs, const fs::path& file, std::initializer_list<const char*> keys,
                    int rows, int cols_min, int cols_max, bool required, const char* what) {
  for (const char* key : keys) {
    const cv::FileNode node = fs[key];
    if (node.empty()) continue;
    // OpenCV allocates what the header claims before reading the data: a huge rows/cols (found by
    // fuzzing) would exhaust memory. Calibration matrices are at most 4x4 or 1x14 (either way up).
    constexpr int kMaxSide = 64;
    if (node.isMap()) {
      const bool ints = node["rows"].isInt() && node["cols"].isInt();
      const int claimed_rows = ints ? static_cast<int>(node["rows"]) : 0;
      const int claimed_cols = ints ? static_cast<int>(node["cols"]) : 0;
      if (!ints)
        VP_THROW("calibration file '" << file.string() << "': key '" << key << "' (" << what
                                      << ") has no whole-number rows and cols");
      if (claimed_rows < 1 || claimed_cols < 1 || claimed_rows > kMaxSide || claimed_cols > kMaxSide)
        VP_THROW("calibration file '" << file.string() << "': key '" << key << "' (" << what << ") claims "
                                      << claimed_rows << "x" << claimed_cols << " values");
    }
    cv::Mat m = read_node_matrix(node, file, key, what);
    // Distortion vectors come as 1xN or Nx1: normalise to a row.
    if (rows == 1 && m.cols == 1 && m.rows > 1) m = m.t();
    if (rows == 3 && cols_min == 1 && m.rows == 1 && m.cols == 3) m = m.t();  // T written as a row
    if (m.rows != rows || m.cols < cols_min || m.cols > cols_max) {
      std::string expected = std::to_string(rows) + "x" + std::to_string(cols_min);
      if (cols_max != cols_min) expected += ".." + std::to_string(cols_max);
      VP_THROW("calibration file '" << file.string() << "': key '" << key << "' (" << what << ") is "
                                    << m.rows << "x" << m.cols << ", expected " << expected);
    }
    return m;
  }
  if (required) {
    std::string names;
    for (const char* key : keys) names += std::string(names.empty() ? "'" : " or '") + key + "'";
    VP_THROW("calibration file '" << file.string() << "' has no " << names << " (" << what << ")");
  }
  return {};
}

// OpenCV 4.6's YAML reader never returns from a document marker with text on its line followed
// by a line starting with '-' ("---a: 1" then "--x" or "-D2", found by fuzzing). In a calibration
// file a line may start with '-' only as a "---" marker or a "- item": anything else is refused
// before OpenCV reads.
void refuse_what_opencv_cannot_parse(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] != '-') continue;
    const bool marker = line.rfind("---", 0) == 0 && line.find_first_not_of(" \t\r", 3) == std::string::npos;
    const bool item = line.size() == 1 || line[1] == ' ' || line[1] == '\t' || line[1] == '\r';
    if (!marker && !item)
      VP_THROW("calibration file '" << file.string() << "', line " << number
                                    << ": a line starting with '-' must be a '---' document marker or a '- ' list "
                                       "item (OpenCV's YAML reader does not return from some such files)");
  }
}

cv::FileStorage open_storage(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    VP_THROW("calibration file '" << file.string() << "' does not exist or is not a file");
  // OpenCV refuses an empty file with an internal message ("buf"); say what is wrong instead.
  if (fs::file_size(file, ec) == 0 && !ec) VP_THROW("calibration file '" << file.string() << "' is empty");
  refuse_what_opencv_cannot_parse(file);
  cv::FileStorage fs;
  try {
    fs.open(file.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    VP_THROW("calibration file '" << file.string() << "' cannot be parsed as OpenCV FileStorage (YAML/XML/JSON): "
                                  << e.err);
  } catch (const std::exception& e) {
    // OpenCV's parser lets some standard exceptions through (std::length_error on a cut-off
    // document, found by fuzzing): the same error, not an unexplained crash.
    VP_THROW("calibration file '" << file.string() << "' cannot be parsed as OpenCV FileStorage (YAML/XML/JSON): "
                                  << e.what());
  }
  if (!fs.isOpened())
    VP_THROW("calibration file '" << file.string() << "' cannot be opened as OpenCV FileStorage (YAML/XML/JSON)");
  // Every key is looked up in the top level, and OpenCV asserts that it is a map (a list or a bare
  // value at the top, found by fuzzing, made its exception escape).
  if (!fs.root().isMap())
    VP_THROW("calibration file '" << file.string() << "' holds no map of keys at its top level (K1, D1, R, T, ...)");
  return fs;
}

// per_view_rms_px: one row (left, right) per calibration view, so no fixed row count.
cv::Mat read_per_view_errors(const cv::FileStorage& fs, const fs::path& file) {
  constexpr const char* kKey = "per_view_rms_px";
  const cv::FileNode node = fs[kKey];
  if (node.empty()) return {};
  // As in read_matrix: OpenCV allocates what the header claims before it reads the data.
  constexpr int kMaxViews = 100000;
  if (node.isMap() && !(node["rows"].isInt() && node["cols"].isInt() && static_cast<int>(node["rows"]) >= 1 &&
                        static_cast<int>(node["rows"]) <= kMaxViews && static_cast<int>(node["cols"]) == 2))
    VP_THROW("calibration file '" << file.string() << "': key '" << kKey << "' must be an Nx2 matrix (left, right "
                                  << "reprojection error per view), N from 1 to " << kMaxViews);
  cv::Mat m = read_node_matrix(node, file, kKey, "reprojection error per view");
  if (m.cols != 2)
    VP_THROW("calibration file '" << file.string() << "': key '" << kKey << "' is " << m.rows << "x" << m.cols
                                  << ", expected Nx2 (left, right reprojection error per view)");
  return m;
}

void read_optional_rectification(const cv::FileStorage& fs, const fs::path& file, StereoCalibration& c) {
  c.R1 = read_matrix(fs, file, {"R1"}, 3, 3, 3, false, "left rectification rotation");
  c.R2 = read_matrix(fs, file, {"R2"}, 3, 3, 3, false, "right rectification rotation");
  c.P1 = read_matrix(fs, file, {"P1"}, 3, 4, 4, false, "left rectified projection");
  c.P2 = read_matrix(fs, file, {"P2"}, 3, 4, 4, false, "right rectified projection");
  c.Q = read_matrix(fs, file, {"Q"}, 4, 4, 4, false, "disparity-to-depth matrix");
}

}  // namespace

std::string calibration_to_yaml(const StereoCalibration& c) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
  fs << "length_unit" << "m";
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

namespace {

void read_intrinsics(const cv::FileStorage& fs, const fs::path& file, StereoCalibration& c) {
  c.K1 = read_matrix(fs, file, {"K1", "M1"}, 3, 3, 3, true, "left camera matrix");
  c.D1 = read_matrix(fs, file, {"D1"}, 1, 4, 14, true, "left distortion");
  c.K2 = read_matrix(fs, file, {"K2", "M2"}, 3, 3, 3, true, "right camera matrix");
  c.D2 = read_matrix(fs, file, {"D2"}, 1, 4, 14, true, "right distortion");
}

cv::Size read_image_size(const cv::FileStorage& fs, const fs::path& file) {
  int width = 0, height = 0;
  if (!fs["image_width"].empty()) fs["image_width"] >> width;
  if (!fs["image_height"].empty()) fs["image_height"] >> height;
  if ((width > 0) != (height > 0) || width < 0 || height < 0)
    VP_THROW("calibration file '" << file.string() << "': 'image_width' and 'image_height' must both be positive, got "
                                  << width << " and " << height);
  return {width, height};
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

}  // namespace

StereoCalibration load_intrinsics(const fs::path& file) {
  if (names_euroc_folder(file)) return load_euroc_stereo_calibration(file);
  StereoCalibration c;
  cv::FileStorage fs = open_storage(file);
  c.source = file.string();
  read_intrinsics(fs, file, c);
  c.image_size = read_image_size(fs, file);
  return c;
}

StereoCalibration load_stereo_calibration(const fs::path& file, const fs::path& extrinsics) {
  if (names_euroc_folder(file)) return load_euroc_stereo_calibration(file);
  StereoCalibration c;
  cv::FileStorage fs = open_storage(file);
  c.source = file.string();
  read_intrinsics(fs, file, c);

  const bool has_extrinsics_here = !fs["R"].empty() || !fs["T"].empty();
  fs::path extrinsics_file = file;  // the file R and T come from
  if (has_extrinsics_here) {
    c.R = read_matrix(fs, file, {"R"}, 3, 3, 3, true, "rotation left -> right");
    c.T = read_matrix(fs, file, {"T"}, 3, 1, 1, true, "translation left -> right");
    read_optional_rectification(fs, file, c);
  } else {
    // OpenCV's stereo_calib layout: the extrinsics live in a second file.
    const fs::path ext = extrinsics.empty() ? file.parent_path() / "extrinsics.yml" : extrinsics;
    std::error_code ec;
    if (!fs::is_regular_file(ext, ec))
      VP_THROW("calibration file '" << file.string() << "' has no 'R' and 'T' (rotation and translation left -> right), "
                                    << "and the extrinsics file '" << ext.string() << "' does not exist");
    cv::FileStorage efs = open_storage(ext);
    extrinsics_file = ext;
    c.source += " + " + ext.string();
    c.R = read_matrix(efs, ext, {"R"}, 3, 3, 3, true, "rotation left -> right");
    c.T = read_matrix(efs, ext, {"T"}, 3, 1, 1, true, "translation left -> right");
    read_optional_rectification(efs, ext, c);
  }
  // T = 0 puts both cameras in one place: no baseline, no depth (OpenCV only says "nt > 0.0").
  if (cv::norm(c.T) == 0)
    VP_THROW("calibration file '" << extrinsics_file.string() << "': key 'T' (translation left -> right) is "
                                  << "zero; a stereo pair needs cameras apart (a non-zero baseline)");
  c.E = read_matrix(fs, file, {"E"}, 3, 3, 3, false, "essential matrix");
  c.F = read_matrix(fs, file, {"F"}, 3, 3, 3, false, "fundamental matrix");

  c.image_size = read_image_size(fs, file);
  if (!fs["rms_px"].empty()) fs["rms_px"] >> c.rms_px;
  c.per_view_rms_px = read_per_view_errors(fs, file);
  if (!fs["board_columns"].empty()) fs["board_columns"] >> c.board_columns;
  if (!fs["board_rows"].empty()) fs["board_rows"] >> c.board_rows;
  if (!fs["square_size_m"].empty()) fs["square_size_m"] >> c.square_size_m;
  if (const cv::FileNode views = fs["views"]; views.isSeq())
    for (const auto& v : views) c.views.push_back(static_cast<std::string>(v));
  if (const cv::FileNode outliers = fs["outlier_views"]; outliers.isSeq())
    for (const auto& v : outliers) c.outlier_views.push_back(static_cast<std::string>(v));
  return c;
}

}  // namespace visionpipe::common
