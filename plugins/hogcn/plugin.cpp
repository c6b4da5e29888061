#include "detect_stage.hpp"
#include "train_stage.hpp"

VISIONPIPE_PLUGIN("hogcn", "0.1.0",
                  "HOG + Colour Names features with a linear SVM: training (hard-negative mining) and "
                  "sliding-window detection") {
  registrar.add<visionpipe::hogcn::TrainStage>();
  registrar.add<visionpipe::hogcn::DetectStage>();
}
