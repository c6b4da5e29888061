// visionpipe SDK: the frame tree — named coordinate frames and the rigid transforms between them
// (the job ROS tf2 does, in the spirit of its BufferCore::lookupTransform).
//
// Every 3-D packet names its frame (Points3D::frame, RigidTransform::from_frame/to_frame). The tree
// says how frames relate: each frame has at most one parent, and the edge child -> parent is a
// RigidTransform p_parent = R p_child + t (from_frame = child, to_frame = parent). An edge is
//   static   declared once (the pipeline's `frames:` block, a rig file): a camera on the body;
//   dynamic  a stamped RigidTransform a stage produces while the pipeline runs (an IMU's attitude
//            imu -> world, a robot pose body -> world); it may be declared (`dynamic: true`) so
//            that validate knows its frames, or simply arrive.
// lookup(target, source, t) walks from both frames up to their common ancestor and chains the
// edges on the way: the transform that takes points in `source` to `target` at time t. A dynamic
// edge is taken at t from the samples given to the tree (set_dynamic): the one at t, the two
// around t blended (Interpolation<RigidTransform>: slerp and linear translation), or else the
// nearest one, held (its distance to t is reported as the lookup's age). A stage normally gives the
// samples its `transforms` input received for the call, already matched to the call's timestamp by
// the input's policy (latest, nearest, interpolate; stage.hpp).
// Errors (visionpipe::Error, naming the frames): a frame with two parents, a cycle, a non-finite
// value or a matrix that is not a rotation, an edge that is both static and dynamic, a lookup
// between frames that no chain joins (or an unknown frame), a declared dynamic edge without a
// sample at lookup time.
//
// Stages get the pipeline's tree in open() (OpenContext::frames()); check_transforms() and the
// FrameTree constructor take a plain list, so a rig file can add static transforms the same way.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "visionpipe/error.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe {

// R = Rz(yaw) * Ry(pitch) * Rx(roll), radians (types.hpp's Z-Y-X convention).
inline cv::Matx33d rotation_from_rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
          sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
          -sp,     cp * sr,                cp * cr};
}

// A unit quaternion (x, y, z, w; ROS order) as a rotation matrix. The caller normalises.
inline cv::Matx33d rotation_from_quaternion(double x, double y, double z, double w) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y)};
}

// One declared edge of the tree: child (transform.from_frame) -> parent (transform.to_frame).
struct TransformDecl {
  RigidTransform transform;  // static edges: the value; dynamic ones: only the two frame names
  bool dynamic = false;      // given at run time by a stage (set_dynamic), not here
  std::string origin;        // where it was declared ("pairs.yaml:14:5"), for messages; may be empty
};

// A problem of a list of declarations: which entry, and what is wrong (naming the frames).
struct TransformProblem {
  size_t index = 0;
  std::string message;
};

namespace detail {
inline bool finite_transform(const RigidTransform& t) {
  for (int k = 0; k < 9; ++k)
    if (!std::isfinite(t.rotation.val[k])) return false;
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(t.translation[k])) return false;
  return true;
}
// Orthonormal with determinant +1, to 1e-6.
inline bool is_rotation(const cv::Matx33d& r) {
  const cv::Matx33d e = r.t() * r - cv::Matx33d::eye();
  double worst = 0;
  for (int k = 0; k < 9; ++k) worst = std::max(worst, std::abs(e.val[k]));
  return worst < 1e-6 && cv::determinant(r) > 0;
}
inline std::string at_origin(const std::string& origin) { return origin.empty() ? std::string() : " (" + origin + ")"; }
inline std::string edge_text(std::string_view child, std::string_view parent) {
  return "'" + std::string(child) + "' -> '" + std::string(parent) + "'";
}
}  // namespace detail

