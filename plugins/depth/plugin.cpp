#include "at_detections.hpp"
#include "linear_model.hpp"
#include "sensor_model.hpp"

VISIONPIPE_PLUGIN("depth", "0.1.0",
                  "depth cameras: a sensor model (noise, holes, underwater bias), linear correction and its "
                  "least-squares fit, depth at colour detections through a registered depth camera") {
  registrar.add<visionpipe::depth::SensorModel>();
  registrar.add<visionpipe::depth::CorrectLinear>();
  registrar.add<visionpipe::depth::FitLinear>();
  registrar.add<visionpipe::depth::AtDetections>();
}
