// geometry: small helpers the geometry stages share (target selection, geometry checks).
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <optional>
#include <vector>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>


namespace visionpipe::geometry {

// Centre of a box: pixel k covers [k - 0.5, k + 0.5], so a box's centre is x + w/2 exactly.
inline cv::Point2d box_center(const cv::Rect2d& box) { return {box.x + box.width / 2.0, box.y + box.height / 2.0}; }

// The index of a target's point: the one with id `id`, or the first point when id < 0; none when
// the packet has none of that id (or no point at all).
inline std::optional<size_t> index_with_id(const Points3D& points, int id) {
  for (size_t k = 0; k < points.points.size(); ++k)
    if (id < 0 || (k < points.ids.size() && points.ids[k] == id)) return k;
  return std::nullopt;
}

// The point itself, or nullptr.
inline const cv::Point3d* point_with_id(const Points3D& points, int id) {
  const std::optional<size_t> k = index_with_id(points, id);
  return k ? &points.points[*k] : nullptr;
}

// Indices of at most `limit` detections, highest score first (ties keep their order).
inline std::vector<size_t> best_first(const Detections& detections, size_t limit) {
  std::vector<size_t> order(detections.items.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return detections.items[a].score > detections.items[b].score;
  });
  if (order.size() > limit) order.resize(limit);
  return order;
}

// The rectified part of a stereo.geometry packet must be usable before anything is triangulated.
inline void check_rectified_geometry(const StereoGeometry& g, std::uint64_t frame) {
  if (!(g.focal_px > 0) || !(g.baseline_m > 0))
    VP_THROW("frame " << frame << ": stereo geometry has focal " << g.focal_px << " px and baseline "
                      << g.baseline_m << " m; both must be positive (is the geometry from stereo.rectify?)");
}

// The frame a triangulator's points are in (the geometry's rectified frame or its left camera):
// a point packet must name its frame (frames.hpp), so an empty name is refused here.
inline const std::string& points_frame(const std::string& frame, const char* field, std::uint64_t frame_index) {
  if (frame.empty())
    VP_THROW("frame " << frame_index << ": the stereo geometry's " << field
                      << " is empty, so the triangulated points would name no coordinate frame");
  return frame;
}

}  // namespace visionpipe::geometry
