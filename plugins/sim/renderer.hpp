// sim: exact ray caster for one camera of a scene.
//
// Each pixel centre is cast as one ray (x, y, 1) in the camera's optical frame, where (x, y) is the
// pixel undistorted through the camera's lens model; the hit parameter t is then the z-depth. Hits
// are analytic (sphere, plane or rectangle, box slabs, capped cylinder), so depth has no
// approximation beyond double round-off, stored as float metres. The depth map and the surface keys
// come from the pixel centre only, never from averaged samples.
//
// Anti-aliasing: pixels whose surface key (object, face, texture region) differs from a 4-neighbour
// are supersampled with n x n rays ("edges", the default); "all" supersamples every pixel; "off"
// keeps the centre sample.
//
// Photometric chain per pixel: shading (ambient + Lambert from one directional light) and texture,
// underwater attenuation and veiling light per sample, the glass port, camera gain and bias, Gaussian
// blur, Gaussian noise, rounding to 8 bits.
//
// Water (scene `water`): a camera is submerged when its centre is below the surface. With
// underwater_look: below_surface only submerged cameras get the underwater attenuation; with
// flat_port_refraction a submerged camera's rays bend at a thin flat port at its centre (Snell:
// sin(water angle) = sin(air angle) / n, the ray's azimuth kept), so the port adds no parallax
// and the camera stays central: a radial distortion that narrows the field (130 deg in air is
// 86 deg in water at n = 1.333). The surface itself is not drawn and bends no ray: every ray of a
// camera travels in that camera's medium.
//
// Threading: rows of 16-pixel tiles are rendered with cv::parallel_for_. Every output pixel depends
// only on its own rays and hash-seeded noise, so results are bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "scene.hpp"

namespace visionpipe::sim {

struct RenderSettings {
  enum class Antialias { kOff, kEdges, kAll };
  Antialias antialias = Antialias::kEdges;
  int samples = 2;  // per axis when supersampling (2x2: the cost goal of 30 pairs/s holds)
};

struct RenderedView {
  cv::Mat image;  // CV_8UC3 BGR, or CV_8UC1 for a mono camera
  cv::Mat depth;  // CV_32FC1 z-depth in metres, 0 where no surface
  cv::Mat keys;   // CV_32SC1 surface key: ((object + 1) << 8) | region; 0 = background, -1 = no ray
  int antialiased_pixels = 0;
};

inline int object_of_key(std::int32_t key) { return key > 0 ? (key >> 8) - 1 : -1; }

class Renderer {
 public:
  Renderer(const Scene& scene, RenderSettings settings);

  // Render camera `camera` given this frame's world poses of every object and the camera's optical
  // frame. `seed` drives the noise. Not reentrant: scratch buffers are reused across calls, so
  // render one view at a time (each call is itself parallel).
  RenderedView render(int camera, const std::vector<Pose>& object_to_world,
                      const Pose& optical_to_world, int frame, std::uint64_t seed) const;

  const RenderSettings& settings() const { return settings_; }

 private:
  struct CameraRays {
    std::vector<double> table;  // distorted cameras: (x, y) per pixel; NaN = no ray
    std::vector<double> water;  // water.flat_port_refraction: the same rays bent into the water
  };
  struct Scratch {  // per camera, reused across frames
    cv::Mat radiance, post, horizontal;
  };
  const Scene& scene_;
  RenderSettings settings_;
  std::vector<CameraRays> rays_;
  mutable std::vector<Scratch> scratch_;
};

}  // namespace visionpipe::sim
