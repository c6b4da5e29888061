// sim: one scene over time — poses of everything at frame k, every camera rendered, ground truth.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "renderer.hpp"
#include "scene.hpp"
#include "truth.hpp"

namespace visionpipe::sim {

struct SimFrame {
  std::vector<RenderedView> views;     // per camera
  std::vector<cv::Mat> disparities;    // per stereo pair: CV_32F, Disparity::kInvalid off-surface
  FrameTruth truth;
};

// World poses of one frame.
struct FramePoses {
  Pose body_to_world;
  std::vector<Pose> object_to_world;
  std::vector<Pose> optical_to_world;  // per camera
};

class Simulator {
 public:
  // `seed_override` >= 0 replaces the scene's seed.
  Simulator(Scene scene, RenderSettings settings, std::int64_t seed_override = -1);
  Simulator(const Simulator&) = delete;  // the renderer refers to scene_
  Simulator& operator=(const Simulator&) = delete;

  const Scene& scene() const { return scene_; }
  std::uint64_t seed() const { return seed_; }
  FramePoses poses(int frame) const;
  // Poses at a fractional frame position (time frame / fps), for IMU samples between frames.
  FramePoses poses_at(double frame) const;
  SimFrame render(int frame) const;
  // The IMU sample at frame position `frame` (time frame / fps): the IMU's roll/pitch/yaw, body rates
  // and specific force of its own pose (body pose, then the scene's imu.pose), plus the scene's
  // biases and noise; `sample` keys the noise draws (the frame for per-frame samples).
  ImuSample imu_at(double frame, std::uint64_t sample) const;
  // What a pressure sensor on the body reads at frame position `frame`: the air pressure, plus
  // density g depth below the water surface, plus the scene's water.pressure.noise_pa (Gaussian,
  // keyed by `sample`). The noiseless value is FrameTruth's pressure_pa.
  double pressure_reading_pa(double frame, std::uint64_t sample) const;
  const std::shared_ptr<const RigCalibration>& calibration() const { return calibration_; }

 private:
  Scene scene_;
  std::uint64_t seed_;
  Renderer renderer_;
  std::shared_ptr<const RigCalibration> calibration_;
};

}  // namespace visionpipe::sim
