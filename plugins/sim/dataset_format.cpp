#include "dataset_format.hpp"

#include <nlohmann/json.hpp>

namespace visionpipe::sim {
namespace {

using nlohmann::json;

json point(const cv::Point3d& p) { return json::array({p.x, p.y, p.z}); }

json transform(const RigidTransform& t) {
  json rotation = json::array();
  for (int i = 0; i < 9; ++i) rotation.push_back(t.rotation.val[i]);
  return {{"rotation", rotation},
          {"translation", json::array({t.translation[0], t.translation[1], t.translation[2]})}};
}

}  // namespace

std::string calibration_json(const RigCalibration& rig, std::uint64_t frames) {
  json cameras = json::array();
  for (const auto& c : rig.cameras) {
    cameras.push_back({{"name", c.name}, {"index", c.index}, {"width", c.width}, {"height", c.height},
                       {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy},
                       {"model", c.fisheye ? "fisheye" : "pinhole"},
                       {"distortion", c.fisheye ? json::array({c.fisheye_k[0], c.fisheye_k[1], c.fisheye_k[2], c.fisheye_k[3]})
                                                : json::array({c.distortion[0], c.distortion[1], c.distortion[2],
                                                               c.distortion[3], c.distortion[4]})},
                       {"mount", c.mount}, {"mono", c.mono}});
  }
  json pairs = json::array();
  for (const auto& p : rig.pairs)
    pairs.push_back({{"index", p.index}, {"left", p.left}, {"right", p.right},
                     {"baseline_m", p.baseline}, {"focal_px", p.focal}});
  const json doc = {
      {"format", "visionpipe-sim-dataset"},
      {"version", 1},
      {"scene", {{"name", rig.scene_name}, {"file", rig.scene_file}, {"fps", rig.fps}}},
      {"frames", frames},
      {"conventions",
       {{"frames", "world and body: x forward, y left, z up; camera: OpenCV optical (x right, y down, z forward)"},
        {"pixels", "origin at the centre of the top-left pixel"},
        {"images", "images/<camera>/<frame:06>.png, 8-bit BGR or grey"},
        {"depth", "depth/<camera>/<frame:06>.pfm, float32 z-depth in metres, 0 = no surface"},
        {"disparity", "disparity/<left>_<right>/<frame:06>.pfm, float32 pixels of the left view, +inf = none; x_right = x_left - d"},
        {"truth", "truth/<frame:06>.json; transforms map from -> to: p_to = R p_from + t (R row-major)"}}},
      {"cameras", cameras},
      {"pairs", pairs}};
  return doc.dump(2) + "\n";
}

std::string truth_json(const FrameTruth& t) {
  json cameras = json::array();
  const size_t n_cameras = t.camera_to_world.size();
  for (size_t c = 0; c < n_cameras; ++c)
    cameras.push_back({{"name", t.camera_to_world[c].from_frame}, {"optical_to_world", transform(t.camera_to_world[c])}});
  json objects = json::array();
  for (const auto& o : t.objects) {
    json per_camera = json::object();
    for (size_t c = 0; c < o.position_camera.size() && c < n_cameras; ++c) {
      json entry = {{"position", point(o.position_camera[c])}, {"visible_pixels", o.visible_pixels[c]}};
      entry["center_px"] = o.center_px[c] ? json::array({o.center_px[c]->x, o.center_px[c]->y}) : json(nullptr);
      entry["box"] = o.box[c] ? json::array({o.box[c]->x, o.box[c]->y, o.box[c]->width, o.box[c]->height})
                              : json(nullptr);
      per_camera[t.camera_to_world[c].from_frame] = entry;
    }
    objects.push_back({{"id", o.id}, {"name", o.name}, {"shape", o.shape}, {"radius_m", o.radius},
                       {"pose_world", transform(o.pose)}, {"position_world", point(o.position_world)},
                       {"position_body", point(o.position_body)}, {"cameras", per_camera}});
  }
  const ImuSample& i = t.imu;
  const json doc = {
      {"frame", t.frame},
      {"time_s", t.time_s},
      {"body_to_world", transform(t.body_to_world)},
      {"cameras", cameras},
      {"imu",
       {{"roll", i.roll}, {"pitch", i.pitch}, {"yaw", i.yaw},
        {"angular_velocity", json::array({i.angular_velocity[0], i.angular_velocity[1], i.angular_velocity[2]})},
        {"linear_acceleration",
         json::array({i.linear_acceleration[0], i.linear_acceleration[1], i.linear_acceleration[2]})}}},
      {"pressure_pa", t.pressure_pa},
      {"water_depth_m", t.water_depth_m},
      {"underwater", t.underwater},
      {"objects", objects}};
  return doc.dump(2) + "\n";
}

}  // namespace visionpipe::sim
