#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>

namespace visionpipe::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEpsilon = 1e-9;  // m: hits closer than this to the camera centre are ignored
constexpr int kTile = 16;

// One object of the scene expressed for one camera and frame.
struct Prepared {
  Object::Shape shape = Object::Shape::kSphere;
  int index = 0;
  Mat3 rotation;  // local <- camera optical
  Vec3 origin;    // camera centre in the object's local frame
  Vec3 center;    // object origin in the camera frame
  double radius = 0, cc = 0;
  double half_height = 0, half_x = 0, half_y = 0;
  Vec3 half;
  bool bounded = true;
  double bound_radius = 0;
  const Material* material = nullptr;
  double inv_checker_size = 1, inv_noise_scale = 1;  // multiplications instead of divisions per pixel
};

struct Ray {
  double x = 0, y = 0;  // direction (x, y, 1) in the optical frame
};

// --- analytic intersections; each returns t (z-depth) or kInf, and the face hit ---------------

inline double hit_sphere(const Prepared& o, const Ray& r) {
  const Vec3& c = o.center;
  const double b = r.x * c.x + r.y * c.y + c.z;
  const double a = r.x * r.x + r.y * r.y + 1.0;
  const double disc = b * b - a * o.cc;
  if (disc < 0) return kInf;
  const double sq = std::sqrt(disc);
  if (o.cc > 0) {  // camera outside: the near root, in the cancellation-free form
    if (b <= 0) return kInf;
    const double t = o.cc / (b + sq);
    return t > kEpsilon ? t : kInf;
  }
  const double t = (b + sq) / a;  // inside the sphere: the far root
  return t > kEpsilon ? t : kInf;
}

inline Vec3 to_local(const Prepared& o, const Ray& r) {
  const double* m = o.rotation.m;
  return {m[0] * r.x + m[1] * r.y + m[2], m[3] * r.x + m[4] * r.y + m[5], m[6] * r.x + m[7] * r.y + m[8]};
}

inline double hit_plane(const Prepared& o, const Ray& r) {
  const double* m = o.rotation.m;
  const double dz = m[6] * r.x + m[7] * r.y + m[8];
  if (dz == 0) return kInf;
  const double t = -o.origin.z / dz;
  if (!(t > kEpsilon)) return kInf;
  if (o.half_x > 0) {
    const double lx = o.origin.x + t * (m[0] * r.x + m[1] * r.y + m[2]);
    const double ly = o.origin.y + t * (m[3] * r.x + m[4] * r.y + m[5]);
    if (std::abs(lx) > o.half_x || std::abs(ly) > o.half_y) return kInf;
  }
  return t;
}

inline double hit_box(const Prepared& o, const Ray& r, int& face) {
  const Vec3 d = to_local(o, r);
  const double dv[3] = {d.x, d.y, d.z};
  const double ov[3] = {o.origin.x, o.origin.y, o.origin.z};
  const double hv[3] = {o.half.x, o.half.y, o.half.z};
  double t_enter = -kInf, t_exit = kInf;
  int face_enter = 0, face_exit = 0;
  for (int k = 0; k < 3; ++k) {
    if (dv[k] == 0) {
      if (ov[k] < -hv[k] || ov[k] > hv[k]) return kInf;
      continue;
    }
    const double inv = 1.0 / dv[k];
    double t1 = (-hv[k] - ov[k]) * inv, t2 = (hv[k] - ov[k]) * inv;
    int f1 = 2 * k, f2 = 2 * k + 1;  // face 2k: the -h side of axis k; 2k+1: the +h side
    if (t1 > t2) {
      std::swap(t1, t2);
      std::swap(f1, f2);
    }
    if (t1 > t_enter) {
      t_enter = t1;
      face_enter = f1;
    }
    if (t2 < t_exit) {
      t_exit = t2;
      face_exit = f2;
    }
  }
  if (t_exit < t_enter || !(t_exit > kEpsilon)) return kInf;
  if (t_enter > kEpsilon) {
    face = face_enter;
    return t_enter;
  }
  face = face_exit;  // camera inside the box
  return t_exit;
}

