#include "imaging_errors.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <visionpipe/common/seeding.hpp>

namespace visionpipe::image {

namespace {

// The largest value of the type's range (the "full scale" of the sensor model).
double full_scale(int depth) {
  switch (depth) {
    case CV_8U: return 255.0;
    case CV_16U: return 65535.0;
    default: return 1.0;  // float images: 0..1
  }
}

void require_image(const Image& image, std::uint64_t frame, const char* what) {
  if (image.mat.empty()) VP_THROW("frame " << frame << ": cannot " << what << " an empty image");
}

}  // namespace

// --- image.noise ---------------------------------------------------------------------------------

void Noise::Params::declare(ParamBinder<Params>& b) {
  b.field("sigma_dn", &Params::sigma_dn, "Gaussian read noise, standard deviation (of the type's units)")
      .range(0, 1000).unit("DN");
  b.field("full_well_e", &Params::full_well_e,
          "electrons at full scale for Poisson shot noise (fewer = noisier); 0 = no shot noise")
      .range(0, 1e9).unit("e-");
  b.field("seed", &Params::seed, "seed of the noise (mixed with the camera name and the frame index)").min(0);
}

void Noise::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const Image& image = ctx.require(kIn);
  const std::uint64_t frame = ctx.frame_index();
  require_image(image, frame, "add noise to");
  const int depth = image.mat.depth();
  if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
    VP_THROW("frame " << frame << ": image.noise takes 8-bit, 16-bit or float images, got OpenCV depth " << depth);
  ++frames_;
  if (params_.sigma_dn == 0 && params_.full_well_e == 0) {
    ctx.emit(kOut.name, *in);
    samples_ += static_cast<double>(image.mat.total() * image.mat.channels());
    return;
  }
  const double full = full_scale(depth);
  cv::Mat values;
  image.mat.convertTo(values, CV_64F);
  cv::RNG rng(common::frame_seed(static_cast<std::uint64_t>(params_.seed), image.camera, frame));
  const double electrons_per_unit = params_.full_well_e > 0 ? params_.full_well_e / full : 0;
  const bool integer = depth != CV_32F;
  double clipped = 0, sum = 0, squares = 0;
  const int rows = values.rows, cols = values.cols * values.channels();
  for (int y = 0; y < rows; ++y) {
    double* row = values.ptr<double>(y);
    for (int x = 0; x < cols; ++x) {
      const double original = row[x];
      double v = original;
      if (electrons_per_unit > 0) {
        const double lambda = std::max(0.0, v) * electrons_per_unit;
        double electrons = 0;
        if (lambda < 30) {  // exact: Knuth's product of uniforms
          const double limit = std::exp(-lambda);
          double product = rng.uniform(0.0, 1.0);
          while (product > limit) {
            electrons += 1;
            product *= rng.uniform(0.0, 1.0);
          }
        } else {  // the normal approximation, within 1 % of Poisson's spread from here on
          electrons = lambda + std::sqrt(lambda) * rng.gaussian(1.0);
        }
        v = electrons / electrons_per_unit;
      }
      if (params_.sigma_dn > 0) v += rng.gaussian(params_.sigma_dn);
      if (integer) {
        v = std::round(v);
        if (v < 0 || v > full) {
          clipped += 1;
          v = std::clamp(v, 0.0, full);
        }
      }
      row[x] = v;
      sum += v - original;
      squares += (v - original) * (v - original);
    }
  }
  clipped_ += clipped;
  sum_ += sum;
  sum_squares_ += squares;
  samples_ += static_cast<double>(rows) * cols;
  Image out;
  out.camera = image.camera;
  out.source = image.source;
  values.convertTo(out.mat, image.mat.type());
  ctx.put(kOut, std::move(out));
}

Metrics Noise::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (samples_ > 0) {
    const double mean = sum_ / samples_;
    m.values["measured_sigma_dn"] = std::sqrt(std::max(0.0, sum_squares_ / samples_ - mean * mean));
    m.values["clipped_pct"] = 100.0 * clipped_ / samples_;
  }
  return m;
}

