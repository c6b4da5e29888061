// Helpers for the sim tests: small scene texts and analytic reference computations.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "geometry.hpp"
#include "scene.hpp"

namespace sim_test {

// A 2-camera rectified rig looking along world +x from (0, 0, 0): left at y = +B/2.
inline std::string stereo_rig(double f = 300, int width = 160, int height = 120, double baseline = 0.1) {
  const std::string k = "{fx: " + std::to_string(f) + ", fy: " + std::to_string(f) +
                        ", cx: " + std::to_string((width - 1) / 2.0) + ", cy: " + std::to_string((height - 1) / 2.0) +
                        ", width: " + std::to_string(width) + ", height: " + std::to_string(height) + "}";
  const std::string half = std::to_string(baseline / 2);
  return "rig:\n"
         "  cameras:\n"
         "    - {name: left, intrinsics: " + k + ", pose: {position: [0, " + half + ", 0]}}\n"
         "    - {name: right, intrinsics: " + k + ", pose: {position: [0, -" + half + ", 0]}}\n"
         "  stereo_pairs: [{left: left, right: right}]\n";
}

// Distance along the unit ray `dir` from `origin` to the sphere, or NaN when missed. Independent of
// the renderer's formulation.
inline double ray_sphere_distance(const cv::Vec3d& origin, const cv::Vec3d& dir, const cv::Vec3d& center,
                                  double radius) {
  const cv::Vec3d oc = origin - center;
  const double b = oc.dot(dir);
  const double c = oc.dot(oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nan("");
  const double s = -b - std::sqrt(disc);
  return s > 0 ? s : std::nan("");
}


// Scale a scene's cameras (for fast tests of big scenarios): pixel-centre convention kept.
inline void scale_cameras(visionpipe::sim::Scene& scene, double s) {
  for (auto& c : scene.cameras) {
    auto& m = c.model;
    m.fx *= s;
    m.fy *= s;
    m.cx = (m.cx + 0.5) * s - 0.5;
    m.cy = (m.cy + 0.5) * s - 0.5;
    m.width = static_cast<int>(std::lround(m.width * s));
    m.height = static_cast<int>(std::lround(m.height * s));
  }
}

}  // namespace sim_test