inline double hit_cylinder(const Prepared& o, const Ray& r, int& face) {
  const Vec3 d = to_local(o, r);
  const Vec3& p = o.origin;
  double best = kInf;
  const double a = d.x * d.x + d.y * d.y;
  if (a > 0) {
    const double b = p.x * d.x + p.y * d.y;
    const double c = p.x * p.x + p.y * p.y - o.radius * o.radius;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      const double q = -(b + (b >= 0 ? sq : -sq));  // stable pair of roots q/a and c/q
      double t1 = q / a, t2 = q != 0 ? c / q : t1;
      if (t1 > t2) std::swap(t1, t2);
      for (double t : {t1, t2}) {
        if (t > kEpsilon && std::abs(p.z + t * d.z) <= o.half_height) {
          best = t;
          face = 0;
          break;
        }
      }
    }
  }
  if (d.z != 0) {
    for (int cap = 0; cap < 2; ++cap) {
      const double z = cap == 0 ? -o.half_height : o.half_height;
      const double t = (z - p.z) / d.z;
      if (!(t > kEpsilon) || t >= best) continue;
      const double x = p.x + t * d.x, y = p.y + t * d.y;
      if (x * x + y * y <= o.radius * o.radius) {
        best = t;
        face = 1 + cap;
      }
    }
  }
  return best;
}

inline double hit(const Prepared& o, const Ray& r, int& face) {
  switch (o.shape) {
    case Object::Shape::kSphere: face = 0; return hit_sphere(o, r);
    case Object::Shape::kPlane: face = 0; return hit_plane(o, r);
    case Object::Shape::kBox: return hit_box(o, r, face);
    case Object::Shape::kCylinder: return hit_cylinder(o, r, face);
  }
  return kInf;
}

// --- texture ----------------------------------------------------------------------------------

// Value-noise lattice: Perlin's permutation-table hashing (a few L1-resident lookups per corner
// instead of integer hashing). Built once from a fixed key, so identical everywhere.
struct NoiseTables {
  std::uint8_t perm[512];
  float value[256];
  NoiseTables() {
    std::uint8_t p[256];
    for (int i = 0; i < 256; ++i) p[i] = static_cast<std::uint8_t>(i);
    for (int i = 255; i > 0; --i) {  // Fisher-Yates with a counter-based hash
      const int j = static_cast<int>(det::hash(0x5eed5eedULL, static_cast<std::uint64_t>(i)) % (i + 1));
      std::swap(p[i], p[j]);
    }
    for (int i = 0; i < 512; ++i) perm[i] = p[i & 255];
    for (int i = 0; i < 256; ++i) value[i] = static_cast<float>(det::uniform(det::hash(0x7a1e5ULL, static_cast<std::uint64_t>(i))));
  }
};

const NoiseTables& noise_tables() {
  static const NoiseTables tables;
  return tables;
}

// floor() without a libm call (baseline x86-64 has no rounding instruction); exact for |x| < 2^62.
inline std::int64_t floor_int(double x) {
  const auto i = static_cast<std::int64_t>(x);  // truncates toward zero
  return i - (static_cast<double>(i) > x ? 1 : 0);
}

inline float smooth(float u) { return u * u * (3.0f - 2.0f * u); }
inline float mixf(float a, float b, float s) { return a + (b - a) * s; }

// Trilinear value noise in [0, 1); period 256 cells (the seed shifts the lattice).
inline float value_noise(const NoiseTables& t, double x, double y, double z, std::uint32_t seed) {
  const std::int64_t ix = floor_int(x), iy = floor_int(y), iz = floor_int(z);
  const int X = static_cast<int>((ix + (seed & 255u)) & 255);
  const int Y = static_cast<int>((iy + ((seed >> 8) & 255u)) & 255);
  const int Z = static_cast<int>((iz + ((seed >> 16) & 255u)) & 255);
  const float ux = smooth(static_cast<float>(x - static_cast<double>(ix)));
  const float uy = smooth(static_cast<float>(y - static_cast<double>(iy)));
  const float uz = smooth(static_cast<float>(z - static_cast<double>(iz)));
  const std::uint8_t* p = t.perm;
  const float* v = t.value;
  const int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
  const int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
  const float x00 = mixf(v[p[AA]], v[p[BA]], ux), x10 = mixf(v[p[AB]], v[p[BB]], ux);
  const float x01 = mixf(v[p[AA + 1]], v[p[BA + 1]], ux), x11 = mixf(v[p[AB + 1]], v[p[BB + 1]], ux);
  return mixf(mixf(x00, x10, uy), mixf(x01, x11, uy), uz);
}

