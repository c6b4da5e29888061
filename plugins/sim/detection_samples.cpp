// sim: synthetic detection samples (see detection_samples.hpp). Every distribution is written where
// it is drawn; "U(a, b)" is uniform, "p = x" a probability.
#include "detection_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include <visionpipe/error.hpp>

#include "detmath.hpp"

namespace visionpipe::sim::detection {

namespace {

// Physical size of the robot (the paper's 350 mm shell, share/scenes/cooperative_robots.yaml).
constexpr double kRobotRadiusM = 0.175;
// Objects are placed no farther than where the mean channel transmission exp(-a d) falls to this
// value, so every robot in the truth is still faintly visible (hazy water would hide it).
constexpr double kMinTargetTransmission = 0.25;

// --- random numbers: a counter over one hashed key per sample --------------------------------------
// Each draw is its own statement: the arguments of one call are evaluated in an unspecified order
// (gcc right to left, clang left to right), so two draws in one call gave other samples for one
// seed under each compiler. Where a call took several, they are drawn last argument first, gcc's
// order, so that the samples, and the figures measured on them, stay what they were.

class Rng {
 public:
  explicit Rng(std::uint64_t key) : key_(key) {}
  double uniform() { return det::uniform(det::hash(key_, counter_++)); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) {  // inclusive
    const int v = lo + static_cast<int>(uniform() * (hi - lo + 1));
    return std::min(v, hi);
  }
  bool chance(double p) { return uniform() < p; }
  std::uint64_t key() { return det::hash(key_, counter_++, 0x7e57ULL); }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

// --- value noise (lattice hash, smoothstep interpolation) ----------------------------------------

double lattice2(std::uint64_t seed, double ix, double iy) {
  return det::uniform(det::hash(seed, static_cast<std::uint64_t>(static_cast<std::int64_t>(ix)),
                                static_cast<std::uint64_t>(static_cast<std::int64_t>(iy))));
}

double noise2(std::uint64_t seed, double x, double y) {
  const double ix = std::floor(x), iy = std::floor(y);
  const double fx = x - ix, fy = y - iy;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = lattice2(seed, ix, iy), b = lattice2(seed, ix + 1, iy);
  const double c = lattice2(seed, ix, iy + 1), d = lattice2(seed, ix + 1, iy + 1);
  const double top = a + (b - a) * sx, bottom = c + (d - c) * sx;
  return top + (bottom - top) * sy;
}

double fbm2(std::uint64_t seed, double x, double y, int octaves) {
  double sum = 0, amplitude = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * noise2(seed + static_cast<std::uint64_t>(o), x, y);
    norm += amplitude;
    x *= 2.03;
    y *= 2.03;
    amplitude *= 0.5;
  }
  return sum / norm;
}

double noise3(std::uint64_t seed, double x, double y, double z) {
  const double ix = std::floor(x), iy = std::floor(y), iz = std::floor(z);
  const double fx = x - ix, fy = y - iy, fz = z - iz;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy), sz = fz * fz * (3 - 2 * fz);
  auto at = [&](double dx, double dy, double dz) {
    return det::uniform(det::hash(seed, static_cast<std::uint64_t>(static_cast<std::int64_t>(ix + dx)),
                                  static_cast<std::uint64_t>(static_cast<std::int64_t>(iy + dy)),
                                  static_cast<std::uint64_t>(static_cast<std::int64_t>(iz + dz))));
  };
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(at(0, 0, 0), at(1, 0, 0), sx), x10 = lerp(at(0, 1, 0), at(1, 1, 0), sx);
  const double x01 = lerp(at(0, 0, 1), at(1, 0, 1), sx), x11 = lerp(at(0, 1, 1), at(1, 1, 1), sx);
  return lerp(lerp(x00, x10, sy), lerp(x01, x11, sy), sz);
}

// --- colour ----------------------------------------------------------------------------------------

using Rgb = cv::Vec3d;  // linear-ish [0, 1], r, g, b

Rgb hsv(double hue_deg, double s, double v) {
  double h = std::fmod(hue_deg, 360.0);
  if (h < 0) h += 360.0;
  const double c = v * s, hp = h / 60.0;
  const double x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1));
  Rgb rgb;
  if (hp < 1) rgb = {c, x, 0};
  else if (hp < 2) rgb = {x, c, 0};
  else if (hp < 3) rgb = {0, c, x};
  else if (hp < 4) rgb = {0, x, c};
  else if (hp < 5) rgb = {x, 0, c};
  else rgb = {c, 0, x};
  const double m = v - c;
  return {rgb[0] + m, rgb[1] + m, rgb[2] + m};
}

Rgb from255(double r, double g, double b) { return {r / 255.0, g / 255.0, b / 255.0}; }

// --- the scene of one sample ----------------------------------------------------------------------

struct Mark {
  cv::Vec3d direction;  // object frame, unit
  double cos_half_angle = 1;
  Rgb color;
};

struct Capsule {
  cv::Point2d a, b;
  double radius = 0;
};

enum class Variant {
  kShell,
  kRoundGreyStone, kIrregularStone, kBrownStone,
  kBranchingCoral, kMassiveCoral,
  kSilverFish, kOrangeFish, kStripedFish, kDarkFish,
};

std::string_view variant_name(Variant v) {
  switch (v) {
    case Variant::kShell: return "shell";
    case Variant::kRoundGreyStone: return "round_grey";
    case Variant::kIrregularStone: return "irregular";
    case Variant::kBrownStone: return "brown";
    case Variant::kBranchingCoral: return "branching";
    case Variant::kMassiveCoral: return "massive";
    case Variant::kSilverFish: return "silver";
    case Variant::kOrangeFish: return "orange";
    case Variant::kStripedFish: return "striped";
    case Variant::kDarkFish: return "dark";
  }
  return "?";
}

struct Object {
  ObjectKind kind = ObjectKind::kRobot;
  Variant variant = Variant::kShell;
  cv::Point2d centre;       // px
  double radius_px = 1;     // local unit = radius_px pixels
  double distance_m = 1;
  double bound = 1;         // local units: nothing outside this radius
  double cos_angle = 1, sin_angle = 0;  // in-plane rotation (local -> view)
  double aspect = 1;        // stones, massive coral: y squeeze
  double flatness = 1;      // dome height / radius
  std::array<double, 6> harmonic_cos{}, harmonic_sin{};  // outline r(theta) = 1 + sum a_k cos(k theta + phi_k)
  cv::Matx33d rotation = cv::Matx33d::eye();  // robot: object -> view
  Rgb color, color2;
  std::vector<Mark> marks;
  std::vector<Capsule> capsules;
  double specular = 0, shininess = 20;
  double fish_height = 0.3;
  double stripe_frequency = 0;
  double bump = 0;
  std::uint64_t texture_seed = 0;
  double texture_scale = 3;
  double transmission[3] = {1, 1, 1};  // exp(-a d) at the object's distance, per channel
};

