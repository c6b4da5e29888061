#include "visionpipe/common/euroc_calibration.hpp"

#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/core/persistence.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

fs::path mav0_of(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder / "mav0", ec) ? folder / "mav0" : folder;
}

// `count` numbers of a sequence key ([a, b, ...]), every one finite.
std::vector<double> read_numbers(const cv::FileNode& node, const fs::path& file, const std::string& key, size_t count) {
  if (node.empty()) VP_THROW("EuRoC sensor file '" << file.string() << "' has no '" << key << "'");
  if (!node.isSeq() || node.size() != count)
    VP_THROW("EuRoC sensor file '" << file.string() << "': '" << key << "' must be a list of " << count << " numbers");
  std::vector<double> values;
  for (const cv::FileNode& item : node) {
    if (!item.isReal() && !item.isInt())
      VP_THROW("EuRoC sensor file '" << file.string() << "': '" << key << "' holds a value that is not a number");
    const double v = static_cast<double>(item);
    if (!std::isfinite(v))
      VP_THROW("EuRoC sensor file '" << file.string() << "': '" << key << "' holds " << v << "; every value must be finite");
    values.push_back(v);
  }
  return values;
}

std::string text_of(const cv::FileNode& node) { return node.isString() ? static_cast<std::string>(node) : std::string(); }

struct EurocCamera {
  cv::Matx33d R_B_S;  // sensor -> body
  cv::Vec3d t_B_S;
  cv::Mat K, D;
  cv::Size resolution;
};

EurocCamera read_camera(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) VP_THROW("EuRoC sensor file '" << file.string() << "' does not exist");
  cv::FileStorage storage;
  try {
    storage.open(file.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    VP_THROW("EuRoC sensor file '" << file.string() << "' cannot be parsed: " << e.err);
  } catch (const std::exception& e) {
    VP_THROW("EuRoC sensor file '" << file.string() << "' cannot be parsed: " << e.what());
  }
  if (!storage.isOpened()) VP_THROW("EuRoC sensor file '" << file.string() << "' cannot be opened");

  const std::string model = text_of(storage["camera_model"]);
  if (model != "pinhole")
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'camera_model' is '" << model
                                   << "'; only pinhole cameras are read");
  const std::string distortion = text_of(storage["distortion_model"]);
  if (distortion != "radial-tangential" && distortion != "radtan")
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'distortion_model' is '" << distortion
                                   << "'; only radial-tangential (k1 k2 p1 p2) is read");

  EurocCamera camera;
  const cv::FileNode pose = storage["T_BS"];
  if (pose.empty() || !pose.isMap()) VP_THROW("EuRoC sensor file '" << file.string() << "' has no 'T_BS' {rows, cols, data}");
  if (!pose["rows"].isInt() || !pose["cols"].isInt() || static_cast<int>(pose["rows"]) != 4 ||
      static_cast<int>(pose["cols"]) != 4)
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'T_BS' must have rows: 4 and cols: 4");
  const std::vector<double> m = read_numbers(pose["data"], file, "T_BS.data", 16);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) camera.R_B_S(r, c) = m[static_cast<size_t>(4 * r + c)];
    camera.t_B_S[r] = m[static_cast<size_t>(4 * r + 3)];
  }
  // A sensor pose is a rigid transform: a rotation (orthonormal, det +1) and a last row 0 0 0 1.
  const double orthonormality = cv::norm(camera.R_B_S.t() * camera.R_B_S - cv::Matx33d::eye(), cv::NORM_INF);
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1 || orthonormality > 1e-4 ||
      cv::determinant(camera.R_B_S) < 0)
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'T_BS' is not a rigid transform (a rotation, "
                                   << "translation, and a last row 0 0 0 1; |R^T R - I| = " << orthonormality << ")");

  const std::vector<double> resolution = read_numbers(storage["resolution"], file, "resolution", 2);
  if (resolution[0] < 1 || resolution[1] < 1 || resolution[0] > 65536 || resolution[1] > 65536 ||
      resolution[0] != std::floor(resolution[0]) || resolution[1] != std::floor(resolution[1]))
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'resolution' must be two whole numbers of pixels");
  camera.resolution = {static_cast<int>(resolution[0]), static_cast<int>(resolution[1])};

  const std::vector<double> k = read_numbers(storage["intrinsics"], file, "intrinsics", 4);
  if (!(k[0] > 0) || !(k[1] > 0))
    VP_THROW("EuRoC sensor file '" << file.string() << "': 'intrinsics' [fu, fv, cu, cv] needs positive focal lengths");
  camera.K = (cv::Mat_<double>(3, 3) << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const std::vector<double> d = read_numbers(storage["distortion_coefficients"], file, "distortion_coefficients", 4);
  camera.D = (cv::Mat_<double>(1, 4) << d[0], d[1], d[2], d[3]);
  return camera;
}

}  // namespace

bool is_euroc_folder(const fs::path& folder) {
  std::error_code ec;
  return fs::is_regular_file(mav0_of(folder) / "cam0" / "sensor.yaml", ec);
}

StereoCalibration load_euroc_stereo_calibration(const fs::path& folder) {
  const fs::path mav0 = mav0_of(folder);
  const fs::path left_file = mav0 / "cam0" / "sensor.yaml", right_file = mav0 / "cam1" / "sensor.yaml";
  const EurocCamera left = read_camera(left_file);
  const EurocCamera right = read_camera(right_file);
  if (left.resolution != right.resolution)
    VP_THROW("EuRoC sensor files '" << left_file.string() << "' and '" << right_file.string()
                                    << "' give different resolutions: " << left.resolution.width << "x"
                                    << left.resolution.height << " and " << right.resolution.width << "x"
                                    << right.resolution.height);
  // T_c1_c0 = inv(T_B_c1) T_B_c0.
  const cv::Matx33d R = right.R_B_S.t() * left.R_B_S;
  const cv::Vec3d T = right.R_B_S.t() * (left.t_B_S - right.t_B_S);
  if (cv::norm(T) == 0)
    VP_THROW("EuRoC sensor files '" << left_file.string() << "' and '" << right_file.string()
                                    << "' put both cameras at one place; a stereo pair needs a baseline");
  StereoCalibration c;
  c.K1 = left.K;
  c.D1 = left.D;
  c.K2 = right.K;
  c.D2 = right.D;
  c.R = cv::Mat(R, true);
  c.T = cv::Mat(T, true);
  c.image_size = left.resolution;
  c.source = left_file.string() + " + " + right_file.string();
  return c;
}

}  // namespace visionpipe::common
