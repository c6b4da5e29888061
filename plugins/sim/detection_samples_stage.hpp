// sim.detection_samples — synthetic training and test data for robot detectors: robot-like targets
// (the paper's 350 mm spherical shell with coloured markings) and negatives (stones, corals, fish,
// plain background) in clear, stained or hazy water.
//
// Purpose: labelled crops (kind: crops, one sample per frame, default 64x64 as the HOG+CN detector's
// window) or full frames with 0..N robots among distractors and their boxes (kind: frames), for
// training and testing hogcn.detect_svm, detect.hsv, detect.dnn with eval.detection. A source: no
// inputs; ends after `count` frames. Frame k depends only on (seed, k): `seed: 1` and `seed: 2` give
// disjoint, reproducible sets, the same bytes on any thread count.
//
// Ports (outputs):
//   image  image       CV_8UC3 BGR; camera = "detection_sim"
//   truth  detections  crops: one box (0, 0, size, size), label 0, label_name "robot", score 1, when the
//                      crop shows a robot, none otherwise; frames: one box per robot, the bounding box of
//                      the pixels whose centre shows it (cv::Rect convention: pixel u spans [u, u+1)).
//                      Distractors are never in the truth.
//
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe sim.detection_samples`.
//
//   - id: samples
//     stage: sim.detection_samples
//     params: {kind: crops, count: 1000, seed: 1, positive_fraction: 0.5}
//
// What is drawn (all distributions in detection_samples.cpp, where they are drawn):
//   robot     white-grey shell (grey U(0.78, 0.95)), red/green/blue/yellow caps (front, left, right,
//             top; half-angle U(16, 26) deg), dark seams, glossy; any yaw, pitch +-60, roll +-20 deg.
//   stone     round grey p = 0.4 (nearly circular, grey U(0.5, 0.85): the shell's shape twin),
//             irregular grey p = 0.35, brown/ochre p = 0.25; matte domes with bumps and mottling.
//   coral     branching p = 0.55 (capsule trees) or massive brain-like domes with grooves; 8 colour
//             families incl. orange, red, yellow, pink, purple (overlapping the caps' colours).
//   fish      fusiform body, forked tail, dorsal fin, eye; silver, orange/gold, striped, dark.
//   water     I = J exp(-a d) + B (1 - exp(-a d)); clear a = (0.35, 0.07, 0.05)/m blue veil, stained
//             a = (0.9, 0.55, 1.3)/m olive veil, hazy a = (0.8, 0.7, 0.72)/m bright veil + blur +
//             marine snow; a x U(0.75, 1.3); noise sigma 1.5-3 / 2-4 / 3-5 grey levels.
//   scene     veil brighter towards the surface; sand floor (p = 0.7 crops, 0.8 frames) seen in
//             perspective; light from above; exposure U(0.85, 1.15).
// Crops: object centred +-8 %, diameter 56-92 % of the crop (the same for robots and negatives, so
// scale is no cue), distance U(distance_m).
//
// Limitations: objects are flat layers at one distance each (no mutual shadows, no refraction); robots
// in frames never overlap each other or a distractor; the robot has no legs, thrusters or camera hull.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "detection_samples.hpp"

namespace visionpipe::sim {

class DetectionSamplesStage final : public Stage {
 public:
  static constexpr std::string_view kName = "sim.detection_samples";
  static constexpr std::string_view kSummary =
      "renders labelled crops or frames of robot-like targets and negatives in clear, stained or hazy water";

  static constexpr OutputPort<Image> kImage{"image", "BGR sample (crop or frame)"};
  static constexpr OutputPort<Detections> kTruth{"truth", "robot boxes: the whole crop for a positive crop, none for a negative"};
  static constexpr std::string_view kCamera = "detection_sim";
  static constexpr std::string_view kLabel = "robot";

  struct Params {
    std::string kind = "crops";
    int count = 1000;
    int seed = 1;
    int size = 64;
    int width = 640;
    int height = 480;
    double positive_fraction = 0.5;
    std::vector<std::string> water{"clear", "stained", "hazy"};
    std::vector<std::string> negatives{"stone", "coral", "fish", "background"};
    int max_targets = 3;
    int max_distractors = 6;
    std::vector<double> distance_m{0.4, 3.0};
    int samples = 2;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit DetectionSamplesStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The generator configuration the parameters describe (throws visionpipe::Error on bad names).
  static detection::GeneratorConfig config_of(const Params& params);

 private:
  Params params_;
  std::unique_ptr<detection::DetectionSampleGenerator> generator_;
  int next_frame_ = 0;
  int positives_ = 0, negatives_ = 0, targets_ = 0, distractors_ = 0;
  int per_water_[3] = {0, 0, 0};
};

}  // namespace visionpipe::sim
