#include "dnn.hpp"
#include "hough_circle.hpp"
#include "hsv.hpp"
#include "roi.hpp"

VISIONPIPE_PLUGIN("detect", "0.1.0", "detection: Hough circles (sub-pixel), regions of interest, YOLO (OpenCV DNN), HSV colour regions") {
  registrar.add<visionpipe::detect::HoughCircle>();
  registrar.add<visionpipe::detect::RoiStage>();
  registrar.add<visionpipe::detect::DnnDetector>();
  registrar.add<visionpipe::detect::HsvSegment>();
}