// Every problem of a list of declarations, in list order: empty frame names, a frame its own
// parent, non-finite values, a matrix that is not a rotation, a frame given two parents (named at
// its second declaration), cycles (named once, at the declaration that closes them).
inline std::vector<TransformProblem> check_transforms(const std::vector<TransformDecl>& list) {
  std::vector<TransformProblem> problems;
  std::map<std::string, size_t> parent_of;  // child -> index of its first declaration
  for (size_t i = 0; i < list.size(); ++i) {
    const RigidTransform& t = list[i].transform;
    const std::string edge = detail::edge_text(t.from_frame, t.to_frame);
    if (t.from_frame.empty() || t.to_frame.empty()) {
      problems.push_back({i, "a transform needs a child and a parent frame, got " + edge});
      continue;
    }
    if (t.from_frame == t.to_frame) {
      problems.push_back({i, "frame '" + t.from_frame + "' cannot be its own parent"});
      continue;
    }
    if (!list[i].dynamic && !detail::finite_transform(t)) {
      problems.push_back({i, "the transform " + edge + " has a non-finite value (NaN or infinity)"});
      continue;
    }
    if (!list[i].dynamic && !detail::is_rotation(t.rotation)) {
      problems.push_back({i, "the transform " + edge + " has a rotation that is not one (not orthonormal with determinant 1)"});
      continue;
    }
    if (auto [it, fresh] = parent_of.emplace(t.from_frame, i); !fresh) {
      const TransformDecl& first = list[it->second];
      problems.push_back({i, "frame '" + t.from_frame + "' has two parents: '" + first.transform.to_frame + "'" +
                                 detail::at_origin(first.origin) + " and '" + t.to_frame + "' here; a frame has one parent"});
    }
  }
  // Each frame has one parent now: a cycle is a walk up the parents that comes back.
  std::map<std::string, int> state;  // 1: on the current walk, 2: done
  for (const auto& [start, index] : parent_of) {
    std::vector<std::string> walk;
    std::string frame = start;
    while (state[frame] == 0) {
      state[frame] = 1;
      walk.push_back(frame);
      auto up = parent_of.find(frame);
      if (up == parent_of.end()) break;
      frame = list[up->second].transform.to_frame;
    }
    if (state[frame] == 1 && parent_of.count(frame)) {
      // The cycle is walk[k..] back to frame; named at its last declaration.
      const auto first = std::find(walk.begin(), walk.end(), frame);
      std::string text;
      size_t last = 0;
      for (auto w = first; w != walk.end(); ++w) {
        text += "'" + *w + "' -> ";
        last = std::max(last, parent_of.at(*w));
      }
      problems.push_back({last, "the transforms form a cycle: " + text + "'" + frame + "'; frames form a tree"});
    }
    for (const auto& w : walk) state[w] = 2;
  }
  std::stable_sort(problems.begin(), problems.end(),
                   [](const TransformProblem& a, const TransformProblem& b) { return a.index < b.index; });
  return problems;
}

class FrameTree {
 public:
  FrameTree() = default;
  // Throws the first problem check_transforms() finds, naming its origin.
  explicit FrameTree(const std::vector<TransformDecl>& list) {
    const auto problems = check_transforms(list);
    if (!problems.empty())
      VP_THROW(problems.front().message << detail::at_origin(list[problems.front().index].origin));
    for (const TransformDecl& d : list) add_checked(d);
  }

  // One more static or declared dynamic edge (a rig file's cameras): the same checks as the
  // constructor against what the tree holds.
  void add(const TransformDecl& decl) {
    std::vector<TransformDecl> all = declarations();
    all.push_back(decl);
    const auto problems = check_transforms(all);
    if (!problems.empty()) VP_THROW(problems.front().message << detail::at_origin(all[problems.front().index].origin));
    add_checked(decl);
  }