// Bilinear value noise for flat faces: half the lattice work of the 3-D one.
inline float value_noise_2d(const NoiseTables& t, double x, double y, std::uint32_t seed) {
  const std::int64_t ix = floor_int(x), iy = floor_int(y);
  const int X = static_cast<int>((ix + (seed & 255u)) & 255);
  const int Y = static_cast<int>((iy + ((seed >> 8) & 255u)) & 255);
  const float ux = smooth(static_cast<float>(x - static_cast<double>(ix)));
  const float uy = smooth(static_cast<float>(y - static_cast<double>(iy)));
  const std::uint8_t* p = t.perm;
  const float* v = t.value;
  const int A = p[X] + Y, B = p[X + 1] + Y;
  return mixf(mixf(v[p[A]], v[p[B]], ux), mixf(v[p[A + 1]], v[p[B + 1]], ux), uy);
}

// Octave sum; octave 0 has feature size `scale`, each further octave half of it. Flat faces
// (drop_axis >= 0) use 2-D noise in their own plane, curved ones 3-D noise.
inline float fractal_noise(const Vec3& p, int drop_axis, const Material& m, double inv_scale) {
  const NoiseTables& tables = noise_tables();
  double frequency = inv_scale;
  float amplitude = 1.0f, sum = 0.0f, total = 0.0f;
  if (drop_axis >= 0) {
    const double a = drop_axis == 0 ? p.y : p.x;
    const double b = drop_axis == 2 ? p.y : p.z;
    for (int o = 0; o < m.octaves; ++o) {
      const std::uint32_t seed = m.seed + 0x9e3779b9u * static_cast<std::uint32_t>(o);
      sum += amplitude * value_noise_2d(tables, a * frequency, b * frequency, seed);
      total += amplitude;
      amplitude *= 0.5f;
      frequency *= 2.0;
    }
  } else {
    for (int o = 0; o < m.octaves; ++o) {
      const std::uint32_t seed = m.seed + 0x9e3779b9u * static_cast<std::uint32_t>(o);
      sum += amplitude * value_noise(tables, p.x * frequency, p.y * frequency, p.z * frequency, seed);
      total += amplitude;
      amplitude *= 0.5f;
      frequency *= 2.0;
    }
  }
  return sum / total;
}

inline Rgb lerp(const Rgb& a, const Rgb& b, float s) {
  return {mixf(a.r, b.r, s), mixf(a.g, b.g, s), mixf(a.b, b.b, s)};
}

// Parity of the checker cell; planar faces use the two in-plane coordinates so that a face lying
// exactly on a cell boundary does not flicker.
inline int checker_parity(const Vec3& p, int drop_axis, double inv_size) {
  const std::int64_t c[3] = {floor_int(p.x * inv_size), floor_int(p.y * inv_size), floor_int(p.z * inv_size)};
  std::int64_t sum = 0;
  for (int k = 0; k < 3; ++k)
    if (k != drop_axis) sum += c[k];
  return static_cast<int>(sum & 1);
}

struct Shaded {
  Rgb color;
  int region = 0;
};