struct Hit {
  cv::Vec3d normal;  // view frame: x right, y down, z towards the camera
  Rgb albedo;
  double specular = 0, shininess = 20;
};

struct Camera {
  double f = 600, cx = 320, cy = 240;
  double cos_pitch = 1, sin_pitch = 0;  // pitch > 0 looks up
  bool floor = false;
  double floor_depth_m = 1;             // floor below the camera
  double floor_scale_m = 0.2;           // sand texture feature size
  Rgb sand;
  std::uint64_t floor_seed = 0;
};

struct Lighting {
  cv::Vec3d direction;  // view frame, unit, towards the light (from above)
  cv::Vec3d half;       // Blinn half vector with the view direction (0, 0, 1)
  double ambient = 0.4, diffuse = 0.6, intensity = 1;
  double floor_irradiance = 0.9;
};

struct Medium {
  double attenuation[3]{};  // r, g, b, 1/m
  Rgb veil;
};

struct SceneOfSample {
  Camera camera;
  Lighting light;
  Medium medium;
  std::vector<Object> objects;      // output order (truth)
  std::vector<int> front_to_back;   // evaluation order
};

// Local (unit) coordinates of a view point in the object's rotated frame.
inline void to_local(const Object& o, double x, double y, double& lx, double& ly) {
  const double dx = (x - o.centre.x) / o.radius_px, dy = (y - o.centre.y) / o.radius_px;
  lx = o.cos_angle * dx + o.sin_angle * dy;
  ly = -o.sin_angle * dx + o.cos_angle * dy;
}

inline cv::Vec3d local_normal_to_view(const Object& o, double nx, double ny, double nz) {
  const cv::Vec3d n(o.cos_angle * nx - o.sin_angle * ny, o.sin_angle * nx + o.cos_angle * ny, nz);
  return n / std::sqrt(n.dot(n));
}

// r(theta) of a harmonic outline, from the direction (c, s) = (cos theta, sin theta).
inline double outline_radius(const Object& o, double c, double s) {
  double r = 1, ck = c, sk = s;  // cos/sin of k*theta by complex multiplication
  for (int k = 2; k < 6; ++k) {
    const double c2 = ck * c - sk * s, s2 = sk * c + ck * s;
    ck = c2;
    sk = s2;
    r += o.harmonic_cos[k] * ck - o.harmonic_sin[k] * sk;
  }
  return r;
}

bool hit_robot(const Object& o, double lx, double ly, Hit* out) {
  const double rho2 = lx * lx + ly * ly;
  if (rho2 >= 1) return false;
  if (!out) return true;
  const cv::Vec3d n(lx, ly, std::sqrt(1 - rho2));
  const cv::Vec3d p = o.rotation.t() * n;  // surface point in the object frame (unit sphere)
  Rgb albedo = o.color * (0.94 + 0.12 * noise3(o.texture_seed, p[0] * 4 + 8, p[1] * 4 + 8, p[2] * 4 + 8));
  if (p[2] < 0) albedo = albedo * 0.93;  // the two quarter shells below the upper hull
  for (const Mark& m : o.marks)
    if (p.dot(m.direction) > m.cos_half_angle) albedo = m.color;
  // Seams: the middle plate between upper hull and lower shells, and between the two lower shells.
  if (std::fabs(p[2]) < 0.022 || (p[2] < 0 && std::fabs(p[1]) < 0.014)) albedo = o.color2;
  out->normal = n;
  out->albedo = albedo;
  out->specular = o.specular;
  out->shininess = o.shininess;
  return true;
}

// Dome with a harmonic outline (stones, massive coral).
bool hit_dome(const Object& o, double lx, double ly, Hit* out) {
  const double qy = ly / o.aspect;
  const double rho2 = lx * lx + qy * qy;
  if (rho2 >= o.bound * o.bound) return false;
  if (o.variant == Variant::kMassiveCoral && ly > 0.62 * o.aspect) return false;  // flat base
  const double rho = std::sqrt(rho2);
  const double c = rho > 1e-12 ? lx / rho : 1, s = rho > 1e-12 ? qy / rho : 0;
  const double sr = rho / outline_radius(o, c, s);
  if (sr >= 1) return false;
  if (!out) return true;
  const double h = std::sqrt(1 - sr * sr);
  double nx = o.flatness * sr * c, ny = o.flatness * sr * s, nz = h;
  const double e = 0.02;
  const double ts = o.texture_scale;
  // Bumps: the gradient of a noise height field tilts the normal.
  const double h0 = fbm2(o.texture_seed, lx * ts, ly * ts, 3);
  const double gx = fbm2(o.texture_seed, (lx + e) * ts, ly * ts, 3) - h0;
  const double gy = fbm2(o.texture_seed, lx * ts, (ly + e) * ts, 3) - h0;
  nx -= o.bump * gx / (e * ts) * 0.15;
  ny -= o.bump * gy / (e * ts) * 0.15;
  double shade = 0.72 + 0.56 * fbm2(o.texture_seed + 17, lx * ts * 2.2, ly * ts * 2.2, 3);
  if (o.variant == Variant::kMassiveCoral) {
    // Meandering grooves of a brain coral.
    const double v = 7 * fbm2(o.texture_seed + 29, lx * 2.5 + 3, ly * 2.5 + 3, 2);
    const double groove = std::fabs(v - std::floor(v) - 0.5);
    if (groove < 0.14) shade *= 0.55;
  }
  out->normal = local_normal_to_view(o, nx, ny, nz);
  out->albedo = o.color * shade;
  out->specular = o.specular;
  out->shininess = o.shininess;
  return true;
}

bool hit_branching_coral(const Object& o, double lx, double ly, Hit* out) {
  if (lx * lx + ly * ly >= o.bound * o.bound) return false;
  double best = 1;
  cv::Point2d best_perp;
  const cv::Point2d p(lx, ly);
  for (const Capsule& cap : o.capsules) {
    const cv::Point2d ab = cap.b - cap.a, ap = p - cap.a;
    const double len2 = ab.dot(ab);
    double t = len2 > 0 ? ap.dot(ab) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const cv::Point2d q = ap - t * ab;
    const double w2 = q.dot(q) / (cap.radius * cap.radius);
    if (w2 < best * best) {
      best = std::sqrt(w2);
      best_perp = q * (1.0 / cap.radius);
    }
  }
  if (best >= 1) return false;
  if (!out) return true;
  const double polyps = noise2(o.texture_seed, lx * 22, ly * 22);
  out->normal = local_normal_to_view(o, best_perp.x, best_perp.y, std::sqrt(1 - best * best));
  out->albedo = o.color * (0.7 + 0.45 * polyps);
  out->specular = o.specular;
  out->shininess = o.shininess;
  return true;
}