  // A stamped sample of a dynamic edge (a transform packet's value and timestamp). Its frames must
  // not also be joined by a static edge, in either direction; a new edge must not give a frame a
  // second parent or close a cycle. `origin` names where it came from, for messages.
  void set_dynamic(const RigidTransform& t, std::int64_t timestamp_ns, std::string_view origin = {}) {
    const std::string edge = detail::edge_text(t.from_frame, t.to_frame);
    const std::string from = origin.empty() ? std::string() : " from " + std::string(origin);
    if (t.from_frame.empty() || t.to_frame.empty())
      VP_THROW("a dynamic transform" << from << " names no frame: " << edge << " (the stage that made it must set both)");
    if (t.from_frame == t.to_frame) VP_THROW("a dynamic transform" << from << " takes frame '" << t.from_frame << "' to itself");
    if (!detail::finite_transform(t) || !detail::is_rotation(t.rotation))
      VP_THROW("the dynamic transform " << edge << from << " is not finite or its rotation is not a rotation");
    auto reverse = edges_.find(t.to_frame);
    if (reverse != edges_.end() && reverse->second.parent == t.from_frame) {
      if (!reverse->second.dynamic) ambiguous(t.from_frame, t.to_frame, reverse->second.origin, from);
      reverse->second.samples.push_back({timestamp_ns, t.inverse()});
      sort_samples(reverse->second);
      return;
    }
    auto it = edges_.find(t.from_frame);
    if (it != edges_.end()) {
      Edge& e = it->second;
      if (e.parent != t.to_frame)
        VP_THROW("the dynamic transform " << edge << from << " gives frame '" << t.from_frame << "' a second parent: it has '"
                                          << e.parent << "'" << detail::at_origin(e.origin) << "; a frame has one parent");
      if (!e.dynamic) ambiguous(t.from_frame, t.to_frame, e.origin, from);
      e.samples.push_back({timestamp_ns, t});
      sort_samples(e);
      return;
    }
    for (std::string up = t.to_frame;;) {
      if (up == t.from_frame)
        VP_THROW("the dynamic transform " << edge << from << " would close a cycle: '" << t.to_frame
                                          << "' already reaches '" << t.from_frame << "' through its parents");
      auto p = edges_.find(up);
      if (p == edges_.end()) break;
      up = p->second.parent;
    }
    Edge e;
    e.parent = t.to_frame;
    e.dynamic = true;
    e.declared = false;
    e.origin = origin.empty() ? std::string() : std::string(origin);
    e.samples.push_back({timestamp_ns, t});
    edges_.emplace(t.from_frame, std::move(e));
    frames_.insert(t.from_frame);
    frames_.insert(t.to_frame);
  }

  // Drops every dynamic sample, and the dynamic edges nobody declared: the tree as declared,
  // ready for the next call's samples.
  void clear_dynamic() {
    for (auto it = edges_.begin(); it != edges_.end();) {
      if (it->second.dynamic && !it->second.declared) {
        it = edges_.erase(it);
        continue;
      }
      it->second.samples.clear();
      ++it;
    }
    frames_.clear();
    for (const auto& [child, e] : edges_) {
      frames_.insert(child);
      frames_.insert(e.parent);
    }
  }

  bool has_frame(std::string_view frame) const { return frames_.count(std::string(frame)) > 0; }
  std::vector<std::string> frame_names() const { return {frames_.begin(), frames_.end()}; }
  bool empty() const { return edges_.empty(); }

  // The declared edges (static ones with their values), in frame order.
  std::vector<TransformDecl> declarations() const {
    std::vector<TransformDecl> out;
    for (const auto& [child, e] : edges_)
      if (e.declared) out.push_back({e.dynamic ? named(child, e.parent) : e.value, e.dynamic, e.origin});
    return out;
  }

  // The transform taking points in `source` to `target` at time t: p_target = T.apply(p_source),
  // T.from_frame = source, T.to_frame = target. A frame to itself is the identity. Throws naming
  // both frames when either is unknown or no chain joins them, and naming the edge when a dynamic
  // one on the chain has no sample. *max_age_ns (when given): the largest distance from t to a
  // dynamic sample that was held rather than found at t or blended around it; 0 when none.
  RigidTransform lookup(std::string_view target, std::string_view source, std::int64_t timestamp_ns,
                        std::int64_t* max_age_ns = nullptr) const {
    if (max_age_ns) *max_age_ns = 0;
    if (target.empty() || source.empty())
      VP_THROW("cannot look up a transform from frame '" << source << "' to frame '" << target << "': a frame name is empty");
    if (target == source) return named(std::string(source), std::string(target));
    const bool knows_source = has_frame(source), knows_target = has_frame(target);
    if (!knows_source || !knows_target)
      VP_THROW("no chain of transforms from frame '" << source << "' to frame '" << target << "': "
                                                     << (knows_source ? "" : "'" + std::string(source) + "'")
                                                     << (!knows_source && !knows_target ? " and " : "")
                                                     << (knows_target ? "" : "'" + std::string(target) + "'")
                                                     << (!knows_source && !knows_target ? " are" : " is")
                                                     << " not in the frame tree (frames: " << frame_list() << ")");
    // Both frames' ancestors (names only), the lowest common one, then only the edges below it:
    // a dynamic edge above the common ancestor is not needed and not asked for.
    const std::vector<std::string> up_source = ancestors(std::string(source));
    const std::vector<std::string> up_target = ancestors(std::string(target));
    auto common = std::find_first_of(up_target.begin(), up_target.end(), up_source.begin(), up_source.end());
    if (common == up_target.end())
      VP_THROW("no chain of transforms from frame '" << source << "' to frame '" << target << "': '" << source
                                                     << "' belongs to the tree of '" << up_source.back() << "', '" << target
                                                     << "' to the tree of '" << up_target.back()
                                                     << "', and no transform joins them");
    std::int64_t age = 0;
    const RigidTransform source_up = chain(up_source, *common, timestamp_ns, age);
    const RigidTransform target_up = chain(up_target, *common, timestamp_ns, age);
    if (max_age_ns) *max_age_ns = age;
    return target_up.inverse().compose(source_up);
  }

