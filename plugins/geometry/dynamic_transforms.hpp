// geometry: the dynamic edges of the frame tree a stage takes on its `transforms` input (an IMU's
// attitude, a robot's pose, a head's pan/tilt), one port declaration and one way of joining each
// call's samples to the stage's copy of the pipeline's tree (geometry.transform,
// geometry.object_angle).
#pragma once

#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

inline constexpr InputPort<RigidTransform> kDynamicTransforms{
    .name = "transforms",
    .doc = "dynamic transforms of the frame tree, matched to the call's timestamp",
    .required = false,
    .policy = InputPolicy::latest(),
    .array = true};

// Replaces the tree's dynamic samples by this call's (an empty connection adds none); the tree
// refuses a sample that doubles a static edge, gives a frame a second parent or closes a cycle,
// naming the connection.
inline void set_call_transforms(FrameTree& tree, ProcessContext& ctx) {
  tree.clear_dynamic();
  const auto transforms = ctx.packets(kDynamicTransforms.name);
  for (size_t k = 0; k < transforms.size(); ++k) {
    if (transforms[k].empty()) continue;
    tree.set_dynamic(*transforms[k].as<RigidTransform>(), transforms[k].timestamp_ns(),
                     "input 'transforms' connection " + std::to_string(k));
  }
}

}  // namespace visionpipe::geometry
