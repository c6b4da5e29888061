#include "stereo_calibrate.hpp"

VISIONPIPE_PLUGIN("calib", "0.1.0", "stereo calibration from chessboard views (OpenCV, Zhang's method)") {
  registrar.add<visionpipe::calib::StereoCalibrate>();
}