 private:
  struct Edge {
    std::string parent;
    RigidTransform value;  // static edges
    bool dynamic = false;
    bool declared = true;
    std::string origin;
    std::vector<std::pair<std::int64_t, RigidTransform>> samples;  // dynamic: by timestamp
  };

  static RigidTransform named(const std::string& from, const std::string& to) {
    RigidTransform t;
    t.from_frame = from;
    t.to_frame = to;
    return t;
  }
  static void sort_samples(Edge& e) {
    std::stable_sort(e.samples.begin(), e.samples.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  // `frame`, its parent, its parent's parent, ... up to its root.
  std::vector<std::string> ancestors(std::string frame) const {
    std::vector<std::string> out{frame};
    for (auto e = edges_.find(frame); e != edges_.end(); e = edges_.find(out.back())) out.push_back(e->second.parent);
    return out;
  }
  // The transform from path.front() up to `until` (an element of path), edge by edge.
  RigidTransform chain(const std::vector<std::string>& path, const std::string& until, std::int64_t t,
                       std::int64_t& age) const {
    RigidTransform out = named(path.front(), path.front());
    for (size_t k = 0; path[k] != until; ++k) out = edge_value(path[k], edges_.at(path[k]), t, age).compose(out);
    return out;
  }
  [[noreturn]] static void ambiguous(const std::string& child, const std::string& parent, const std::string& static_origin,
                                     const std::string& from) {
    VP_THROW("the transform between frames '" << child << "' and '" << parent << "' arrives as a dynamic transform" << from
                                              << " but is also declared static" << detail::at_origin(static_origin)
                                              << ": ambiguous; drop the static one or declare it `dynamic: true`");
  }

  void add_checked(const TransformDecl& d) {
    Edge e;
    e.parent = d.transform.to_frame;
    e.value = d.transform;
    e.dynamic = d.dynamic;
    e.origin = d.origin;
    edges_.insert_or_assign(d.transform.from_frame, std::move(e));
    frames_.insert(d.transform.from_frame);
    frames_.insert(d.transform.to_frame);
  }

  // child -> parent at t; `age` grows to the largest hold distance.
  RigidTransform edge_value(const std::string& child, const Edge& e, std::int64_t t, std::int64_t& age) const {
    if (!e.dynamic) return e.value;
    if (e.samples.empty())
      VP_THROW("the dynamic transform " << detail::edge_text(child, e.parent) << detail::at_origin(e.origin)
                                        << " has no sample for this call: connect its stream to the stage's transforms input");
    auto after = std::lower_bound(e.samples.begin(), e.samples.end(), t,
                                  [](const auto& s, std::int64_t v) { return s.first < v; });
    if (after != e.samples.end() && after->first == t) return after->second;
    if (after == e.samples.begin() || after == e.samples.end()) {
      const auto& held = after == e.samples.end() ? e.samples.back() : e.samples.front();
      age = std::max(age, held.first > t ? held.first - t : t - held.first);
      return held.second;
    }
    const auto& before = *(after - 1);
    const double w = static_cast<double>(t - before.first) / static_cast<double>(after->first - before.first);
    return Interpolation<RigidTransform>::blend(before.second, after->second, w);
  }

  std::string frame_list() const {
    if (frames_.empty()) return "none";
    std::string out;
    size_t shown = 0;
    for (const auto& f : frames_) {
      if (shown++ == 12) return out + ", ...";
      out += (out.empty() ? "" : ", ") + f;
    }
    return out;
  }

  std::map<std::string, Edge> edges_;  // child -> its edge to its parent
  std::set<std::string> frames_;
};

}  // namespace visionpipe
