#include "attitude.hpp"

VISIONPIPE_PLUGIN("imu", "0.1.0", "inertial measurements: attitude from gyroscope and accelerometer") {
  registrar.add<visionpipe::imu::Attitude>();
}