// --- image.blur ----------------------------------------------------------------------------------

void Blur::Params::declare(ParamBinder<Params>& b) {
  b.field("kind", &Params::kind, "gaussian: sigma = size_px; defocus: a disk of radius size_px; motion: a streak "
                                 "of length size_px")
      .choices({"gaussian", "defocus", "motion"});
  b.field("size_px", &Params::size_px, "the blur's size (see kind); 0 = none").range(0, 100).unit("px");
  b.field("angle_deg", &Params::angle_deg, "motion blur's direction, 0 = along +x, counter-clockwise on screen")
      .range(-360, 360).unit("deg");
}

namespace {

// Area of the unit-spaced pixel at (x, y) covered by the disk of radius r at the origin, by 8x8
// supersampling: the disk's edge weighted, so a radius of 1.5 px is not a 3x3 box.
cv::Mat disk_kernel(double radius) {
  const int half = static_cast<int>(std::ceil(radius - 0.5)) + 1;
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  constexpr int kSub = 8;
  for (int y = -half; y <= half; ++y)
    for (int x = -half; x <= half; ++x) {
      int inside = 0;
      for (int sy = 0; sy < kSub; ++sy)
        for (int sx = 0; sx < kSub; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / kSub, py = y - 0.5 + (sy + 0.5) / kSub;
          inside += px * px + py * py <= radius * radius;
        }
      k.at<float>(y + half, x + half) = static_cast<float>(inside) / (kSub * kSub);
    }
  return k;
}

// A segment of `length` px through the centre at `angle`, drawn by sampling 32 points per pixel
// of its length with bilinear weights.
cv::Mat streak_kernel(double length, double angle_deg) {
  const double a = angle_deg * CV_PI / 180.0;
  const double dx = std::cos(a), dy = -std::sin(a);  // image y grows downwards
  const int half = static_cast<int>(std::ceil(length / 2)) + 1;
  cv::Mat k(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  const int samples = std::max(2, static_cast<int>(std::ceil(length * 32)));
  for (int s = 0; s < samples; ++s) {
    const double t = (static_cast<double>(s) + 0.5) / samples - 0.5;
    const double px = t * length * dx + half, py = t * length * dy + half;
    const int x0 = static_cast<int>(std::floor(px)), y0 = static_cast<int>(std::floor(py));
    const double fx = px - x0, fy = py - y0;
    k.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    k.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    k.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    k.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  return k;
}

}  // namespace

Blur::Blur(const Params& params) : params_(params) {
  if (params_.size_px <= 0) return;
  if (params_.kind == "gaussian") {
    const int half = std::max(1, static_cast<int>(std::ceil(3 * params_.size_px)));
    const cv::Mat g = cv::getGaussianKernel(2 * half + 1, params_.size_px, CV_32F);
    kernel_ = g * g.t();
  } else if (params_.kind == "defocus") {
    kernel_ = disk_kernel(params_.size_px);
  } else {
    kernel_ = streak_kernel(params_.size_px, params_.angle_deg);
  }
  kernel_ /= cv::sum(kernel_)[0];
}

void Blur::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const Image& image = ctx.require(kIn);
  require_image(image, ctx.frame_index(), "blur");
  ++frames_;
  if (kernel_.empty()) {
    ctx.emit(kOut.name, *in);
    return;
  }
  Image out;
  out.camera = image.camera;
  out.source = image.source;
  try {
    cv::filter2D(image.mat, out.mat, -1, kernel_, cv::Point(-1, -1), 0, cv::BORDER_REFLECT_101);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << ctx.frame_index() << ": cannot blur the image: " << e.err);
  }
  ctx.put(kOut, std::move(out));
}

Metrics Blur::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  return m;
}

// --- image.photometric ---------------------------------------------------------------------------

