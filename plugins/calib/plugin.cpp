#include "perturb.hpp"
#include "stereo_calibrate.hpp"

VISIONPIPE_PLUGIN("calib", "0.1.0", "stereo calibration from chessboard views (OpenCV, Zhang's method); a calibration with a chosen error") {
  registrar.add<visionpipe::calib::StereoCalibrate>();
  registrar.add<visionpipe::calib::Perturb>();
}
