// geometry.goal_distance — how far a localized target is from a goal point, as a scalar reading.
//
// Purpose: the hand-over of a hierarchical localization: the service robot is guided by the
//          ceiling camera until it is near the table, then by its head stereo (the service-robot
//          paper's coarse -> precise switch). This stage turns the coarse position into the
//          distance to the goal; a pipeline's runtime profiles select on it (`profiles: select:
//          {from: goal.distance, threshold: ...}`), so the switch is the executor's, logged and
//          counted, not a special case. The distance is measured in the points' frame, which must be
//          the goal's (`frame`; put a geometry.transform before it for another); `planar` measures
//          it on the floor (x, y), as a robot's distance to a table is meant.
// Input:   points (points3d): the localized targets; the one with id `id` (or the first) counts.
// Output:  distance (scalar, m) for each call that holds that target; none otherwise.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.goal_distance`.
// Errors:  process: points in another frame than `frame` (naming both).
//
//   - id: to_goal
//     stage: geometry.goal_distance
//     params: {goal_m: [2.2, 2.0, 0], frame: world, id: 2}
//     inputs: {points: fuse.position}
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

class GoalDistance final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.goal_distance";
  static constexpr std::string_view kSummary = "distance of a localized target to a goal point, a scalar to select profiles on";
  static constexpr InputPort<Points3D> kPoints{"points", "localized targets, in `frame`"};
  static constexpr OutputPort<Scalar> kDistance{"distance", "distance to the goal (m)"};

  struct Params {
    std::vector<double> goal_m{0, 0, 0};
    std::string frame = "world";
    int id = -1;
    bool planar = true;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit GoalDistance(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t calls_ = 0, measured_ = 0;
  double min_distance_ = std::numeric_limits<double>::quiet_NaN();
  double last_distance_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace visionpipe::geometry