bool hit_fish(const Object& o, double lx, double ly, Hit* out) {
  if (lx * lx + ly * ly >= o.bound * o.bound) return false;
  const double hmax = o.fish_height;
  auto body_half_height = [&](double x) {
    const double q = 1 - x * x;
    return q > 0 ? hmax * std::sqrt(q) * (1 + 0.18 * x) : 0.0;
  };
  const double h = std::max(body_half_height(lx), (lx > -1.02 && lx < -0.75) ? 0.07 * hmax / 0.3 : 0.0);
  Rgb albedo;
  cv::Vec3d n(0, 0, 1);
  bool fin = false;
  if (lx > -1.02 && lx < 1 && std::fabs(ly) < h) {
    const double w = ly / h;
    n = local_normal_to_view(o, 0, w, std::sqrt(std::max(1e-6, 1 - w * w)));
    // Countershading: darker back (ly < 0), lighter belly.
    const double t = 0.5 + 0.5 * w;
    albedo = o.color2 * (1 - t) + o.color * t;
    if (o.stripe_frequency > 0) {
      const double band = lx * o.stripe_frequency;
      if (band - std::floor(band) < 0.28) albedo = albedo * 0.3;
    }
    // Eye.
    const double ex = lx - 0.7, ey = ly + 0.2 * hmax;
    const double e2 = ex * ex + ey * ey;
    if (e2 < 0.055 * 0.055) albedo = Rgb(0.03, 0.03, 0.03);
    else if (e2 < 0.085 * 0.085) albedo = Rgb(0.85, 0.8, 0.6);
    // Gill line.
    if (std::fabs(lx - 0.5 - 0.08 * w * w) < 0.018) albedo = albedo * 0.6;
  } else if (lx <= -0.95 && lx > -1.5) {
    const double t = (-0.95 - lx) / 0.55;  // 0 at the peduncle, 1 at the tail's end
    const double spread = 0.06 + t * hmax * 1.15;
    const bool fork = t > 0.55 && std::fabs(ly) < (t - 0.55) * hmax * 1.6;
    if (std::fabs(ly) >= spread || fork) return false;
    fin = true;
  } else if (lx > -0.4 && lx < 0.3) {
    const double u = (lx + 0.05) / 0.35;
    const double top = -body_half_height(lx);
    const double fin_height = 0.55 * hmax * std::max(0.0, 1 - u * u);
    if (!(ly < top && ly > top - fin_height)) return false;
    fin = true;
  } else {
    return false;
  }
  if (!out) return true;
  if (fin) {
    albedo = o.color2 * 0.8;
    n = local_normal_to_view(o, 0, -0.3, 0.95);
  }
  out->normal = n;
  out->albedo = albedo;
  out->specular = fin ? 0.05 : o.specular;
  out->shininess = o.shininess;
  return true;
}

bool hit(const Object& o, double x, double y, Hit* out) {
  const double dx = x - o.centre.x, dy = y - o.centre.y;
  const double b = o.bound * o.radius_px;
  if (dx * dx + dy * dy >= b * b) return false;
  double lx = 0, ly = 0;
  to_local(o, x, y, lx, ly);
  switch (o.kind) {
    case ObjectKind::kRobot: return hit_robot(o, lx, ly, out);
    case ObjectKind::kStone: return hit_dome(o, lx, ly, out);
    case ObjectKind::kCoral:
      return o.variant == Variant::kMassiveCoral ? hit_dome(o, lx, ly, out) : hit_branching_coral(o, lx, ly, out);
    case ObjectKind::kFish: return hit_fish(o, lx, ly, out);
  }
  return false;
}

// Crops come in blocks of kLabelBlock consecutive indices holding round(p B (b+1)) - round(p B b)
// positives (so any prefix of whole blocks has the exact fraction, rounded), at positions of the block
// chosen by a seeded shuffle: the label is still a function of (seed, index) alone.
constexpr std::uint64_t kLabelBlock = 20;

bool is_positive_crop(std::uint64_t seed, std::uint64_t index, double fraction) {
  const std::uint64_t block = index / kLabelBlock, slot = index % kLabelBlock;
  const auto positives_before = [&](std::uint64_t blocks) {
    return static_cast<std::uint64_t>(std::floor(fraction * static_cast<double>(kLabelBlock * blocks) + 0.5));
  };
  const std::uint64_t positives = positives_before(block + 1) - positives_before(block);
  auto key = [&](std::uint64_t j) { return det::hash(seed, block, j, 0x1abe1ULL); };
  const std::uint64_t mine = key(slot);
  std::uint64_t rank = 0;
  for (std::uint64_t j = 0; j < kLabelBlock; ++j) {
    const std::uint64_t other = key(j);
    rank += other < mine || (other == mine && j < slot);
  }
  return rank < positives;
}

// --- building objects -----------------------------------------------------------------------------

cv::Matx33d rotation_zyx(double yaw, double pitch, double roll) {
  const double cy = det::cos(yaw), sy = det::sin(yaw), cp = det::cos(pitch), sp = det::sin(pitch);
  const double cr = det::cos(roll), sr = det::sin(roll);
  const cv::Matx33d rz(cy, -sy, 0, sy, cy, 0, 0, 0, 1);
  const cv::Matx33d ry(cp, 0, sp, 0, 1, 0, -sp, 0, cp);
  const cv::Matx33d rx(1, 0, 0, 0, cr, -sr, 0, sr, cr);
  return rz * ry * rx;
}

constexpr double kDeg = det::kPi / 180.0;

void set_angle(Object& o, double angle) {
  o.cos_angle = det::cos(angle);
  o.sin_angle = det::sin(angle);
}

Rgb jitter(Rng& rng, Rgb c, double amount) {
  for (int i = 0; i < 3; ++i) c[i] = std::clamp(c[i] + rng.uniform(-amount, amount), 0.0, 1.0);
  return c;
}

// The robot: a white-ish plastic shell (the paper's TASR, the cooperative_robots scene) with four
// coloured caps (red front, green left, blue right, yellow top) and dark seams, seen from any side.
// A wavy outline: harmonics 2..5 with random amplitudes falling as 1/(k-1) and random phases, and
// the radius bound they give (stones and coral heads alike; the same draws in the same order).
void add_random_harmonics(Rng& rng, double amplitude, Object& o) {
  double sum = 0;
  for (int k = 2; k < 6; ++k) {
    const double a = amplitude * rng.uniform(0.3, 1.0) / (k - 1);
    const double phase = rng.uniform(0, 360) * kDeg;
    o.harmonic_cos[k] = a * det::cos(phase);
    o.harmonic_sin[k] = a * det::sin(phase);
    sum += a;
  }
  o.bound = 1 + sum + 1e-6;
}

