#include "ceiling_localize.hpp"
#include "chain_link.hpp"
#include "goal_distance.hpp"
#include "head_transform.hpp"
#include "object_angle.hpp"
#include "odometry_fusion.hpp"
#include "relative_position.hpp"
#include "stereo_calibration.hpp"
#include "transform.hpp"
#include "triangulate_disparity.hpp"
#include "triangulate_general.hpp"
#include "triangulate_pixel_offset.hpp"

VISIONPIPE_PLUGIN("geometry", "0.1.0",
                  "triangulation: from disparity, pixel-offset least squares, general two-view; calibration as geometry; frame transforms; marks on a plane from a fixed camera; odometry fused with position fixes; a robot head's pan/tilt transform; an object's angle from its edge lines; the distance to a goal; a link of a master -> slave localization chain; the displacement between two localized targets") {
  registrar.add<visionpipe::geometry::TriangulateDisparity>();
  registrar.add<visionpipe::geometry::TriangulatePixelOffset>();
  registrar.add<visionpipe::geometry::TriangulateGeneral>();
  registrar.add<visionpipe::geometry::StereoCalibrationStage>();
  registrar.add<visionpipe::geometry::TransformStage>();
  registrar.add<visionpipe::geometry::CeilingLocalize>();
  registrar.add<visionpipe::geometry::OdometryFusion>();
  registrar.add<visionpipe::geometry::HeadTransform>();
  registrar.add<visionpipe::geometry::GoalDistance>();
  registrar.add<visionpipe::geometry::ObjectAngle>();
  registrar.add<visionpipe::geometry::ChainLink>();
  registrar.add<visionpipe::geometry::RelativePosition>();
}
