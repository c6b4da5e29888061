#include "image_pairs.hpp"
#include "disparity_writer.hpp"
#include "euroc.hpp"
#include "image_sequence.hpp"
#include "image_writer.hpp"
#include "imu_csv.hpp"
#include "labelled_image_writer.hpp"
#include "labelled_images.hpp"
#include "metrics_writer.hpp"
#include "points_writer.hpp"
#include "pose_csv.hpp"
#include "positions_writer.hpp"
#include "stamped_images.hpp"
#include "tum_rgbd.hpp"
#include "tum_rgbd_writer.hpp"
#include "video.hpp"

VISIONPIPE_PLUGIN("io", "0.1.0", "image, stereo-pair, video and labelled-set sources; recorded-data sources (EuRoC, "
                  "TUM RGB-D, IMU and pose logs, timestamped image sequences) at their own timestamps; image, "
                  "metrics, labelled-set, disparity (PFM, PNG), point-cloud (PLY), position and TUM RGB-D sinks") {
  registrar.add<visionpipe::io::ImageSequence>();
  registrar.add<visionpipe::io::ImagePairs>();
  registrar.add<visionpipe::io::Video>();
  registrar.add<visionpipe::io::ImageWriter>();
  registrar.add<visionpipe::io::MetricsWriter>();
  registrar.add<visionpipe::io::LabelledImages>();
  registrar.add<visionpipe::io::LabelledImageWriter>();
  registrar.add<visionpipe::io::DisparityWriter>();
  registrar.add<visionpipe::io::PointsWriter>();
  registrar.add<visionpipe::io::PositionsWriter>();
  registrar.add<visionpipe::io::Euroc>();
  registrar.add<visionpipe::io::TumRgbd>();
  registrar.add<visionpipe::io::TumRgbdWriter>();
  registrar.add<visionpipe::io::ImuCsv>();
  registrar.add<visionpipe::io::PoseCsv>();
  registrar.add<visionpipe::io::StampedImages>();
}
