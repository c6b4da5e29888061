// sim: deterministic elementary functions and counter-based random numbers.
//
// Why: the scene source promises bit-identical frames on any machine and thread count. glibc picks
// different implementations of sin/cos/exp/log at run time (FMA variants on newer CPUs), which may
// differ in the last bit, and that can flip an anti-aliased edge pixel. Everything that feeds a pixel
// (poses, trajectories, attenuation, noise) therefore uses these functions, built from IEEE basic
// operations only (+ - * / sqrt, exact on every conforming machine; the build uses no -ffast-math
// and no FMA contraction). The polynomials are the classic fdlibm kernels (error about 1 ulp).
//
// Random numbers are counter-based: a value is a hash of (seed, frame, camera, pixel, ...), never
// the state of a shared generator, so any pixel can be computed by any thread in any order.
#pragma once

#include <cmath>
#include <cstdint>

namespace visionpipe::sim::det {

inline constexpr double kPi = 3.14159265358979311600e+00;

// x = n * pi/2 + r with |r| <= pi/4 (Cody-Waite, accurate for |x| < 1e5 rad).
inline double reduce_half_pi(double x, long long& n) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2Hi = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2Lo = 6.07710050650619224932e-11;  // pi/2 - kPio2Hi
  const double k = std::floor(x * kTwoOverPi + 0.5);
  n = static_cast<long long>(k);
  return (x - k * kPio2Hi) - k * kPio2Lo;
}

inline double kernel_sin(double x) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x;
  return x + x * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
}

inline double kernel_cos(double x) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x;
  return 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
}

inline double sin(double x) {
  long long n = 0;
  const double r = reduce_half_pi(x, n);
  switch (n & 3) {
    case 0: return kernel_sin(r);
    case 1: return kernel_cos(r);
    case 2: return -kernel_sin(r);
    default: return -kernel_cos(r);
  }
}

inline double cos(double x) {
  long long n = 0;
  const double r = reduce_half_pi(x, n);
  switch (n & 3) {
    case 0: return kernel_cos(r);
    case 1: return -kernel_sin(r);
    case 2: return -kernel_cos(r);
    default: return kernel_sin(r);
  }
}

inline double exp(double x) {
  if (x < -708.0) return 0.0;
  if (x > 709.0) return HUGE_VAL;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double P1 = 1.66666666666666019037e-01, P2 = -2.77777777770155933842e-03,
                   P3 = 6.61375632143793436117e-05, P4 = -1.65339022054652515390e-06,
                   P5 = 4.13813679705723846039e-08;
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double hi = x - k * kLn2Hi, lo = k * kLn2Lo;
  const double r = hi - lo;
  const double z = r * r;
  const double c = r - z * (P1 + z * (P2 + z * (P3 + z * (P4 + z * P5))));
  const double y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
  return std::ldexp(y, static_cast<int>(k));  // exact scaling by 2^k
}

// Natural logarithm for x > 0 (returns -inf for 0, NaN for negatives).
inline double log(double x) {
  if (!(x > 0.0)) return x == 0.0 ? -HUGE_VAL : std::nan("");
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m * 2^e, m in [0.5, 1): exact
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double f = m - 1.0;
  const double k = e;
  const double s = f / (2.0 + f);
  const double z = s * s, w = z * z;
  const double t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const double t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const double r = t2 + t1;
  const double hfsq = 0.5 * f * f;
  return k * kLn2Hi - ((hfsq - (s * (hfsq + r) + k * kLn2Lo)) - f);
}

// --- counter-based hashing -----------------------------------------------------------------

inline std::uint64_t mix64(std::uint64_t z) {  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline std::uint64_t hash(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }
inline std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return hash(hash(a, b), c);
}
inline std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  return hash(hash(a, b, c), d);
}

// Uniform in [0, 1) from the top 53 bits.
inline double uniform(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

// Two independent standard normal deviates from one key (Box-Muller).
inline void gaussian_pair(std::uint64_t key, double& g0, double& g1) {
  const double u1 = 1.0 - uniform(mix64(key));  // (0, 1]: log stays finite
  const double u2 = uniform(mix64(key ^ 0x5851f42d4c957f2dULL));
  const double radius = std::sqrt(-2.0 * det::log(u1));
  const double angle = 2.0 * kPi * u2;
  g0 = radius * det::cos(angle);
  g1 = radius * det::sin(angle);
}

inline double gaussian(std::uint64_t key) {
  double g0 = 0, g1 = 0;
  gaussian_pair(key, g0, g1);
  return g0;
}

}  // namespace visionpipe::sim::det
