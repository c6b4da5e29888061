#include "disparity_writer.hpp"
#include "points_writer.hpp"
#include "stereo/stereo_geometry.hpp"

// Registry names stay in the io family (io.disparity_writer, io.points_writer); the library is
// separate from the io plugin because these writers depend on the stereo packet types.
VISIONPIPE_PLUGIN("stereo_io", "0.1.0", "stereo writers: disparity maps (PFM, PNG) and point clouds (PLY)") {
  visionpipe::stereo::add_packet_types(registrar);
  registrar.add<visionpipe::stereo_io::DisparityWriter>();
  registrar.add<visionpipe::stereo_io::PointsWriter>();
}