Object make_robot(Rng& rng) {
  Object o;
  o.kind = ObjectKind::kRobot;
  o.variant = Variant::kShell;
  // Shell: grey level U(0.78, 0.95), tint +-0.03 per channel.
  const double v = rng.uniform(0.78, 0.95);
  o.color = jitter(rng, Rgb(v, v, v * 0.98), 0.03);
  o.color2 = Rgb(0.16, 0.16, 0.18) * rng.uniform(0.8, 1.2);
  // Caps: base colours +-0.08 per channel, half-angle U(16, 26) deg each.
  const std::array<cv::Vec3d, 4> directions{cv::Vec3d(1, 0, 0), cv::Vec3d(0, 1, 0), cv::Vec3d(0, -1, 0), cv::Vec3d(0, 0, 1)};
  const std::array<Rgb, 4> colors{from255(220, 30, 30), from255(30, 180, 60), from255(30, 60, 220), from255(240, 220, 30)};
  for (size_t i = 0; i < directions.size(); ++i)
    o.marks.push_back({directions[i], det::cos(rng.uniform(16, 26) * kDeg), jitter(rng, colors[i], 0.08)});
  // Viewpoint: yaw U(0, 360), pitch U(-60, 60), roll U(-20, 20) deg (object -> view, view z to camera).
  // Upright and facing the camera at zero angles: body x (forward) -> view +z, body z (up) -> view -y.
  const cv::Matx33d view_from_body(0, -1, 0, 0, 0, -1, 1, 0, 0);
  const double roll = rng.uniform(-20, 20) * kDeg;
  const double pitch = rng.uniform(-60, 60) * kDeg;
  const double yaw = rng.uniform(0, 360) * kDeg;
  o.rotation = view_from_body * rotation_zyx(yaw, pitch, roll);
  o.specular = rng.uniform(0.25, 0.45);
  o.shininess = rng.uniform(25, 60);
  o.texture_seed = rng.key();
  o.bound = 1;
  return o;
}

Object make_stone(Rng& rng) {
  Object o;
  o.kind = ObjectKind::kStone;
  // Variants: round grey p = 0.4 (the shape twins of the shell), irregular grey p = 0.35, brown p = 0.25.
  const double pick = rng.uniform();
  o.variant = pick < 0.4 ? Variant::kRoundGreyStone : pick < 0.75 ? Variant::kIrregularStone : Variant::kBrownStone;
  double amplitude = 0;
  if (o.variant == Variant::kRoundGreyStone) {
    amplitude = rng.uniform(0.0, 0.035);  // outline harmonics
    o.aspect = rng.uniform(0.88, 1.0);
    const double v = rng.uniform(0.5, 0.85);  // as bright as the shell at the top end
    o.color = jitter(rng, Rgb(v, v, v), 0.04);
    o.bump = rng.uniform(0.1, 0.4);
    o.specular = rng.uniform(0.05, 0.3);  // wet stones shine a little
  } else if (o.variant == Variant::kIrregularStone) {
    amplitude = rng.uniform(0.04, 0.12);
    o.aspect = rng.uniform(0.55, 0.9);
    const double v = rng.uniform(0.25, 0.65);
    o.color = jitter(rng, Rgb(v, v, v * 1.02), 0.05);
    o.bump = rng.uniform(0.4, 1.0);
    o.specular = rng.uniform(0.0, 0.15);
  } else {
    amplitude = rng.uniform(0.02, 0.1);
    o.aspect = rng.uniform(0.6, 0.95);
    const double value = rng.uniform(0.35, 0.75);
    const double saturation = rng.uniform(0.2, 0.5);
    o.color = hsv(rng.uniform(15, 40), saturation, value);
    o.bump = rng.uniform(0.3, 0.8);
    o.specular = rng.uniform(0.0, 0.15);
  }
  add_random_harmonics(rng, amplitude, o);
  o.flatness = rng.uniform(0.6, 1.0);
  o.shininess = 15;
  o.texture_scale = rng.uniform(2, 5);
  o.texture_seed = rng.key();
  set_angle(o, rng.uniform(0, 360) * kDeg);
  return o;
}

void grow_branch(Rng& rng, std::vector<Capsule>& out, cv::Point2d start, double angle, double length,
                 double radius, int depth) {
  const cv::Point2d end = start + cv::Point2d(det::sin(angle), -det::cos(angle)) * length;
  out.push_back({start, end, radius});
  if (depth == 0) return;
  const int children = rng.integer(2, 3);
  for (int c = 0; c < children; ++c) {
    const double spread = (children == 2 ? (c == 0 ? -1.0 : 1.0) : (c - 1.0)) * rng.uniform(0.3, 0.65);
    grow_branch(rng, out, end, angle + spread, length * rng.uniform(0.6, 0.82), radius * 0.72, depth - 1);
  }
}

Object make_coral(Rng& rng) {
  Object o;
  o.kind = ObjectKind::kCoral;
  // Variants: branching p = 0.55, massive (brain-like dome) p = 0.45.
  o.variant = rng.chance(0.55) ? Variant::kBranchingCoral : Variant::kMassiveCoral;
  // Colours: orange, pink, purple, red, yellow, cream, brown, olive, each p = 1/8; saturation and
  // value per hue family. Several overlap the robot's cap colours on purpose: colour alone is not
  // enough to tell a robot.
  struct Family { double hue, s_lo, s_hi, v_lo, v_hi; };
  constexpr std::array<Family, 8> families{{{25, 0.6, 0.9, 0.7, 0.95}, {335, 0.35, 0.7, 0.7, 0.95},
                                            {280, 0.35, 0.7, 0.45, 0.8}, {5, 0.6, 0.9, 0.55, 0.85},
                                            {50, 0.55, 0.9, 0.7, 0.95}, {40, 0.12, 0.3, 0.75, 0.95},
                                            {25, 0.35, 0.6, 0.35, 0.6}, {75, 0.3, 0.6, 0.4, 0.7}}};
  const Family& fam = families[static_cast<size_t>(rng.integer(0, 7))];
  const double value = rng.uniform(fam.v_lo, fam.v_hi);
  const double saturation = rng.uniform(fam.s_lo, fam.s_hi);
  o.color = hsv(fam.hue + rng.uniform(-10, 10), saturation, value);
  o.texture_seed = rng.key();
  o.shininess = 10;
  o.specular = rng.uniform(0.0, 0.1);
  if (o.variant == Variant::kBranchingCoral) {
    // Trunk up from the base, 2-3 children per node, depth 3-4, each child 0.6-0.82 as long and 0.72
    // as thick, spread 0.3-0.65 rad; then scaled so the larger half-extent is 1 local unit.
    std::vector<Capsule> caps;
    const int depth = rng.integer(3, 4);
    const double radius = rng.uniform(0.09, 0.15);
    grow_branch(rng, caps, {0, 0}, rng.uniform(-0.2, 0.2), 0.55, radius, depth);
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Capsule& c : caps) {
      x0 = std::min({x0, c.a.x - c.radius, c.b.x - c.radius});
      x1 = std::max({x1, c.a.x + c.radius, c.b.x + c.radius});
      y0 = std::min({y0, c.a.y - c.radius, c.b.y - c.radius});
      y1 = std::max({y1, c.a.y + c.radius, c.b.y + c.radius});
    }
    const cv::Point2d mid((x0 + x1) / 2, (y0 + y1) / 2);
    const double half = std::max(x1 - x0, y1 - y0) / 2;
    for (Capsule& c : caps) {
      c.a = (c.a - mid) * (1.0 / half);
      c.b = (c.b - mid) * (1.0 / half);
      c.radius /= half;
    }
    o.capsules = std::move(caps);
    o.bound = 1.4143;  // the unit square's corners
    set_angle(o, rng.uniform(-20, 20) * kDeg);
  } else {
    const double amplitude = rng.uniform(0.03, 0.09);
    add_random_harmonics(rng, amplitude, o);
    o.aspect = rng.uniform(0.6, 0.92);
    o.flatness = rng.uniform(0.7, 1.0);
    o.bump = rng.uniform(0.3, 0.7);
    o.texture_scale = rng.uniform(3, 6);
    set_angle(o, rng.uniform(-15, 15) * kDeg);
  }
  return o;
}

