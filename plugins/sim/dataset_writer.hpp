// sim.dataset_writer — writes what sim.scene produces to disk as a dataset any tool can read.
//
// Purpose: freeze a scenario (images + exact ground truth) into files for other tools or for
// comparing methods outside visionpipe.
// Ports (inputs):
//   truth                  sim.truth  required: names the cameras and pairs, gives the frame number
//   image[]                image      optional, written as PNG
//   depth[]                image      optional, CV_32FC1 written as PFM
//   disparity[]            disparity  optional, written as PFM
// Array inputs: connection k is camera k (pair k for disparity) of the rig in `truth`, which names
// the files: `image: [scene.image.0, scene.image.1]`.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe sim.dataset_writer`.
//
// Layout (<f> = the scene's frame number, 6 digits):
//   <directory>/dataset.json                     calibration, conventions, frame count (written at close)
//   <directory>/images/<camera>/<f>.png          8-bit BGR or grey
//   <directory>/depth/<camera>/<f>.pfm           float32 z-depth in metres, 0 = no surface
//   <directory>/disparity/<left>_<right>/<f>.pfm float32 pixels, +inf = no surface, x_right = x_left - d
//   <directory>/truth/<f>.json                   poses, target positions/boxes, IMU, pressure
// JSON fields: dataset_format.hpp; PFM: visionpipe/common/pfm.hpp. Every file is written to a
// temporary name and renamed, so an interrupted run leaves only complete files.
//
//   - id: save
//     stage: sim.dataset_writer
//     params: {directory: static_target}
//     inputs: {truth: scene.truth, image: [scene.image.0, scene.image.1],
//              disparity: [scene.disparity.0]}
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "scene.hpp"
#include "truth.hpp"

namespace visionpipe::sim {

class DatasetWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "sim.dataset_writer";
  static constexpr std::string_view kSummary = "writes sim.scene frames and ground truth as PNG/PFM/JSON files";

  static constexpr InputPort<FrameTruth> kTruth{"truth", "ground truth of the frame (from sim.scene)"};
  static constexpr InputPort<Image> kImage{.name = "image", .doc = "image of camera k", .required = false, .array = true};
  static constexpr InputPort<Image> kDepth{.name = "depth", .doc = "depth of camera k", .required = false, .array = true};
  static constexpr InputPort<Disparity> kDisparity{
      .name = "disparity", .doc = "disparity of stereo pair k", .required = false, .array = true};

  struct Params {
    std::string directory = "dataset";
    int png_compression = 3;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit DatasetWriter(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::filesystem::path folder_;
  std::shared_ptr<const RigCalibration> rig_;
  std::uint64_t frames_ = 0;
  std::uint64_t files_ = 0;
  double bytes_ = 0;
};

}  // namespace visionpipe::sim
