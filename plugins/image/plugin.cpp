#include "canny.hpp"
#include "convert.hpp"
#include "imaging_errors.hpp"
#include "resize.hpp"
#include "statistics.hpp"
#include "tiles.hpp"
#include "undistort.hpp"

VISIONPIPE_PLUGIN("image", "0.1.0", "basic image stages: convert, resize, undistort, Canny edges, statistics, join and split into tiles; imaging error models: noise, blur, photometric") {
  registrar.add<visionpipe::image::Convert>();
  registrar.add<visionpipe::image::Resize>();
  registrar.add<visionpipe::image::Canny>();
  registrar.add<visionpipe::image::Statistics>();
  registrar.add<visionpipe::image::Undistort>();
  registrar.add<visionpipe::image::Noise>();
  registrar.add<visionpipe::image::Blur>();
  registrar.add<visionpipe::image::Photometric>();
  registrar.add<visionpipe::image::Join>();
  registrar.add<visionpipe::image::Split>();
}