Object make_fish(Rng& rng) {
  Object o;
  o.kind = ObjectKind::kFish;
  // Variants: silver p = 0.35, orange/gold p = 0.25, striped p = 0.2, dark p = 0.2.
  const double pick = rng.uniform();
  o.variant = pick < 0.35 ? Variant::kSilverFish : pick < 0.6 ? Variant::kOrangeFish
              : pick < 0.8 ? Variant::kStripedFish : Variant::kDarkFish;
  switch (o.variant) {
    case Variant::kSilverFish:
      o.color = jitter(rng, Rgb(0.85, 0.87, 0.88), 0.05);  // belly
      o.color2 = jitter(rng, Rgb(0.35, 0.42, 0.5), 0.06);  // back
      o.specular = rng.uniform(0.4, 0.7);
      break;
    case Variant::kOrangeFish: {
      const double hue = rng.uniform(18, 50);
      const double value = rng.uniform(0.8, 0.98);
      o.color = hsv(hue, rng.uniform(0.6, 0.85), value);
      const double value2 = rng.uniform(0.55, 0.8);
      o.color2 = hsv(hue - 5, rng.uniform(0.75, 0.95), value2);
      o.specular = rng.uniform(0.2, 0.45);
      break;
    }
    case Variant::kStripedFish: {
      const double value = rng.uniform(0.8, 0.98);
      const double saturation = rng.uniform(0.1, 0.7);
      o.color = hsv(rng.uniform(40, 60), saturation, value);
      o.color2 = o.color * 0.8;
      o.stripe_frequency = rng.uniform(1.5, 3.0);
      o.specular = rng.uniform(0.2, 0.45);
      break;
    }
    default: {
      const double value = rng.uniform(0.3, 0.5);
      const double saturation = rng.uniform(0.05, 0.3);
      o.color = hsv(rng.uniform(20, 220), saturation, value);
      o.color2 = o.color * 0.6;
      o.specular = rng.uniform(0.1, 0.3);
      break;
    }
  }
  o.fish_height = rng.uniform(0.22, 0.4);  // half height / half length
  o.shininess = 30;
  o.bound = 1.55;
  // Swimming direction: left or right (p = 0.5), tilted U(-35, 35) deg.
  const double tilt = rng.uniform(-35, 35) * kDeg;
  set_angle(o, rng.chance(0.5) ? tilt : det::kPi + tilt);
  o.texture_seed = rng.key();
  return o;
}

// Physical size (m) of an object's local unit: the robot's radius, else U(lo, hi) per kind.
double physical_unit_m(Rng& rng, ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kRobot: return kRobotRadiusM;
    case ObjectKind::kStone: return rng.uniform(0.05, 0.3);
    case ObjectKind::kCoral: return rng.uniform(0.08, 0.35);
    case ObjectKind::kFish: return rng.uniform(0.05, 0.3);  // half length
  }
  return 0.1;
}

Object make_object(Rng& rng, ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kRobot: return make_robot(rng);
    case ObjectKind::kStone: return make_stone(rng);
    case ObjectKind::kCoral: return make_coral(rng);
    case ObjectKind::kFish: return make_fish(rng);
  }
  return make_robot(rng);
}

ObjectKind kind_of(NegativeKind k) {
  switch (k) {
    case NegativeKind::kStone: return ObjectKind::kStone;
    case NegativeKind::kCoral: return ObjectKind::kCoral;
    default: return ObjectKind::kFish;
  }
}

// Water, light and floor of one sample.
void draw_environment(Rng& rng, Water water, SceneOfSample& s) {
  const WaterModel& m = water_model(water);
  // Attenuation: the condition's coefficients x U(0.75, 1.3) overall x U(0.9, 1.1) per channel.
  const double overall = rng.uniform(0.75, 1.3);
  for (int c = 0; c < 3; ++c) s.medium.attenuation[c] = m.attenuation[c] * overall * rng.uniform(0.9, 1.1);
  // Veil: the condition's colour x U(0.8, 1.2) overall x U(0.93, 1.07) per channel.
  const double brightness = rng.uniform(0.8, 1.2);
  for (int c = 0; c < 3; ++c) s.medium.veil[c] = std::min(1.0, m.veil[c] * brightness * rng.uniform(0.93, 1.07));
  // Light from above: direction (U(-0.5, 0.5), -1, U(0.3, 0.8)) in the view frame, ambient U(0.3, 0.45),
  // intensity U(0.85, 1.15).
  const double light_z = rng.uniform(0.3, 0.8);
  cv::Vec3d l(rng.uniform(-0.5, 0.5), -1, light_z);
  s.light.direction = l / std::sqrt(l.dot(l));
  cv::Vec3d h = s.light.direction + cv::Vec3d(0, 0, 1);
  s.light.half = h / std::sqrt(h.dot(h));
  s.light.ambient = rng.uniform(0.3, 0.45);
  s.light.diffuse = 1 - s.light.ambient;
  s.light.intensity = rng.uniform(0.85, 1.15);
  s.light.floor_irradiance = s.light.ambient + s.light.diffuse * rng.uniform(0.7, 0.95);
  // Sand: hue U(30, 45) deg, saturation U(0.15, 0.35), value U(0.45, 0.75).
  const double sand_value = rng.uniform(0.45, 0.75);
  const double sand_saturation = rng.uniform(0.15, 0.35);
  s.camera.sand = hsv(rng.uniform(30, 45), sand_saturation, sand_value);
  s.camera.floor_scale_m = rng.uniform(0.08, 0.3);
  s.camera.floor_seed = rng.key();
}

void set_pitch(Camera& c, double pitch) {
  c.cos_pitch = det::cos(pitch);
  c.sin_pitch = det::sin(pitch);
}

// --- shading ---------------------------------------------------------------------------------------

struct Radiance {
  Rgb value;
  int object = -1;
};

// Veiling light along a ray with elevation sine `up`: brighter towards the surface.
inline Rgb veil_at(const Medium& m, double up) {
  const double g = std::clamp(0.85 + 0.4 * up, 0.6, 1.25);
  return m.veil * g;
}

inline Rgb through_water(const Medium& m, const Rgb& j, const Rgb& veil, double d) {
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    const double t = det::exp(-m.attenuation[c] * d);
    out[c] = j[c] * t + veil[c] * (1 - t);
  }
  return out;
}

