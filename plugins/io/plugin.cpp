#include "disparity_writer.hpp"
#include "image_sequence.hpp"
#include "image_writer.hpp"
#include "labelled_image_writer.hpp"
#include "labelled_images.hpp"
#include "metrics_writer.hpp"
#include "points_writer.hpp"
#include "positions_writer.hpp"
#include "video.hpp"

VISIONPIPE_PLUGIN("io", "0.1.0", "image, video and labelled-set sources; image, metrics, labelled-set, disparity (PFM, PNG), "
                  "point-cloud (PLY) and position sinks") {
  registrar.add<visionpipe::io::ImageSequence>();
  registrar.add<visionpipe::io::Video>();
  registrar.add<visionpipe::io::ImageWriter>();
  registrar.add<visionpipe::io::MetricsWriter>();
  registrar.add<visionpipe::io::LabelledImages>();
  registrar.add<visionpipe::io::LabelledImageWriter>();
  registrar.add<visionpipe::io::DisparityWriter>();
  registrar.add<visionpipe::io::PointsWriter>();
  registrar.add<visionpipe::io::PositionsWriter>();
}
