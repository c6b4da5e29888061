#include "dataset_writer.hpp"
#include "scene_stage.hpp"

VISIONPIPE_PLUGIN("sim", "0.1.0", "synthetic scenes with exact ground truth: sim.scene, sim.dataset_writer") {
  registrar.add_packet_type<visionpipe::sim::FrameTruth>();
  registrar.add<visionpipe::sim::SceneStage>();
  registrar.add<visionpipe::sim::DatasetWriter>();
}