Rgb shade_sample(const SceneOfSample& s, double x, double y) {
  const Camera& cam = s.camera;
  const double rx = (x - cam.cx) / cam.f, ry = (y - cam.cy) / cam.f;
  const double up = -ry * cam.cos_pitch + cam.sin_pitch;  // world-up component of the ray (x, y, 1)
  const double norm = std::sqrt(rx * rx + ry * ry + 1);
  const Rgb veil = veil_at(s.medium, up / norm);
  Hit h;
  for (int i : s.front_to_back) {
    const Object& o = s.objects[static_cast<size_t>(i)];
    if (!hit(o, x, y, &h)) continue;
    const double lambert = std::max(0.0, h.normal.dot(s.light.direction));
    double spec = 0;
    if (h.specular > 0 && lambert > 0) {
      const double nh = std::max(0.0, h.normal.dot(s.light.half));
      // pow via exp/log of detmath (deterministic everywhere).
      spec = nh > 1e-9 ? h.specular * det::exp(h.shininess * det::log(nh)) : 0.0;
    }
    const Rgb j = (h.albedo * (s.light.ambient + s.light.diffuse * lambert) + Rgb(spec, spec, spec)) * s.light.intensity;
    Rgb out;
    for (int c = 0; c < 3; ++c) out[c] = j[c] * o.transmission[c] + veil[c] * (1 - o.transmission[c]);
    return out;
  }
  if (cam.floor && up < 0) {
    const double t = cam.floor_depth_m / -up;  // along the unnormalised ray
    const double forward = ry * cam.sin_pitch + cam.cos_pitch;
    const double gx = rx * t / cam.floor_scale_m, gz = forward * t / cam.floor_scale_m;
    const double tex = fbm2(cam.floor_seed, gx, gz, 4);
    const double pebble = noise2(cam.floor_seed + 5, gx * 3.1, gz * 3.1);
    Rgb j = cam.sand * (0.7 + 0.6 * tex) * s.light.floor_irradiance * s.light.intensity;
    if (pebble > 0.84) j = j * 0.75;
    return through_water(s.medium, j, veil, t * norm);
  }
  return veil;
}

