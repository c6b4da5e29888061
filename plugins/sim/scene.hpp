// sim: the scene description, as read from a scene YAML file (format: scene_stage.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "camera_model.hpp"
#include "geometry.hpp"

namespace visionpipe::sim {

// Linear colour, each channel in [0, 1] (the file writes 0..255, RGB order).
struct Rgb {
  float r = 0, g = 0, b = 0;
};

// What an entity's pose is relative to.
struct Mount {
  enum class Kind { kWorld, kBody, kObject };
  Kind kind = Kind::kWorld;
  int object = -1;  // kObject: index of an object declared earlier in the file
};

// A pose over time, relative to the entity's mount.
struct Trajectory {
  enum class Kind { kStatic, kWaypoints, kCircle, kRandom, kSequence };
  enum class Facing { kFixed, kCenter, kOutward, kTangent };

  struct Waypoint {
    double time_s = 0;  // when timed; otherwise the waypoint's frame index
    Vec3 position;
    Vec3 rpy;           // radians
  };
  struct Segment {
    int frames = 0;
    std::shared_ptr<const Trajectory> trajectory;
  };

  Kind kind = Kind::kStatic;
  Pose pose;  // kStatic; the base orientation of kCircle/kRandom (its rotation)

  std::vector<Waypoint> waypoints;  // kWaypoints
  bool timed = false;               // waypoints carry times (else one waypoint per frame)

  Vec3 center;                      // kCircle: centre; the circle lies in the mount's x-y plane
  double radius = 0;
  double angular_rate = 0;          // rad/s (positive: counter-clockwise seen from +z)
  double start_angle = 0;           // rad
  Facing facing = Facing::kFixed;

  Vec3 region_min, region_max;      // kRandom: uniform in this box
  std::uint64_t salt = 0;           // kRandom: mixed with the scene seed
  int hold_frames = 1;              // kRandom: a new position every hold_frames frames
  double yaw_min = 0, yaw_max = 0;  // kRandom: uniform yaw range (rad); equal = fixed

  std::vector<Segment> segments;    // kSequence: one after the other, each with local time/frames

  // Added to the position of any trajectory, in the mount's frame (sim.scene's offset_m).
  Vec3 offset;

