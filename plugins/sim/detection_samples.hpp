// sim: synthetic detection samples — robot-like targets and negatives in clear, stained or hazy
// water, as 64x64-style crops or full frames with boxes (the generator behind sim.detection_samples).
//
// A focused 2.5-D renderer, not the sim.scene ray caster: every object is a shaded layer at one
// distance (sphere shell, lumpy stone dome, branching or massive coral, fish), drawn front to back
// over a water column with an optional sea floor, then passed through the water model
//   I = J exp(-a d) + B(elevation) (1 - exp(-a d))      (per channel, d = distance in metres)
// plus forward-scatter blur, marine snow, Gaussian noise and 8-bit rounding. The distributions of
// every random choice are written next to the code that draws them (detection_samples.cpp) and
// summarised in the stage header (detection_samples_stage.hpp).
//
// Determinism: sample k depends only on (seed, k). Every random number is a counter-based hash
// (detmath.hpp), pixel maths uses IEEE basic operations and detmath's exp/sin/cos only, rows are
// rendered in parallel with no shared state, so the bytes do not depend on the thread count or on
// which samples were rendered before.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

namespace visionpipe::sim::detection {

enum class Water { kClear, kStained, kHazy };
enum class ObjectKind { kRobot, kStone, kCoral, kFish };
// What a negative crop shows; kBackground = water and floor only.
enum class NegativeKind { kStone, kCoral, kFish, kBackground };

std::string_view name_of(Water w);
std::string_view name_of(ObjectKind k);
std::string_view name_of(NegativeKind k);
// Parse names ("clear", "stone", ...); throw visionpipe::Error naming the bad value.
Water water_from_name(std::string_view name);
NegativeKind negative_from_name(std::string_view name);

// The water model of one condition, before the per-sample jitter.
struct WaterModel {
  float attenuation[3];  // r, g, b, 1/m
  float veil[3];         // r, g, b in [0, 1]: the backscattered veiling light B at the horizon
  float noise_sigma[2];  // grey levels, uniform range
  float blur_sigma[2];   // pixels, uniform range (forward scattering)
  int snow[2];           // marine-snow particles per 10^4 pixels, uniform range
};
const WaterModel& water_model(Water w);

struct GeneratorConfig {
  bool frames = false;        // false: one crop per sample; true: full frames
  int crop_size = 64;         // px, crops
  int width = 640, height = 480;  // px, frames
  double positive_fraction = 0.5;  // crops: fraction of robots, exact (rounded) in every block of 20
  std::vector<Water> waters{Water::kClear, Water::kStained, Water::kHazy};  // drawn uniformly
  std::vector<NegativeKind> negatives{NegativeKind::kStone, NegativeKind::kCoral, NegativeKind::kFish,
                                      NegativeKind::kBackground};  // drawn uniformly (frames: not background)
  int max_targets = 3;        // frames: robots per frame, uniform in 0..max_targets
  int max_distractors = 6;    // frames: distractors per frame, uniform in 0..max_distractors
  double min_distance_m = 0.4, max_distance_m = 3.0;  // object distance range
  int samples = 2;            // supersampling grid per axis
  std::uint64_t seed = 1;
};

struct SampleObject {
  ObjectKind kind = ObjectKind::kRobot;
  std::string variant;       // e.g. "round_grey", "branching", "striped"
  double distance_m = 0;
  cv::Point2d centre;        // px, continuous coordinates: pixel (u, v) spans [u, u+1) x [v, v+1)
  double radius_px = 0;      // apparent size: sphere radius, half height or half length
  bool visible = false;      // any pixel centre shows it
  cv::Rect box;              // pixels whose centre shows the object (empty when not visible)
};

struct RenderedSample {
  cv::Mat image;             // CV_8UC3 BGR
  cv::Mat object_index;      // CV_32SC1: index into `objects` of what each pixel centre shows, -1 = none
  std::vector<SampleObject> objects;
  Water water = Water::kClear;
  bool positive = false;     // crops: the crop shows a robot
  NegativeKind negative = NegativeKind::kBackground;  // crops, when !positive
  double mean_transmission = 1;  // crops: mean over channels of exp(-a d) of the centred object
};

class DetectionSampleGenerator {
 public:
  // Throws visionpipe::Error on an inconsistent configuration (empty lists, bad ranges).
  explicit DetectionSampleGenerator(GeneratorConfig config);
  const GeneratorConfig& config() const { return config_; }
  // Sample `index` (0, 1, 2, ...); independent of every other index.
  RenderedSample render(std::uint64_t index) const;

 private:
  GeneratorConfig config_;
};

}  // namespace visionpipe::sim::detection