void Photometric::Params::declare(ParamBinder<Params>& b) {
  b.field("gain", &Params::gain, "exposure x gain: the light multiplied before the response").range(0.01, 100);
  b.field("offset_dn", &Params::offset_dn, "black level added after the response").range(-255, 255).unit("DN");
  b.field("gamma", &Params::gamma, "response exponent: out = 255 (in / 255)^gamma").range(0.1, 10);
  b.field("vignetting", &Params::vignetting,
          "share of the light lost at the image corner farthest from the centre (quadratic in radius)")
      .range(0, 1);
  b.field("vignetting_centre", &Params::vignetting_centre,
          "[x, y] of the vignetting's centre as shares of the image width and height ([0.5, 0.5] = the middle)")
      .check(checks::list_size(2)).range(0, 1);
}

Photometric::Photometric(const Params& params) : params_(params) {
  // The response depends on the parameters only: made once, not per frame.
  for (int v = 0; v < 256; ++v)
    response_[v] = static_cast<float>(255.0 * std::pow(std::max(0.0, params_.gain * v / 255.0), params_.gamma));
}

void Photometric::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const Image& image = ctx.require(kIn);
  const std::uint64_t frame = ctx.frame_index();
  require_image(image, frame, "change the exposure of");
  if (image.mat.depth() != CV_8U)
    VP_THROW("frame " << frame << ": image.photometric takes 8-bit images, got OpenCV depth " << image.mat.depth());
  ++frames_;
  const double samples = static_cast<double>(image.mat.total() * image.mat.channels());
  samples_ += samples;
  if (params_.gain == 1 && params_.offset_dn == 0 && params_.gamma == 1 && params_.vignetting == 0) {
    // Neutral: the same packet on (the centre moves nothing without vignetting).
    ctx.emit(kOut.name, *in);
    return;
  }
  const cv::Size size = image.mat.size();
  if (size != vignette_size_) {
    // (gain · in · v)^gamma = (gain · in)^gamma · v^gamma: a 256-entry table for the first factor and
    // this per-pixel map for the second, so a sample costs two multiplications, not a pow().
    // r_corner: the distance from the centre to the farthest corner, so that the light lost is
    // `vignetting` there and less everywhere else, wherever the centre is.
    vignette_.create(size, CV_32F);
    const double cx = params_.vignetting_centre[0] * (size.width - 1);
    const double cy = params_.vignetting_centre[1] * (size.height - 1);
    const double far_x = std::max(cx, size.width - 1 - cx), far_y = std::max(cy, size.height - 1 - cy);
    const double corner2 = far_x * far_x + far_y * far_y;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const double r2 = corner2 > 0 ? ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / corner2 : 0;
        vignette_.at<float>(y, x) = static_cast<float>(std::pow(std::max(0.0, 1.0 - params_.vignetting * r2), params_.gamma));
      }
    vignette_size_ = size;
  }
  const float* response = response_.data();
  const int channels = image.mat.channels();
  const float offset = static_cast<float>(params_.offset_dn);
  Image out;
  out.camera = image.camera;
  out.source = image.source;
  out.mat.create(size, image.mat.type());
  double clipped = 0;
  for (int y = 0; y < size.height; ++y) {
    const uchar* src = image.mat.ptr<uchar>(y);
    uchar* dst = out.mat.ptr<uchar>(y);
    const float* v = vignette_.ptr<float>(y);
    int row_clipped = 0;
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < channels; ++c) {
        const float value = std::round(offset + response[src[x * channels + c]] * v[x]);
        row_clipped += value < 0.0f || value > 255.0f;
        dst[x * channels + c] = static_cast<uchar>(std::clamp(value, 0.0f, 255.0f));
      }
    clipped += row_clipped;
  }
  clipped_ += clipped;
  ctx.put(kOut, std::move(out));
}

Metrics Photometric::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (samples_ > 0) m.values["clipped_pct"] = 100.0 * clipped_ / samples_;
  return m;
}

}  // namespace visionpipe::image
