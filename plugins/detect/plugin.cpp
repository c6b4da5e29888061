#include "dnn.hpp"
#include "fuse_regions.hpp"
#include "hough_circle.hpp"
#include "hsv.hpp"
#include "roi.hpp"
#include "shape_match.hpp"

VISIONPIPE_PLUGIN("detect", "0.1.0", "detection: Hough circles (sub-pixel), regions of interest, YOLO (OpenCV DNN), HSV colour regions, shape-based matching (generalized Hough), two detectors' regions fused") {
  registrar.add<visionpipe::detect::HoughCircle>();
  registrar.add<visionpipe::detect::RoiStage>();
  registrar.add<visionpipe::detect::DnnDetector>();
  registrar.add<visionpipe::detect::HsvSegment>();
  registrar.add<visionpipe::detect::ShapeMatch>();
  registrar.add<visionpipe::detect::FuseRegions>();
}
