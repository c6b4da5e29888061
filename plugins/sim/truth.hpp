// sim: the ground-truth packet of one simulated frame ("sim.truth").
//
// Everything the scene knows about a frame besides the pixels, in one packet, for sinks that want
// all of it (sim.dataset_writer) or for tests. The same facts also leave sim.scene on SDK-typed ports
// (points3d, detections, transform, imu, metrics) so that other plugins need not include this header.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/packet.hpp>
#include <visionpipe/types.hpp>

namespace visionpipe::sim {

// Static description of one camera (the same for every frame).
struct CameraCalibration {
  std::string name;
  int index = 0;       // port suffix: image<index>, depth<index>, ...
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool fisheye = false;  // the lens: false = pinhole with `distortion`, true = equidistant with `fisheye`
  std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3 (OpenCV order), pinhole
  std::array<double, 4> fisheye_k{0, 0, 0, 0};      // k1 k2 k3 k4 (cv::fisheye), fisheye
  std::string mount;   // "world", "body" or an object name
  bool mono = false;
};

struct PairCalibration {
  int index = 0;       // port suffix: disparity<index>
  std::string left, right;
  double baseline = 0;  // m
  double focal = 0;     // px (fx of both cameras)
};

struct RigCalibration {
  std::string scene_name;
  std::string scene_file;
  double fps = 0;
  std::vector<CameraCalibration> cameras;
  std::vector<PairCalibration> pairs;
};

// One target object in one frame.
struct ObjectTruth {
  int id = 0;              // index in the scene's object list
  std::string name;
  std::string shape;       // sphere, box, cylinder, plane
  double radius = 0;       // sphere/cylinder (m), else 0
  RigidTransform pose;     // object -> world
  cv::Point3d position_world;
  cv::Point3d position_body;
  std::vector<cv::Point3d> position_camera;        // per camera, its optical frame
  std::vector<std::optional<cv::Point2d>> center_px;  // projection of the object origin (with distortion)
  std::vector<std::optional<cv::Rect2d>> box;         // visible pixels' bounding box per camera
  std::vector<int> visible_pixels;                    // per camera
};

struct FrameTruth {
  std::uint64_t frame = 0;
  double time_s = 0;
  RigidTransform body_to_world;
  std::vector<RigidTransform> camera_to_world;  // per camera: optical frame -> world
  ImuSample imu;
  double pressure_pa = 0;
  double water_depth_m = 0;  // below the surface (m), 0 when above or without water
  bool underwater = false;
  std::vector<ObjectTruth> objects;             // targets only
  std::shared_ptr<const RigCalibration> rig;
};

}  // namespace visionpipe::sim

VISIONPIPE_PACKET_TYPE(visionpipe::sim::FrameTruth, "sim.truth",
                       "ground truth of one simulated frame: poses, positions, boxes, IMU, pressure");