// Radiance reaching the camera along ray r hitting object o at depth t (face from hit()).
inline Shaded shade(const Prepared& o, const Ray& r, double t, int face, const Vec3& light,
                    const Scene& scene, bool underwater) {
  const Material& m = *o.material;
  const Vec3 d = to_local(o, r);
  const Vec3 p = o.origin + d * t;  // hit point, object frame
  Vec3 normal;
  int drop_axis = -1;
  switch (o.shape) {
    case Object::Shape::kSphere: normal = p * (1.0 / o.radius); break;
    case Object::Shape::kPlane: normal = {0, 0, 1}; drop_axis = 2; break;
    case Object::Shape::kBox: {
      const int axis = face / 2;
      const double sign = (face & 1) ? 1.0 : -1.0;
      normal = {axis == 0 ? sign : 0.0, axis == 1 ? sign : 0.0, axis == 2 ? sign : 0.0};
      drop_axis = axis;
      break;
    }
    case Object::Shape::kCylinder:
      if (face == 0) normal = normalized({p.x, p.y, 0});
      else { normal = {0, 0, face == 2 ? 1.0 : -1.0}; drop_axis = 2; }
      break;
  }
  Shaded out;
  out.region = face;
  Rgb albedo = m.color;
  switch (m.texture) {
    case Material::Texture::kSolid: break;
    case Material::Texture::kChecker: {
      const int parity = checker_parity(p, drop_axis, o.inv_checker_size);
      if (parity) albedo = m.color2;
      out.region |= parity << 7;
      break;
    }
    case Material::Texture::kNoise: albedo = lerp(m.color2, m.color, fractal_noise(p, drop_axis, m, o.inv_noise_scale)); break;
    case Material::Texture::kCheckerNoise: {
      const int parity = checker_parity(p, drop_axis, o.inv_checker_size);
      const Rgb base = parity ? m.color2 : m.color;
      const float f = 1.0f + m.noise_amount * (2.0f * fractal_noise(p, drop_axis, m, o.inv_noise_scale) - 1.0f);
      albedo = {base.r * f, base.g * f, base.b * f};
      out.region |= parity << 7;
      break;
    }
  }
  if (!m.marks.empty()) {
    const Vec3 dir = normalized(p);
    for (size_t i = 0; i < m.marks.size(); ++i) {
      if (dot(dir, m.marks[i].direction) >= m.marks[i].cos_half_angle) {
        albedo = m.marks[i].color;
        out.region |= static_cast<int>(i + 1) << 3;
        break;
      }
    }
  }
  float intensity = 1.0f;
  if (m.lit) {
    // Normal into the camera frame (rotation is local <- camera, so transpose); two-sided.
    const double* q = o.rotation.m;
    Vec3 n{q[0] * normal.x + q[3] * normal.y + q[6] * normal.z, q[1] * normal.x + q[4] * normal.y + q[7] * normal.z,
           q[2] * normal.x + q[5] * normal.y + q[8] * normal.z};
    if (n.x * r.x + n.y * r.y + n.z > 0) n = -n;
    intensity = scene.light.ambient + scene.light.diffuse * static_cast<float>(std::max(0.0, dot(n, light)));
  }
  out.color = {albedo.r * intensity, albedo.g * intensity, albedo.b * intensity};
  const Photometric& ph = scene.photometric;
  if (underwater) {
    const double distance = t * std::sqrt(r.x * r.x + r.y * r.y + 1.0);
    const float er = static_cast<float>(det::exp(-ph.attenuation.r * distance));
    const float eg = static_cast<float>(det::exp(-ph.attenuation.g * distance));
    const float eb = static_cast<float>(det::exp(-ph.attenuation.b * distance));
    out.color = {out.color.r * er + ph.water_color.r * (1 - er), out.color.g * eg + ph.water_color.g * (1 - eg),
                 out.color.b * eb + ph.water_color.b * (1 - eb)};
  }
  return out;
}

struct Trace {
  double t = kInf;
  int object = -1;
  int face = 0;
};

inline Trace trace(const std::vector<Prepared>& objects, const int* candidates, int count, const Ray& r) {
  Trace best;
  for (int i = 0; i < count; ++i) {
    const Prepared& o = objects[candidates[i]];
    int face = 0;
    const double t = hit(o, r, face);
    if (t < best.t) {
      best.t = t;
      best.object = candidates[i];
      best.face = face;
    }
  }
  return best;
}

struct Frame {
  const Scene* scene = nullptr;
  std::vector<Prepared> objects;
  std::vector<int> all;  // 0..n-1
  Vec3 light;            // towards the light, optical frame
  Rgb background;
  bool underwater = false;  // the underwater attenuation applies to this camera's view
};

inline Shaded radiance(const Frame& f, const int* candidates, int count, const Ray& r, float& depth,
                       int& object) {
  const Trace tr = trace(f.objects, candidates, count, r);
  object = tr.object;
  if (tr.object < 0) {
    depth = 0;
    return {f.background, 0};
  }
  depth = static_cast<float>(tr.t);
  return shade(f.objects[tr.object], r, tr.t, tr.face, f.light, *f.scene, f.underwater);
}

