// sim: a random start for a scene's robot, the same for the renderer (sim.scene) and the robot's
// odometry (sim.odometry), so that both drive one path.
//
// `start_jitter_m` [x, y, z] and `start_yaw_jitter_deg` move the FIRST waypoint of a `waypoints` rig
// trajectory by a uniform offset in [-jitter, +jitter] per axis (world frame) and its yaw by one in
// [-yaw jitter, +yaw jitter]; the later waypoints stay, so the path converges on the same goal. The
// draw is a hash of the stage's `seed` (the scene file's seed when it is -1), not a random stream:
// two stages given the same seed draw the same start (`sweep --repeat` sets every `seed` alike).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "scene.hpp"

namespace visionpipe::sim {

// Declares start_jitter_m and start_yaw_jitter_deg on a stage whose Params have those two fields
// (std::vector<double> start_jitter_m = {0, 0, 0}; double start_yaw_jitter_deg = 0;).
template <class P>
void declare_start_jitter(ParamBinder<P>& b) {
  b.field("start_jitter_m", &P::start_jitter_m,
          "the rig's first waypoint moved by a uniform offset within +-this (x, y, z, world), drawn from the seed")
      .unit("m").range(0, 1000).check(checks::list_size(3));
  b.field("start_yaw_jitter_deg", &P::start_yaw_jitter_deg,
          "the rig's first waypoint's yaw turned by a uniform angle within +-this, drawn from the seed")
      .unit("deg").range(0, 180);
}

// Moves the first waypoint of scene.rig_trajectory; seed < 0 takes the scene's. Throws naming
// scene_name when the jitter is set and the rig has no waypoints trajectory.
void jitter_rig_start(Scene& scene, const std::vector<double>& jitter_m, double yaw_jitter_deg, std::int64_t seed,
                      const std::string& scene_name);

}  // namespace visionpipe::sim
