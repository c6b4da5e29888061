// sim.dataset_writer — writes what sim.scene produces to disk as a dataset any tool can read.
//
// Purpose: freeze a scenario (images + exact ground truth) into files for other tools or for
// comparing methods outside visionpipe.
// Ports (inputs):
//   truth                  sim.truth  required: names the cameras and pairs, gives the frame number
//   image0..image7         image      optional, written as PNG
//   depth0..depth7         image      optional, CV_32FC1 written as PFM
//   disparity0..disparity3 disparity  optional, written as PFM
// Connect port k to the scene's port k (same numbering): file names come from the rig in `truth`.
// Params:
//   folder           output_path  dataset folder, relative to the run's --output folder
//   png_compression  int          0 (fast, large) .. 9 (slow, small)
//
// Layout (<f> = the scene's frame number, 6 digits):
//   <folder>/dataset.json                     calibration, conventions, frame count (written at close)
//   <folder>/images/<camera>/<f>.png          8-bit BGR or grey
//   <folder>/depth/<camera>/<f>.pfm           float32 z-depth in metres, 0 = no surface
//   <folder>/disparity/<left>_<right>/<f>.pfm float32 pixels, +inf = no surface, x_right = x_left - d
//   <folder>/truth/<f>.json                   poses, target positions/boxes, IMU, pressure
// JSON fields: dataset_format.hpp; PFM: visionpipe/common/pfm.hpp. Every file is written to a
// temporary name and renamed, so an interrupted run leaves only complete files.
//
//   - id: save
//     stage: sim.dataset_writer
//     params: {folder: static_target}
//     inputs: {truth: scene.truth, image0: scene.image0, image1: scene.image1,
//              disparity0: scene.disparity0}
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
  static constexpr std::array<InputPort<Image>, kMaxCameras> kImage{{
      {"image0", "image of camera 0", false}, {"image1", "image of camera 1", false},
      {"image2", "image of camera 2", false}, {"image3", "image of camera 3", false},
      {"image4", "image of camera 4", false}, {"image5", "image of camera 5", false},
      {"image6", "image of camera 6", false}, {"image7", "image of camera 7", false}}};
  static constexpr std::array<InputPort<Image>, kMaxCameras> kDepth{{
      {"depth0", "depth of camera 0", false}, {"depth1", "depth of camera 1", false},
      {"depth2", "depth of camera 2", false}, {"depth3", "depth of camera 3", false},
      {"depth4", "depth of camera 4", false}, {"depth5", "depth of camera 5", false},
      {"depth6", "depth of camera 6", false}, {"depth7", "depth of camera 7", false}}};
  static constexpr std::array<InputPort<Disparity>, kMaxPairs> kDisparity{{
      {"disparity0", "disparity of pair 0", false}, {"disparity1", "disparity of pair 1", false},
      {"disparity2", "disparity of pair 2", false}, {"disparity3", "disparity of pair 3", false}}};

  struct Params {
    std::string folder = "dataset";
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
