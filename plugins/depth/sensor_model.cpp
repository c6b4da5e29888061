#include "sensor_model.hpp"

#include <algorithm>
#include <cmath>

#include <visionpipe/common/seeding.hpp>

namespace visionpipe::depth {

namespace {
constexpr double kKinectBase = 0.0012;  // the Kinect model's constant term, m (Nguyen et al. 2012)
}  // namespace

void SensorModel::Params::declare(ParamBinder<Params>& b) {
  b.field("noise_model", &Params::noise_model,
          "quadratic: sigma = noise_k z^2; kinect: 0.0012 + 0.0019 (z - 0.4)^2 scaled by noise_k / 0.0012; none")
      .choices({"quadratic", "kinect", "none"});
  b.field("noise_k", &Params::noise_k, "noise coefficient (quadratic: sigma at 1 m; 0 = no noise)").range(0, 1).unit("1/m");
  b.field("min_range_m", &Params::min_range_m, "nearest depth the sensor reads; nearer pixels are holes")
      .range(0, 1000).unit("m");
  b.field("max_range_m", &Params::max_range_m, "farthest depth the sensor reads; farther pixels are holes")
      .range(0, 1000).unit("m");
  b.field("edge_threshold_m", &Params::edge_threshold_m,
          "a pixel whose 3x3 neighbourhood differs by more (or has no surface) is a hole; 0 = no edge holes")
      .range(0, 1000).unit("m");
  b.field("dropout_pct", &Params::dropout_pct, "share of the remaining pixels lost at random").range(0, 100).unit("pct");
  b.field("underwater", &Params::underwater, "read (z - underwater_b_m) / underwater_a, the bias the paper's linear model corrects");
  b.field("underwater_a", &Params::underwater_a, "slope a of true = a * measured + b").range(0.01, 100);
  b.field("underwater_b_m", &Params::underwater_b_m, "offset b of true = a * measured + b").range(-100, 100).unit("m");
  b.field("seed", &Params::seed, "seed of the noise and dropout (mixed with the camera name and the frame index)").min(0);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.min_range_m >= p.max_range_m)
      issues.push_back({"max_range_m", "must be larger than min_range_m (" + std::to_string(p.min_range_m) + " m), got " +
                                           std::to_string(p.max_range_m) + " m"});
  });
}

double SensorModel::sigma_of(double z) const {
  if (params_.noise_model == "quadratic") return params_.noise_k * z * z;
  if (params_.noise_model == "kinect") return (kKinectBase + 0.0019 * (z - 0.4) * (z - 0.4)) * params_.noise_k / kKinectBase;
  return 0.0;
}

void SensorModel::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kIn);
  const std::uint64_t frame = ctx.frame_index();
  if (image.mat.empty()) VP_THROW("frame " << frame << ": the depth image is empty");
  if (image.mat.type() != CV_32FC1)
    VP_THROW("frame " << frame << ": depth.sensor_model takes CV_32FC1 depth in metres, got OpenCV type "
                      << image.mat.type() << " with " << image.mat.channels() << " channel(s)");
  ++frames_;
  const cv::Mat& in = image.mat;
  cv::Mat out(in.size(), CV_32FC1, cv::Scalar(0));
  cv::RNG rng(common::frame_seed(static_cast<std::uint64_t>(params_.seed), image.camera, frame));
  const double dropout = params_.dropout_pct / 100.0;
  const double edge = params_.edge_threshold_m;
  for (int y = 0; y < in.rows; ++y) {
    const float* row = in.ptr<float>(y);
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < in.cols; ++x) {
      const double z = row[x];
      if (!(z > 0)) continue;
      surface_pixels_ += 1;
      bool hole = z < params_.min_range_m || z > params_.max_range_m;
      if (!hole && edge > 0) {
        for (int dy = -1; dy <= 1 && !hole; ++dy)
          for (int dx = -1; dx <= 1 && !hole; ++dx) {
            const int yy = y + dy, xx = x + dx;
            if (yy < 0 || yy >= in.rows || xx < 0 || xx >= in.cols) continue;
            const double n = in.ptr<float>(yy)[xx];
            if (!(n > 0) || std::abs(n - z) > edge) {
              hole = true;
              edge_holes_ += 1;
            }
          }
      }
      // The random draws are made for every surface pixel, hole or not, so a pixel's noise does
      // not depend on whether its neighbours became holes.
      const double u = rng.uniform(0.0, 1.0);
      const double noise = rng.gaussian(1.0) * sigma_of(z);
      if (!hole && dropout > 0 && u < dropout) hole = true;
      const double reading = params_.underwater ? (z - params_.underwater_b_m) / params_.underwater_a : z;
      if (!hole) {
        const double measured = reading + noise;
        if (measured > 0) {
          dst[x] = static_cast<float>(measured);
          noise_count_ += 1;
          noise_sum_ += noise;
          noise_squares_ += noise * noise;
        } else {
          hole = true;
        }
      }
      if (hole) holes_ += 1;
    }
  }
  Image result;
  result.camera = image.camera;
  result.source = image.source;
  result.mat = std::move(out);
  ctx.put(kOut, std::move(result));
}

Metrics SensorModel::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (surface_pixels_ > 0) {
    m.values["holes_pct"] = 100.0 * holes_ / surface_pixels_;
    m.values["edge_holes_pct"] = 100.0 * edge_holes_ / surface_pixels_;
  }
  if (noise_count_ > 0) {
    const double mean = noise_sum_ / noise_count_;
    m.values["measured_sigma_mm"] = 1000.0 * std::sqrt(std::max(0.0, noise_squares_ / noise_count_ - mean * mean));
  }
  return m;
}

}  // namespace visionpipe::depth