// The air ray (x, y, 1) behind a thin flat port at the camera centre, continued into water of
// index n: angle a to the axis, tan a = |(x, y)|; in the water sin w = sin a / n, azimuth kept, so
// (x, y) scales by tan w / tan a.
inline void bend_into_water(Ray& r, double n) {
  const double r2 = r.x * r.x + r.y * r.y;
  const double sin_w2 = r2 / (1.0 + r2) / (n * n);
  const double scale = r2 > 0 ? std::sqrt(sin_w2 / (1.0 - sin_w2) / r2) : 1.0 / n;
  r.x *= scale;
  r.y *= scale;
}

inline std::int32_t make_key(int object, int region) {
  return object < 0 ? 0 : ((object + 1) << 8) | region;
}

Prepared prepare(const Object& object, int index, const Pose& object_to_world, const Pose& world_to_optical) {
  Prepared p;
  p.shape = object.shape;
  p.index = index;
  p.material = &object.material;
  p.inv_checker_size = 1.0 / object.material.checker_size;
  p.inv_noise_scale = 1.0 / object.material.noise_scale;
  const Pose object_to_optical = world_to_optical.compose(object_to_world);
  p.rotation = object_to_optical.rotation.transposed();
  p.center = object_to_optical.translation;
  p.origin = -(p.rotation * p.center);
  p.radius = object.radius;
  p.half = object.half_size;
  p.half_height = object.half_height;
  p.half_x = object.half_extent_x;
  p.half_y = object.half_extent_y;
  switch (object.shape) {
    case Object::Shape::kSphere:
      p.cc = dot(p.center, p.center) - p.radius * p.radius;
      p.bound_radius = p.radius;
      break;
    case Object::Shape::kBox: p.bound_radius = norm(p.half); break;
    case Object::Shape::kCylinder: p.bound_radius = std::hypot(p.radius, p.half_height); break;
    case Object::Shape::kPlane:
      p.bounded = p.half_x > 0;
      p.bound_radius = std::hypot(p.half_x, p.half_y);
      break;
  }
  return p;
}

}  // namespace

Renderer::Renderer(const Scene& scene, RenderSettings settings) : scene_(scene), settings_(settings) {
  rays_.resize(scene.cameras.size());
  scratch_.resize(scene.cameras.size());
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    const CameraModel& m = scene.cameras[c].model;
    if (scene.water.present && scene.water.flat_port_refraction) {
      const double n = scene.water.refractive_index;
      auto& water = rays_[c].water;
      water.assign(static_cast<size_t>(m.width) * m.height * 2, 0.0);
      cv::parallel_for_(cv::Range(0, m.height), [&](const cv::Range& rows) {
        for (int v = rows.start; v < rows.end; ++v) {
          for (int u = 0; u < m.width; ++u) {
            Ray r;
            const size_t i = (static_cast<size_t>(v) * m.width + u) * 2;
            if (!m.pixel_to_ray(u, v, r.x, r.y)) {
              water[i] = water[i + 1] = std::numeric_limits<double>::quiet_NaN();
              continue;
            }
            bend_into_water(r, n);
            water[i] = r.x;
            water[i + 1] = r.y;
          }
        }
      });
    }
    if (!m.distorted()) continue;
    // Newton per pixel once, not per frame.
    auto& table = rays_[c].table;
    table.assign(static_cast<size_t>(m.width) * m.height * 2, 0.0);
    cv::parallel_for_(cv::Range(0, m.height), [&](const cv::Range& rows) {
      for (int v = rows.start; v < rows.end; ++v) {
        for (int u = 0; u < m.width; ++u) {
          double x = 0, y = 0;
          const size_t i = (static_cast<size_t>(v) * m.width + u) * 2;
          if (m.pixel_to_ray(u, v, x, y)) {
            table[i] = x;
            table[i + 1] = y;
          } else {
            table[i] = table[i + 1] = std::numeric_limits<double>::quiet_NaN();
          }
        }
      }
    });
  }
}

