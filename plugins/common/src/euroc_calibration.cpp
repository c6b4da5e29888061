#include "visionpipe/common/euroc_calibration.hpp"

#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include <visionpipe/error.hpp>

#include "yaml_file.hpp"

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

fs::path mav0_of(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder / "mav0", ec) ? folder / "mav0" : folder;
}

struct EurocCamera {
  cv::Matx33d R_B_S;  // sensor -> body
  cv::Vec3d t_B_S;
  cv::Mat K, D;
  cv::Size resolution;
};

EurocCamera read_camera_of(const YamlFile& file) {
  const YAML::Node& root = file.root();
  const std::string model = is_text(root["camera_model"]) ? root["camera_model"].Scalar() : std::string();
  if (model != "pinhole")
    file.fail(root["camera_model"], "'camera_model' is '" + model + "'; only pinhole cameras are read");
  const std::string distortion = is_text(root["distortion_model"]) ? root["distortion_model"].Scalar() : std::string();
  if (distortion != "radial-tangential" && distortion != "radtan")
    file.fail(root["distortion_model"],
              "'distortion_model' is '" + distortion + "'; only radial-tangential (k1 k2 p1 p2) is read");

  EurocCamera camera;
  const YAML::Node pose = root["T_BS"];
  if (!is_map(pose)) file.fail("has no 'T_BS' {rows, cols, data}");
  if (!is_text(pose["rows"]) || !is_text(pose["cols"]) || pose["rows"].Scalar() != "4" || pose["cols"].Scalar() != "4")
    file.fail(pose, "'T_BS' must have rows: 4 and cols: 4");
  const std::vector<double> m = file.numbers(pose["data"], "T_BS.data", 16);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) camera.R_B_S(r, c) = m[static_cast<size_t>(4 * r + c)];
    camera.t_B_S[r] = m[static_cast<size_t>(4 * r + 3)];
  }
  // A sensor pose is a rigid transform: a rotation (orthonormal, det +1) and a last row 0 0 0 1.
  const double orthonormality = cv::norm(camera.R_B_S.t() * camera.R_B_S - cv::Matx33d::eye(), cv::NORM_INF);
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1 || orthonormality > 1e-4 ||
      cv::determinant(camera.R_B_S) < 0)
    file.fail(pose, "'T_BS' is not a rigid transform (a rotation, translation, and a last row 0 0 0 1; |R^T R - I| = " +
                        std::to_string(orthonormality) + ")");

  const std::vector<double> resolution = file.numbers(root["resolution"], "resolution", 2);
  if (resolution[0] < 1 || resolution[1] < 1 || resolution[0] > 65536 || resolution[1] > 65536 ||
      resolution[0] != std::floor(resolution[0]) || resolution[1] != std::floor(resolution[1]))
    file.fail(root["resolution"], "'resolution' must be two whole numbers of pixels");
  camera.resolution = {static_cast<int>(resolution[0]), static_cast<int>(resolution[1])};

  const std::vector<double> k = file.numbers(root["intrinsics"], "intrinsics", 4);
  if (!(k[0] > 0) || !(k[1] > 0))
    file.fail(root["intrinsics"], "'intrinsics' [fu, fv, cu, cv] needs positive focal lengths");
  camera.K = (cv::Mat_<double>(3, 3) << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
  const std::vector<double> d = file.numbers(root["distortion_coefficients"], "distortion_coefficients", 4);
  camera.D = (cv::Mat_<double>(1, 4) << d[0], d[1], d[2], d[3]);
  return camera;
}

EurocCamera read_camera(const fs::path& path) {
  const YamlFile file(path, "EuRoC sensor file");
  return file.guarded([&] { return read_camera_of(file); });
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
