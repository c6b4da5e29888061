#include "hough_circle.hpp"
#include "roi.hpp"
#include "stereo/stereo_geometry.hpp"

VISIONPIPE_PLUGIN("detect", "0.1.0", "detection: Hough circles (sub-pixel), regions of interest") {
  visionpipe::stereo::add_packet_types(registrar);
  registrar.add<visionpipe::detect::HoughCircle>();
  registrar.add<visionpipe::detect::RoiStage>();
}
