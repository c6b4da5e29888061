#include "dataset_writer.hpp"
#include "detection_samples_stage.hpp"
#include "odometry_stage.hpp"
#include "scene_stage.hpp"
#include "signal_stage.hpp"

VISIONPIPE_PLUGIN("sim", "0.1.0", "synthetic scenes with exact ground truth: sim.scene, sim.dataset_writer, sim.detection_samples, sim.signal, sim.odometry") {
  registrar.add_packet_type<visionpipe::sim::FrameTruth>();
  registrar.add<visionpipe::sim::SceneStage>();
  registrar.add<visionpipe::sim::DatasetWriter>();
  registrar.add<visionpipe::sim::DetectionSamplesStage>();
  registrar.add<visionpipe::sim::SignalStage>();
  registrar.add<visionpipe::sim::OdometryStage>();
}
