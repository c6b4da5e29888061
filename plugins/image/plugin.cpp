#include "canny.hpp"
#include "convert.hpp"
#include "resize.hpp"
#include "statistics.hpp"
#include "undistort.hpp"

VISIONPIPE_PLUGIN("image", "0.1.0", "basic image stages: convert, resize, undistort, Canny edges, statistics") {
  registrar.add<visionpipe::image::Convert>();
  registrar.add<visionpipe::image::Resize>();
  registrar.add<visionpipe::image::Canny>();
  registrar.add<visionpipe::image::Statistics>();
  registrar.add<visionpipe::image::Undistort>();
}
