// Standard normal draws that are the same on every compiler: Box-Muller on two 53-bit uniforms in
// (0, 1] from mt19937_64's raw words (the engine's words are fixed by the standard,
// std::normal_distribution's algorithm is not). Used by sim.signal and sim.odometry.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace visionpipe::sim {

inline double seeded_gaussian(std::mt19937_64& random) {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(random() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(random() >> 11) * kScale;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace visionpipe::sim