RenderedView Renderer::render(int camera, const std::vector<Pose>& object_to_world,
                              const Pose& optical_to_world, int frame, std::uint64_t seed) const {
  const CameraDesc& cam = scene_.cameras[camera];
  const CameraModel& model = cam.model;
  const int width = model.width, height = model.height;
  const Water& water = scene_.water;
  const bool submerged = water.present && optical_to_world.translation.z < water.surface_z;
  const bool refracting = submerged && water.flat_port_refraction;
  const std::vector<double>& table = refracting ? rays_[camera].water : rays_[camera].table;
  const bool distorted = !table.empty();
  const Photometric& ph = scene_.photometric;

  Frame f;
  f.scene = &scene_;
  const Pose world_to_optical = optical_to_world.inverse();
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    f.objects.push_back(prepare(scene_.objects[i], static_cast<int>(i), object_to_world[i], world_to_optical));
    f.all.push_back(static_cast<int>(i));
  }
  f.light = world_to_optical.rotation * scene_.light.direction;
  f.underwater = ph.underwater && (submerged || !water.look_below_surface_only);
  f.background = f.underwater ? ph.water_color : scene_.background;

  const auto ray_at = [&](int u, int v, Ray& r) -> bool {
    if (!distorted) {
      r.x = (u - model.cx) / model.fx;
      r.y = (v - model.cy) / model.fy;
      return true;
    }
    const size_t i = (static_cast<size_t>(v) * width + u) * 2;
    r.x = table[i];
    r.y = table[i + 1];
    return !std::isnan(r.x);
  };

  RenderedView view;
  Scratch& scratch = scratch_[camera];
  scratch.radiance.create(height, width, CV_32FC3);
  const cv::Mat& radiance_map = scratch.radiance;
  view.depth.create(height, width, CV_32FC1);
  view.keys.create(height, width, CV_32SC1);
  view.image.create(height, width, cam.mono ? CV_8UC1 : CV_8UC3);

  // Pass 1: one ray per pixel centre, objects culled per tile by their bounding spheres. The
  // candidate lists are kept for pass 2 (their cones have a pixel and a half of margin).
  const int tile_rows = (height + kTile - 1) / kTile;
  const int tile_cols = (width + kTile - 1) / kTile;
  const int n_objects = static_cast<int>(f.objects.size());
  std::vector<int> tile_candidates(static_cast<size_t>(tile_rows) * tile_cols * std::max(1, n_objects));
  std::vector<int> tile_count(static_cast<size_t>(tile_rows) * tile_cols, 0);
  const double pixel_angle = 1.5 / std::min(model.fx, model.fy);
  cv::parallel_for_(cv::Range(0, tile_rows), [&](const cv::Range& range) {
    for (int ty = range.start; ty < range.end; ++ty) {
      const int v0 = ty * kTile, v1 = std::min(height, v0 + kTile);
      for (int tx = 0; tx < tile_cols; ++tx) {
        const int u0 = tx * kTile, u1 = std::min(width, u0 + kTile);
        // The tile's cone of rays: axis through its centre, half-angle to its farthest ray.
        Vec3 axis;
        double cos_half = 1.0;
        if (!distorted) {
          const Ray centre_ray{((u0 + u1 - 1) * 0.5 - model.cx) / model.fx, ((v0 + v1 - 1) * 0.5 - model.cy) / model.fy};
          axis = normalized({centre_ray.x, centre_ray.y, 1});
          for (double cu : {u0 - 0.5, u1 - 0.5})
            for (double cv_ : {v0 - 0.5, v1 - 0.5})
              cos_half = std::min(cos_half, dot(axis, normalized({(cu - model.cx) / model.fx, (cv_ - model.cy) / model.fy, 1})));
        } else {
          Vec3 sum;
          for (int v = v0; v < v1; ++v)
            for (int u = u0; u < u1; ++u) {
              Ray r;
              if (ray_at(u, v, r)) sum = sum + normalized({r.x, r.y, 1});
            }
          axis = norm(sum) > 0 ? normalized(sum) : Vec3{0, 0, 1};
          for (int v = v0; v < v1; ++v)
            for (int u = u0; u < u1; ++u) {
              Ray r;
              if (ray_at(u, v, r)) cos_half = std::min(cos_half, dot(axis, normalized({r.x, r.y, 1})));
            }
        }
        const double half_angle = std::acos(std::clamp(cos_half, -1.0, 1.0)) + pixel_angle;
        const size_t tile = static_cast<size_t>(ty) * tile_cols + tx;
        int* candidates = tile_candidates.data() + tile * std::max(1, n_objects);
        int count = 0;
        for (const Prepared& o : f.objects) {
          bool keep = true;
          if (o.bounded) {
            const double distance = norm(o.center);
            if (distance > o.bound_radius) {
              const double angle = std::acos(std::clamp(dot(axis, o.center) / distance, -1.0, 1.0));
              keep = angle <= half_angle + std::asin(o.bound_radius / distance) + 1e-6;
            }
          }
          if (keep) candidates[count++] = o.index;
        }
        tile_count[tile] = count;
        for (int v = v0; v < v1; ++v) {
          float* rad = scratch.radiance.ptr<float>(v);
          float* dep = view.depth.ptr<float>(v);
          std::int32_t* key = view.keys.ptr<std::int32_t>(v);
          for (int u = u0; u < u1; ++u) {
            Ray r;
            if (!ray_at(u, v, r)) {
              rad[3 * u] = rad[3 * u + 1] = rad[3 * u + 2] = 0;
              dep[u] = 0;
              key[u] = -1;
              continue;
            }
            int object = -1;
            const Shaded s = radiance(f, candidates, count, r, dep[u], object);
            rad[3 * u] = s.color.r;
            rad[3 * u + 1] = s.color.g;
            rad[3 * u + 2] = s.color.b;
            key[u] = make_key(object, s.region);
          }
        }
      }
    }
  });

  // Noise and rounding to 8 bits (BGR, or grey for mono cameras).
  const double sigma = ph.noise_sigma / 255.0;
  const std::uint64_t noise_key = det::hash(seed, 0x6e6f697365ULL, static_cast<std::uint64_t>(frame),
                                            static_cast<std::uint64_t>(camera));
  const auto quantize = [](double value) -> std::uint8_t {
    const double scaled = value * 255.0 + 0.5;
    if (!(scaled > 0)) return 0;  // also NaN
    if (scaled >= 255) return 255;
    return static_cast<std::uint8_t>(scaled);  // truncation = floor for positive values
  };
  const auto output_pixel = [&](int u, int v, const float* c, std::uint8_t* out) {
    double g[4] = {0, 0, 0, 0};
    if (sigma > 0) {
      const std::uint64_t pixel_key = det::hash(noise_key, static_cast<std::uint64_t>(v) * width + u);
      det::gaussian_pair(pixel_key, g[0], g[1]);
      if (!cam.mono) det::gaussian_pair(pixel_key + 1, g[2], g[3]);
    }
    if (cam.mono) {
      const double grey = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
      out[u] = quantize(grey + sigma * g[0]);
    } else {
      out[3 * u] = quantize(c[2] + sigma * g[2]);
      out[3 * u + 1] = quantize(c[1] + sigma * g[1]);
      out[3 * u + 2] = quantize(c[0] + sigma * g[0]);
    }
  };

  // Pass 2: supersample edge pixels, then the port, gain and bias; without blur, straight to 8 bits.
  const int n = settings_.samples;
  const bool aa_all = settings_.antialias == RenderSettings::Antialias::kAll;
  const bool aa_edges = settings_.antialias == RenderSettings::Antialias::kEdges;
  const bool blur = ph.blur_sigma > 0;
  if (blur) scratch.post.create(height, width, CV_32FC3);
  std::vector<int> aa_rows(height, 0);
  const float gain = cam.gain, bias = cam.bias / 255.0f;
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const float* rad = radiance_map.ptr<float>(v);
      const std::int32_t* key = view.keys.ptr<std::int32_t>(v);
      const std::int32_t* up = view.keys.ptr<std::int32_t>(std::max(0, v - 1));
      const std::int32_t* down = view.keys.ptr<std::int32_t>(std::min(height - 1, v + 1));
      float* post = blur ? scratch.post.ptr<float>(v) : nullptr;
      std::uint8_t* out = view.image.ptr<std::uint8_t>(v);
      for (int u = 0; u < width; ++u) {
        float c[3] = {rad[3 * u], rad[3 * u + 1], rad[3 * u + 2]};
        const std::int32_t k = key[u];
        bool supersample = aa_all && k != -1;
        if (aa_edges && k != -1) {
          supersample = up[u] != k || down[u] != k || (u > 0 && key[u - 1] != k) || (u + 1 < width && key[u + 1] != k);
        }
        if (supersample && n > 1) {
          ++aa_rows[v];
          const size_t tile = static_cast<size_t>(v / kTile) * tile_cols + u / kTile;
          const int* candidates = tile_candidates.data() + tile * std::max(1, n_objects);
          const int count = tile_count[tile];
          float sum[3] = {0, 0, 0};
          for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
              if ((n & 1) && i == n / 2 && j == n / 2) {  // the centre sample is pass 1's
                sum[0] += c[0];
                sum[1] += c[1];
                sum[2] += c[2];
                continue;
              }
              const double su = u + (i + 0.5) / n - 0.5, sv = v + (j + 0.5) / n - 0.5;
              Ray r{(su - model.cx) / model.fx, (sv - model.cy) / model.fy};
              if (model.distorted()) {
                double x = 0, y = 0;
                if (!model.pixel_to_ray(su, sv, x, y)) continue;  // no ray: black
                r = {x, y};
              }
              if (refracting) bend_into_water(r, water.refractive_index);
              float depth = 0;
              int object = -1;
              const Shaded s = radiance(f, candidates, count, r, depth, object);
              sum[0] += s.color.r;
              sum[1] += s.color.g;
              sum[2] += s.color.b;
            }
          }
          const float inv = 1.0f / static_cast<float>(n * n);
          c[0] = sum[0] * inv;
          c[1] = sum[1] * inv;
          c[2] = sum[2] * inv;
        }
        if (ph.through_glass && k != -1) {
          const float tr = ph.glass_transmittance, rf = ph.glass_reflection;
          c[0] = c[0] * tr * ph.glass_tint.r + rf * ph.glass_reflection_color.r;
          c[1] = c[1] * tr * ph.glass_tint.g + rf * ph.glass_reflection_color.g;
          c[2] = c[2] * tr * ph.glass_tint.b + rf * ph.glass_reflection_color.b;
        }
        c[0] = c[0] * gain + bias;
        c[1] = c[1] * gain + bias;
        c[2] = c[2] * gain + bias;
        if (blur) {
          post[3 * u] = c[0];
          post[3 * u + 1] = c[1];
          post[3 * u + 2] = c[2];
        } else {
          output_pixel(u, v, c, out);
        }
      }
    }
  });
  for (int count : aa_rows) view.antialiased_pixels += count;
  if (!blur) return view;

  // Blur: separable Gaussian, own implementation so its summation order is fixed.
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * ph.blur_sigma)));
  std::vector<float> weights(2 * radius + 1);
  double total = 0;
  for (int i = -radius; i <= radius; ++i) {
    const double w = det::exp(-0.5 * i * i / (ph.blur_sigma * ph.blur_sigma));
    weights[i + radius] = static_cast<float>(w);
    total += w;
  }
  for (float& w : weights) w = static_cast<float>(w / total);
  scratch.horizontal.create(height, width, CV_32FC3);
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      const float* in = scratch.post.ptr<float>(v);
      float* out = scratch.horizontal.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        float s[3] = {0, 0, 0};
        for (int i = -radius; i <= radius; ++i) {
          const int x = std::clamp(u + i, 0, width - 1);
          const float w = weights[i + radius];
          s[0] += w * in[3 * x];
          s[1] += w * in[3 * x + 1];
          s[2] += w * in[3 * x + 2];
        }
        out[3 * u] = s[0];
        out[3 * u + 1] = s[1];
        out[3 * u + 2] = s[2];
      }
    }
  });
  cv::parallel_for_(cv::Range(0, height), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      std::uint8_t* out = view.image.ptr<std::uint8_t>(v);
      for (int u = 0; u < width; ++u) {
        float s[3] = {0, 0, 0};
        for (int i = -radius; i <= radius; ++i) {
          const float* in = scratch.horizontal.ptr<float>(std::clamp(v + i, 0, height - 1));
          const float w = weights[i + radius];
          s[0] += w * in[3 * u];
          s[1] += w * in[3 * u + 1];
          s[2] += w * in[3 * u + 2];
        }
        output_pixel(u, v, s, out);
      }
    }
  });
  return view;
}

}  // namespace visionpipe::sim
