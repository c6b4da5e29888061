#include "start_jitter.hpp"

#include "detmath.hpp"

namespace visionpipe::sim {

void jitter_rig_start(Scene& scene, const std::vector<double>& jitter_m, double yaw_jitter_deg, std::int64_t seed,
                      const std::string& scene_name) {
  const bool active = jitter_m[0] > 0 || jitter_m[1] > 0 || jitter_m[2] > 0 || yaw_jitter_deg > 0;
  if (!active) return;
  Trajectory& rig = scene.rig_trajectory;
  if (rig.kind != Trajectory::Kind::kWaypoints || rig.waypoints.empty())
    VP_THROW("start_jitter_m / start_yaw_jitter_deg move the first waypoint of the rig's trajectory, but the rig of scene '"
             << scene_name << "' has no `waypoints` trajectory (a fixed pose, circle, random or sequence): set both to 0");
  const std::uint64_t draw_seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : scene.seed;
  constexpr std::uint64_t kStartSalt = 0x57a27ULL;
  const auto symmetric = [&](std::uint64_t axis) { return 2.0 * det::uniform(det::hash(draw_seed, kStartSalt, axis)) - 1.0; };
  Trajectory::Waypoint& first = rig.waypoints.front();
  const std::vector<double>& m = jitter_m;
  first.position = first.position + Vec3{m[0] * symmetric(0), m[1] * symmetric(1), m[2] * symmetric(2)};
  first.rpy.z += yaw_jitter_deg * det::kPi / 180.0 * symmetric(3);
}

}  // namespace visionpipe::sim
