#include "visionpipe/common/camera_intrinsics.hpp"

#include <system_error>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/error.hpp>

#include "yaml_file.hpp"

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

CameraIntrinsics from_rig(const YamlFile& file, const YAML::Node& cameras, const std::string& camera) {
  std::string names;
  for (const YAML::Node& c : cameras) {
    const std::string name = is_text(c["name"]) ? c["name"].Scalar() : std::string();
    names += (names.empty() ? "" : ", ") + name;
    if (name != camera) continue;
    const YAML::Node k = c["intrinsics"];
    if (!is_map(k)) file.fail(c, "camera '" + camera + "' has no 'intrinsics' {fx, fy, cx, cy, width, height}");
    const std::string kc = "intrinsics of camera '" + camera + "'";
    for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"})
      if (!k[key].IsDefined()) file.fail(k, kc + " need '" + key + "'");
    const double fx = file.number(k["fx"], "fx"), fy = file.number(k["fy"], "fy");
    if (!(fx > 0) || !(fy > 0)) file.fail(k, kc + ": fx and fy must be positive");
    CameraIntrinsics out;
    out.camera = camera;
    out.named_camera = true;
    out.source = file.path().string();
    out.K = (cv::Mat_<double>(3, 3) << fx, 0, file.number(k["cx"], "cx"), 0, fy, file.number(k["cy"], "cy"), 0, 0, 1);
    out.image_size = {file.whole_number(k["width"], "width", 1, 65536), file.whole_number(k["height"], "height", 1, 65536)};
    const std::string model = c["model"].IsDefined() ? file.text(c["model"], "model") : "pinhole";
    const std::optional<LensModel> lens = lens_model_from_name(model);
    if (!lens) file.fail(c["model"], "camera '" + camera + "': model '" + model + "' is neither pinhole nor fisheye");
    out.lens = *lens;
    if (out.lens == LensModel::kFisheye) {
      if (c["distortion"].IsDefined())
        file.fail(c["distortion"], "camera '" + camera + "' is a fisheye: its lens is 'fisheye: {k1, k2, k3, k4}'");
      out.D = cv::Mat::zeros(1, 4, CV_64F);
      if (const YAML::Node d = c["fisheye"]; d.IsDefined()) {
        if (!is_map(d)) file.fail(d, "'fisheye' of camera '" + camera + "' must be a map {k1, k2, k3, k4}");
        const char* keys[] = {"k1", "k2", "k3", "k4"};
        for (const auto& entry : d) {
          const std::string key = entry.first.Scalar();
          if (key != "k1" && key != "k2" && key != "k3" && key != "k4")
            file.fail(entry.first, "unknown fisheye key '" + key + "' (k1, k2, k3, k4)");
        }
        for (int i = 0; i < 4; ++i)
          if (d[keys[i]].IsDefined()) out.D.at<double>(0, i) = file.number(d[keys[i]], keys[i]);
      }
      return out;
    }
    if (c["fisheye"].IsDefined()) file.fail(c["fisheye"], "camera '" + camera + "': 'fisheye' needs model: fisheye");
    out.D = cv::Mat::zeros(1, 5, CV_64F);
    if (const YAML::Node d = c["distortion"]; d.IsDefined()) {
      if (!is_map(d)) file.fail(d, "'distortion' of camera '" + camera + "' must be a map {k1, k2, p1, p2, k3}");
      const char* keys[] = {"k1", "k2", "p1", "p2", "k3"};
      for (const auto& entry : d) {
        const std::string key = entry.first.Scalar();
        bool known = false;
        for (const char* k5 : keys) known |= key == k5;
        if (!known) file.fail(entry.first, "unknown distortion key '" + key + "' (k1, k2, p1, p2, k3)");
      }
      for (int i = 0; i < 5; ++i)
        if (d[keys[i]].IsDefined()) out.D.at<double>(0, i) = file.number(d[keys[i]], keys[i]);
    }
    return out;
  }
  file.fail(cameras, "has no camera '" + camera + "'; its cameras: " + names);
}

}  // namespace

CameraIntrinsics load_camera_intrinsics(const fs::path& file, const std::string& camera) {
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) {
    const YamlFile yaml(file, "camera file");
    const YAML::Node rig = yaml.root()["rig"];
    if (is_map(rig) && is_text(rig["file"])) {
      // A scene whose rig is a rig file (rig: {file: ...}), relative to the scene.
      const fs::path rig_file = rig["file"].Scalar();
      return load_camera_intrinsics(rig_file.is_absolute() ? rig_file : file.parent_path() / rig_file, camera);
    }
    if (is_map(rig)) {
      const YAML::Node cameras = rig["cameras"];
      if (!is_list(cameras)) yaml.fail(rig, "'rig' has no 'cameras' list");
      return yaml.guarded([&] { return from_rig(yaml, cameras, camera); });
    }
  }
  // Not a rig: a stereo calibration, whose cameras are left and right.
  if (camera != "left" && camera != "right")
    VP_THROW("'" << file.string() << "' is a stereo calibration (no 'rig.cameras'): its cameras are 'left' and "
                 << "'right', not '" << camera << "'");
  const StereoCalibration c = load_stereo_calibration(file);
  CameraIntrinsics out;
  out.camera = camera;
  out.source = c.source;
  out.K = camera == "left" ? c.K1 : c.K2;
  out.D = camera == "left" ? c.D1 : c.D2;
  out.lens = c.lens;
  out.image_size = c.image_size;
  return out;
}

}  // namespace visionpipe::common
