// Seeds of per-frame random streams that are the same on any thread count and run order: a stage
// mixes its `seed` parameter, the image's camera name and the frame index, so the cameras of a rig
// get different streams from one seed and a frame gets the same one whenever it is processed. Used
// by image.noise and depth.sensor_model.
#pragma once

#include <cstdint>
#include <string>

namespace visionpipe::common {

// SplitMix64's finaliser: well-mixed 64-bit words from consecutive integers.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a of a name (a camera's), for mixing it into a seed.
inline std::uint64_t name_hash(const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// The seed of frame `frame` of camera `camera` under the stage's `seed`.
inline std::uint64_t frame_seed(std::uint64_t seed, const std::string& camera, std::uint64_t frame) {
  return splitmix64(splitmix64(seed) ^ name_hash(camera)) ^ splitmix64(frame + 1);
}

}  // namespace visionpipe::common