  // Sinusoidal roll/pitch/yaw wobble added on top of any trajectory (amplitudes in rad).
  Vec3 wobble_amplitude;
  double wobble_period_s = 0;       // 0 = no wobble
};

struct Mark {
  Vec3 direction;  // unit, object frame: the mark covers surface points within the cone
  double cos_half_angle = 1;
  Rgb color;
};

struct Material {
  enum class Texture { kSolid, kChecker, kNoise, kCheckerNoise };
  Texture texture = Texture::kSolid;
  Rgb color{0.7f, 0.7f, 0.7f};
  Rgb color2{0.15f, 0.15f, 0.15f};
  double checker_size = 0.1;   // m, kChecker / kCheckerNoise
  double noise_scale = 0.02;   // m, feature size of the finest... coarsest octave
  int octaves = 3;
  float noise_amount = 0.5f;   // kCheckerNoise: how much the noise modulates the checker
  bool lit = true;             // false: flat colour (for tests and emissive markers)
  std::vector<Mark> marks;
  std::uint32_t seed = 0;      // per object, so identical objects are textured differently
};

struct Object {
  enum class Shape { kPlane, kBox, kSphere, kCylinder };
  std::string name;
  Shape shape = Shape::kSphere;
  double radius = 0;             // sphere, cylinder
  Vec3 half_size;                // box
  double half_height = 0;        // cylinder (axis = object z)
  double half_extent_x = 0;      // plane: 0 = infinite; else a rectangle of 2*half_extent
  double half_extent_y = 0;
  bool target = true;            // reported in the ground truth (planes default to false)
  Material material;
  Mount mount;
  Trajectory trajectory;
  int line = 0;                  // 1-based line in the scene file, for messages
};

struct CameraDesc {
  std::string name;
  CameraModel model;
  Mount mount;            // body by default
  Trajectory trajectory;  // pose of the camera's view frame in the mount (usually static)
  bool mono = false;      // one grey channel instead of BGR
  float gain = 1.0f;      // brightness difference between cameras: value * gain + bias
  float bias = 0.0f;      // grey levels (0..255 scale)
  int line = 0;
};

struct StereoPair {
  int left = -1, right = -1;
  double baseline = 0;  // m, right camera centre at (+baseline, 0, 0) in the left optical frame
  bool fisheye = false;  // both cameras equidistant fisheyes: no disparity truth (it needs rectifying first)
};

struct Photometric {
  double noise_sigma = 0;   // grey levels, Gaussian, independent per pixel and channel
  double blur_sigma = 0;    // pixels, Gaussian blur before the noise
  bool underwater = false;
  Rgb attenuation{0.40f, 0.10f, 0.07f};  // 1/m per channel (r, g, b): I = J e^{-a d} + B (1 - e^{-a d})
  Rgb water_color{0.05f, 0.30f, 0.38f};  // B, the veiling light
  bool through_glass = false;  // a flat port in front of every camera, refraction-free
  float glass_transmittance = 0.92f;
  Rgb glass_tint{0.96f, 1.0f, 0.97f};
  float glass_reflection = 0.03f;        // uniform veiling reflection, fraction of glass_reflection_color
  Rgb glass_reflection_color{1, 1, 1};
};

struct Light {
  Vec3 direction{-0.3, 0.2, 0.93};  // world frame, towards the light (normalised on load)
  float ambient = 0.35f;
  float diffuse = 0.65f;
};

struct Water {
  bool present = false;
  double surface_z = 0;          // world z of the water surface (m)
  double density = 1000;         // kg/m^3
  double air_pressure = 101325;  // Pa
  // Where photometric.underwater applies: every camera (false, the former behaviour) or only the
  // cameras whose centre is below the surface (true: a robot that dives and comes back).
  bool look_below_surface_only = false;
  // A submerged camera looks through a thin flat port at its centre: its rays bend, sin(water
  // angle) = sin(air angle) / refractive_index (Snell), so the image is no pinhole image.
  bool flat_port_refraction = false;
  double refractive_index = 1.333;
  double pressure_rate_hz = 0;   // > 0: the `pressure` port, readings of the body's pressure at this rate
  double pressure_noise_pa = 0;  // Gaussian noise of those readings
};

struct ImuNoise {
  double angle = 0;  // rad, on roll, pitch, yaw
  double gyro = 0;   // rad/s
  double accel = 0;  // m/s^2
};

// The scene's IMU: where it rides on the body, how often it samples, what it adds to the truth.
struct ImuDesc {
  double rate_hz = 0;   // 0: one sample per camera frame, at the frame's time
  Pose pose;            // IMU frame in the body frame (default: the body frame itself)
  bool posed = false;   // a pose was given: samples are in frame "imu", else "body"
  Vec3 gyro_bias;       // rad/s, added to every rate
  Vec3 accel_bias;      // m/s^2, added to every specific force
};

struct Scene {
  std::filesystem::path file;
  std::string name;
  std::string description;
  double fps = 10;
  int frames = 1;
  std::uint64_t seed = 1;
  Rgb background{0.5f, 0.6f, 0.7f};
  Light light;
  Photometric photometric;
  Water water;
  ImuNoise imu_noise;
  ImuDesc imu;
  Trajectory rig_trajectory;  // body in world
  // sim.scene's body_object: the object (world-mounted) the rig rides on; its trajectory is the
  // body's, drawn with its own seed. -1: the rig's own trajectory.
  int body_object = -1;
  // sim.scene's frame_prefix: put before every frame name the scene gives (cameras, body, imu),
  // so that several robots' scenes share one frame tree. Object names and "world" keep theirs.
  std::string frame_prefix;
  std::filesystem::path rig_file;  // the rig file the scene names; empty when the rig is inline
  std::vector<CameraDesc> cameras;
  std::vector<StereoPair> pairs;
  std::vector<Object> objects;

  int find_camera(const std::string& name) const;
  int find_object(const std::string& name) const;
};

inline constexpr int kMaxMarks = 15;

// Parse a scene file. Errors: visionpipe::Error "<file>:<line>:<col>: <what>".
Scene load_scene(const std::filesystem::path& file);
// Same from text; `file` only names the source in messages and resolves nothing.
Scene parse_scene(const std::string& yaml, const std::filesystem::path& file);

// The pose of a trajectory at (possibly fractional) frame position `frame`, time frame / fps.
// Fractional positions serve finite differences (IMU rates); random trajectories use floor(frame).
Pose evaluate(const Trajectory& trajectory, double frame, double fps, std::uint64_t seed);

}  // namespace visionpipe::sim
