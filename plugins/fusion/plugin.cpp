#include "multi_view.hpp"

VISIONPIPE_PLUGIN("fusion", "0.1.0",
                  "fusion of several views' measurements: gating, covariance fusion, constant-velocity tracking") {
  registrar.add<visionpipe::fusion::MultiView>();
}