// Separable Gaussian blur of a CV_64FC3 image, replicated border; plain loops so the result is the
// same on every machine.
void blur(cv::Mat& image, double sigma) {
  if (sigma <= 0) return;
  const int radius = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> k(static_cast<size_t>(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += k[static_cast<size_t>(i + radius)] = det::exp(-0.5 * i * i / (sigma * sigma));
  for (double& v : k) v /= sum;
  cv::Mat tmp(image.size(), image.type());
  const int w = image.cols, hgt = image.rows;
  for (int y = 0; y < hgt; ++y) {
    const cv::Vec3d* in = image.ptr<cv::Vec3d>(y);
    cv::Vec3d* out = tmp.ptr<cv::Vec3d>(y);
    for (int x = 0; x < w; ++x) {
      cv::Vec3d acc(0, 0, 0);
      for (int i = -radius; i <= radius; ++i) acc += in[std::clamp(x + i, 0, w - 1)] * k[static_cast<size_t>(i + radius)];
      out[x] = acc;
    }
  }
  for (int y = 0; y < hgt; ++y) {
    cv::Vec3d* out = image.ptr<cv::Vec3d>(y);
    for (int x = 0; x < w; ++x) {
      cv::Vec3d acc(0, 0, 0);
      for (int i = -radius; i <= radius; ++i)
        acc += tmp.ptr<cv::Vec3d>(std::clamp(y + i, 0, hgt - 1))[x] * k[static_cast<size_t>(i + radius)];
      out[x] = acc;
    }
  }
}

}  // namespace

// --- names ----------------------------------------------------------------------------------------

namespace {

// One table per enum: the names in enum order, so name_of and *_from_name cannot disagree.
template <class E, size_t N>
using NameTable = std::array<std::pair<E, std::string_view>, N>;

constexpr NameTable<Water, 3> kWaterNames{{{Water::kClear, "clear"}, {Water::kStained, "stained"}, {Water::kHazy, "hazy"}}};
constexpr NameTable<ObjectKind, 4> kObjectNames{
    {{ObjectKind::kRobot, "robot"}, {ObjectKind::kStone, "stone"}, {ObjectKind::kCoral, "coral"}, {ObjectKind::kFish, "fish"}}};
constexpr NameTable<NegativeKind, 4> kNegativeNames{{{NegativeKind::kStone, "stone"},
                                                     {NegativeKind::kCoral, "coral"},
                                                     {NegativeKind::kFish, "fish"},
                                                     {NegativeKind::kBackground, "background"}}};

template <class E, size_t N>
std::string_view name_in(const NameTable<E, N>& table, E value) {
  for (const auto& [e, name] : table)
    if (e == value) return name;
  return "?";
}

// The value named `name`; otherwise throws "unknown <what> '<name>' (<plural>: <the names>)".
template <class E, size_t N>
E value_in(const NameTable<E, N>& table, std::string_view name, const char* what, const char* plural) {
  std::string list;
  for (const auto& [e, n] : table) {
    if (n == name) return e;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  VP_THROW("unknown " << what << " '" << name << "' (" << plural << ": " << list << ")");
}

}  // namespace

std::string_view name_of(Water w) { return name_in(kWaterNames, w); }
std::string_view name_of(ObjectKind k) { return name_in(kObjectNames, k); }
std::string_view name_of(NegativeKind k) { return name_in(kNegativeNames, k); }

Water water_from_name(std::string_view name) { return value_in(kWaterNames, name, "water condition", "conditions"); }

NegativeKind negative_from_name(std::string_view name) {
  return value_in(kNegativeNames, name, "negative kind", "kinds");
}

// Conditions. Clear: pool-like blue-green water, red absorbed most (a = 0.35/0.07/0.05 per m, the
// cooperative_robots scene's order of magnitude). Stained: tannin/algae water, blue absorbed most and
// an olive veil. Hazy: turbid, scattering water: high, nearly flat attenuation, a bright grey-green
// veil, forward-scatter blur and marine snow.
const WaterModel& water_model(Water w) {
  static const WaterModel clear{{0.35f, 0.07f, 0.05f}, {0.06f, 0.33f, 0.45f}, {1.5f, 3.0f}, {0.0f, 0.3f}, {0, 2}};
  static const WaterModel stained{{0.9f, 0.55f, 1.3f}, {0.32f, 0.38f, 0.17f}, {2.0f, 4.0f}, {0.2f, 0.6f}, {1, 6}};
  static const WaterModel hazy{{0.8f, 0.7f, 0.72f}, {0.5f, 0.6f, 0.56f}, {3.0f, 5.0f}, {0.6f, 1.2f}, {6, 20}};
  switch (w) {
    case Water::kClear: return clear;
    case Water::kStained: return stained;
    case Water::kHazy: return hazy;
  }
  return clear;
}

DetectionSampleGenerator::DetectionSampleGenerator(GeneratorConfig config) : config_(std::move(config)) {
  const GeneratorConfig& c = config_;
  if (c.waters.empty()) VP_THROW("detection samples: no water condition given");
  if (c.negatives.empty()) VP_THROW("detection samples: no negative kind given");
  if (!(c.min_distance_m > 0 && c.min_distance_m <= c.max_distance_m))
    VP_THROW("detection samples: distance range [" << c.min_distance_m << ", " << c.max_distance_m
                                                   << "] m must be positive and increasing");
  if (c.positive_fraction < 0 || c.positive_fraction > 1)
    VP_THROW("detection samples: positive_fraction " << c.positive_fraction << " is not in [0, 1]");
  if (c.crop_size < 8 || c.width < 32 || c.height < 32 || c.samples < 1)
    VP_THROW("detection samples: image too small or no samples per pixel");
}

RenderedSample DetectionSampleGenerator::render(std::uint64_t index) const {
  const GeneratorConfig& cfg = config_;
  Rng rng(det::hash(cfg.seed, index, 0xde7ec7ULL));
  RenderedSample out;
  SceneOfSample s;
  out.water = cfg.waters[static_cast<size_t>(rng.integer(0, static_cast<int>(cfg.waters.size()) - 1))];
  draw_environment(rng, out.water, s);
  const WaterModel& wm = water_model(out.water);
  const int width = cfg.frames ? cfg.width : cfg.crop_size;
  const int height = cfg.frames ? cfg.height : cfg.crop_size;
  // Floor: present with p = 0.7 (crops) / 0.8 (frames), U(0.3, 1.5) m below the camera.
  s.camera.floor = rng.chance(cfg.frames ? 0.8 : 0.7);
  s.camera.floor_depth_m = rng.uniform(0.3, 1.5);

  if (!cfg.frames) {
    // One object centred (+-8 % of the crop), apparent radius U(0.28, 0.46) x crop (diameter 56..92 %),
    // distance U(min, max) m. The virtual focal length follows from the object's physical size, so the
    // floor behind it is seen at the right scale.
    const double size = cfg.crop_size;
    out.positive = is_positive_crop(cfg.seed, index, cfg.positive_fraction);
    out.negative = cfg.negatives[static_cast<size_t>(rng.integer(0, static_cast<int>(cfg.negatives.size()) - 1))];
    // Distance U(min, far) m, far = max_distance_m or, when nearer, where the mean transmission falls to
    // kMinTargetTransmission (a hazy crop at 3 m would show nothing at all).
    const double mean_a = (s.medium.attenuation[0] + s.medium.attenuation[1] + s.medium.attenuation[2]) / 3;
    const double far_m = std::max(cfg.min_distance_m, std::min(cfg.max_distance_m, -det::log(kMinTargetTransmission) / mean_a));
    const double distance = rng.uniform(cfg.min_distance_m, far_m);
    const double radius = rng.uniform(0.28, 0.46) * size;
    const double centre_y = size / 2 + rng.uniform(-0.08, 0.08) * size;
    const cv::Point2d centre(size / 2 + rng.uniform(-0.08, 0.08) * size, centre_y);
    double unit_m = 0.2;
    if (out.positive || out.negative != NegativeKind::kBackground) {
      const ObjectKind kind = out.positive ? ObjectKind::kRobot : kind_of(out.negative);
      unit_m = physical_unit_m(rng, kind);
      Object o = make_object(rng, kind);
      o.centre = centre;
      o.radius_px = radius;
      o.distance_m = distance;
      s.objects.push_back(std::move(o));
      s.front_to_back.push_back(0);
    }
    s.camera.f = radius * distance / unit_m;
    // The crop's centre seen U(-25, 10) deg from the horizontal.
    set_pitch(s.camera, rng.uniform(-25, 10) * kDeg);
    s.camera.cx = size / 2;
    s.camera.cy = size / 2;
    double t = 0;
    for (int c = 0; c < 3; ++c) t += det::exp(-s.medium.attenuation[c] * distance);
    out.mean_transmission = t / 3;
  } else {
    // Camera: f U(500, 700) px (the paper's colour camera: 652), principal point +-10 px off centre,
    // pitch U(-20, 8) deg.
    s.camera.f = rng.uniform(500, 700);
    s.camera.cx = width / 2.0 + rng.uniform(-10, 10);
    s.camera.cy = height / 2.0 + rng.uniform(-10, 10);
    set_pitch(s.camera, rng.uniform(-20, 8) * kDeg);
    const double short_side = std::min(width, height);
    // Robots: 0..max_targets, wholly inside the frame, not overlapping each other, apparent radius at
    // most 0.4 x the short side, no farther than where the mean transmission is kMinTargetTransmission.
    const double mean_a = (s.medium.attenuation[0] + s.medium.attenuation[1] + s.medium.attenuation[2]) / 3;
    const double visible_m = -det::log(kMinTargetTransmission) / mean_a;
    const double near_m = std::max(cfg.min_distance_m, s.camera.f * kRobotRadiusM / (0.4 * short_side));
    const double far_m = std::max(near_m, std::min(cfg.max_distance_m, visible_m));
    const int targets = rng.integer(0, cfg.max_targets);
    for (int t = 0; t < targets; ++t) {
      for (int attempt = 0; attempt < 30; ++attempt) {
        const double d = rng.uniform(near_m, far_m);
        const double r = s.camera.f * kRobotRadiusM / d;
        const double cy = rng.uniform(r + 1, height - r - 1);
        const cv::Point2d c(rng.uniform(r + 1, width - r - 1), cy);
        bool clash = r + 1 > width - r - 1 || r + 1 > height - r - 1;
        for (const Object& o : s.objects) clash = clash || cv::norm(o.centre - c) < o.radius_px + r + 2;
        if (clash) continue;
        Object o = make_robot(rng);
        o.centre = c;
        o.radius_px = r;
        o.distance_m = d;
        s.objects.push_back(std::move(o));
        break;
      }
    }
    const size_t robots = s.objects.size();
    // Distractors: 0..max_distractors of the non-background negative kinds, centre anywhere in the
    // frame (may be cut by the border), distance U(min, max) m, never overlapping a robot (so every
    // robot is whole and its box is its silhouette); they may overlap each other.
    std::vector<NegativeKind> kinds;
    for (NegativeKind k : cfg.negatives)
      if (k != NegativeKind::kBackground) kinds.push_back(k);
    const int distractors = kinds.empty() ? 0 : rng.integer(0, cfg.max_distractors);
    for (int i = 0; i < distractors; ++i) {
      const ObjectKind kind = kind_of(kinds[static_cast<size_t>(rng.integer(0, static_cast<int>(kinds.size()) - 1))]);
      Object o = make_object(rng, kind);
      const double unit_m = physical_unit_m(rng, kind);
      for (int attempt = 0; attempt < 30; ++attempt) {
        const double d = rng.uniform(cfg.min_distance_m, cfg.max_distance_m);
        const double r = std::min(s.camera.f * unit_m / d, 0.45 * short_side);
        const double cy = rng.uniform(0, height);
        const cv::Point2d c(rng.uniform(0, width), cy);
        bool clash = false;
        for (size_t k = 0; k < robots; ++k)
          clash = clash || cv::norm(s.objects[k].centre - c) < s.objects[k].radius_px + r * o.bound + 2;
        if (clash) continue;
        o.centre = c;
        o.radius_px = r;
        o.distance_m = d;
        s.objects.push_back(std::move(o));
        break;
      }
    }
    for (size_t i = 0; i < s.objects.size(); ++i) s.front_to_back.push_back(static_cast<int>(i));
    std::stable_sort(s.front_to_back.begin(), s.front_to_back.end(), [&](int a, int b) {
      return s.objects[static_cast<size_t>(a)].distance_m < s.objects[static_cast<size_t>(b)].distance_m;
    });
  }

  // Post-processing draws (before rendering, so they do not depend on pixel order).
  const double blur_sigma = rng.uniform(wm.blur_sigma[0], wm.blur_sigma[1]);
  const double noise_sigma = rng.uniform(wm.noise_sigma[0], wm.noise_sigma[1]);
  const double gain = rng.uniform(0.85, 1.15);  // exposure
  const std::uint64_t noise_key = rng.key();
  struct Particle { double x, y, radius, brightness; };
  std::vector<Particle> snow;
  const int snow_count = static_cast<int>(std::lround(rng.uniform(wm.snow[0], wm.snow[1]) * width * height / 1e4));
  for (int i = 0; i < snow_count; ++i)
    snow.push_back({rng.uniform(0, width), rng.uniform(0, height), rng.uniform(0.4, 1.3), rng.uniform(0.08, 0.3)});

  for (Object& o : s.objects)
    for (int c = 0; c < 3; ++c) o.transmission[c] = det::exp(-s.medium.attenuation[c] * o.distance_m);

  // Object map from the pixel centres, rows in parallel.
  out.object_index.create(height, width, CV_32SC1);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      std::int32_t* ids = out.object_index.ptr<std::int32_t>(v);
      for (int u = 0; u < width; ++u) {
        std::int32_t id = -1;
        for (int k : s.front_to_back)
          if (hit(s.objects[static_cast<size_t>(k)], u + 0.5, v + 0.5, nullptr)) {
            id = k;
            break;
          }
        ids[u] = id;
      }
    }
  });
  // Shading: n x n samples on pixels next to an outline (a neighbour's centre shows something else)
  // and on objects with sharp inner edges (robot caps and seams, fish eyes and stripes, thin coral
  // branches); one centre sample elsewhere (smooth water, floor, stone and dome interiors).
  const int n = cfg.samples;
  cv::Mat radiance(height, width, CV_64FC3);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      cv::Vec3d* row = radiance.ptr<cv::Vec3d>(v);
      const std::int32_t* ids = out.object_index.ptr<std::int32_t>(v);
      for (int u = 0; u < width; ++u) {
        const std::int32_t id = ids[u];
        bool detailed = n > 1 && id >= 0 && s.objects[static_cast<size_t>(id)].variant != Variant::kMassiveCoral &&
                        s.objects[static_cast<size_t>(id)].kind != ObjectKind::kStone;
        for (int dv = -1; dv <= 1 && n > 1 && !detailed; ++dv) {
          const int y = std::clamp(v + dv, 0, height - 1);
          const std::int32_t* nrow = out.object_index.ptr<std::int32_t>(y);
          for (int du = -1; du <= 1; ++du) detailed = detailed || nrow[std::clamp(u + du, 0, width - 1)] != id;
        }
        if (!detailed) {
          row[u] = shade_sample(s, u + 0.5, v + 0.5);
          continue;
        }
        Rgb acc(0, 0, 0);
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i) acc += shade_sample(s, u + (i + 0.5) / n, v + (j + 0.5) / n);
        row[u] = acc * (1.0 / (n * n));
      }
    }
  });
  blur(radiance, blur_sigma);
  // Marine snow: small bright Gaussian specks in front of everything.
  for (const Particle& p : snow) {
    const int x0 = std::max(0, static_cast<int>(p.x - 3 * p.radius)), x1 = std::min(width - 1, static_cast<int>(p.x + 3 * p.radius));
    const int y0 = std::max(0, static_cast<int>(p.y - 3 * p.radius)), y1 = std::min(height - 1, static_cast<int>(p.y + 3 * p.radius));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - p.x, dy = y + 0.5 - p.y;
        const double w = p.brightness * det::exp(-(dx * dx + dy * dy) / (2 * p.radius * p.radius));
        cv::Vec3d& px = radiance.at<cv::Vec3d>(y, x);
        px = px * (1 - w) + cv::Vec3d(0.95, 0.97, 0.95) * w;
      }
  }
  // Exposure, noise, 8 bits, BGR.
  out.image.create(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v) {
    const cv::Vec3d* in = radiance.ptr<cv::Vec3d>(v);
    cv::Vec3b* px = out.image.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u) {
      const std::uint64_t key = det::hash(noise_key, static_cast<std::uint64_t>(v), static_cast<std::uint64_t>(u));
      double g[3];
      det::gaussian_pair(key, g[0], g[1]);
      g[2] = det::gaussian(key ^ 0xb5ad4eceda1ce2a9ULL);
      for (int c = 0; c < 3; ++c) {
        const double value = in[u][c] * gain * 255.0 + noise_sigma * g[c];
        px[u][2 - c] = static_cast<std::uint8_t>(std::clamp(std::floor(value + 0.5), 0.0, 255.0));
      }
    }
  }

  // Objects with their visible boxes: one pass over the object map.
  std::vector<cv::Vec4i> extent(s.objects.size(), cv::Vec4i(width, height, -1, -1));  // x0, y0, x1, y1
  for (int v = 0; v < height; ++v) {
    const std::int32_t* ids = out.object_index.ptr<std::int32_t>(v);
    for (int u = 0; u < width; ++u) {
      if (ids[u] < 0) continue;
      cv::Vec4i& e = extent[static_cast<size_t>(ids[u])];
      e[0] = std::min(e[0], u);
      e[1] = std::min(e[1], v);
      e[2] = std::max(e[2], u);
      e[3] = std::max(e[3], v);
    }
  }
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    SampleObject so;
    so.kind = o.kind;
    so.variant = std::string(variant_name(o.variant));
    so.distance_m = o.distance_m;
    so.centre = o.centre;
    so.radius_px = o.radius_px;
    const cv::Vec4i& e = extent[i];
    so.visible = e[2] >= 0;
    if (so.visible) so.box = cv::Rect(e[0], e[1], e[2] - e[0] + 1, e[3] - e[1] + 1);
    out.objects.push_back(std::move(so));
  }
  return out;
}

}  // namespace visionpipe::sim::detection
