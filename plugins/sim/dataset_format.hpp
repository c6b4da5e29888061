// sim: the JSON documents of a dataset written by sim.dataset_writer (layout: dataset_writer.hpp).
//
// calibration (dataset.json):
//   {"format": "visionpipe-sim-dataset", "version": 1, "scene": {"name", "file", "fps"},
//    "frames": N, "conventions": {...strings...},
//    "cameras": [{"name", "index", "width", "height", "fx", "fy", "cx", "cy",
//                 "model": "pinhole" | "fisheye", "distortion": [k1, k2, p1, p2, k3] (pinhole,
//                 OpenCV's order) | [k1, k2, k3, k4] (fisheye, cv::fisheye's), "mount", "mono"}],
//    "pairs": [{"index", "left", "right", "baseline_m", "focal_px"}]}
// per-frame truth (truth/<frame>.json):
//   {"frame", "time_s", "body_to_world": T, "cameras": [{"name", "optical_to_world": T}],
//    "imu": {"roll", "pitch", "yaw" (rad), "angular_velocity" [rad/s], "linear_acceleration" [m/s^2]},
//    "pressure_pa", "water_depth_m", "underwater",
//    "objects": [{"id", "name", "shape", "radius_m", "pose_world": T, "position_world": [x, y, z],
//                 "position_body": [x, y, z],
//                 "cameras": {"<camera>": {"position": [x, y, z], "center_px": [u, v] | null,
//                                          "box": [x, y, width, height] | null, "visible_pixels"}}}]}
//   where T = {"rotation": [9 numbers, row-major], "translation": [x, y, z]}, p_to = R p_from + t.
#pragma once

#include <string>

#include "truth.hpp"

namespace visionpipe::sim {

std::string calibration_json(const RigCalibration& rig, std::uint64_t frames);
std::string truth_json(const FrameTruth& truth);

}  // namespace visionpipe::sim
