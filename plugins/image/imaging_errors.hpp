// Imaging error models: what a real camera does to an image that a renderer does not. Used to
// measure how a method degrades (`visionpipe sweep`), on synthetic images with exact ground truth
// or on real ones. Each stage passes the same packet on, without a copy, when its settings are
// neutral, so a pipeline can carry them switched off at no cost.
//
// image.noise — sensor noise: Poisson shot noise of `full_well_e` electrons at full scale (255 DN
//          for 8-bit images, 65535 for 16-bit, 1.0 for float), then Gaussian read noise of
//          `sigma_dn`. Deterministic: the random stream of a frame is seeded by (seed, the image's
//          camera name, the frame index), so the two cameras of a pair get different noise from
//          one seed, a frame gets the same noise on any thread count or run order, and `visionpipe
//          sweep --repeat` varies it through `seed`. Integer images are rounded and clipped.
//          Metrics: the measured standard deviation of (output - input) over every sample and
//          frame, and the share of samples clipped.
// image.blur — `kind`: gaussian (σ = size_px), defocus (a uniform disk of radius size_px, the
//          geometric-optics model of a lens out of focus; edge pixels weighted by their covered
//          area), or motion (a straight streak of length size_px at angle_deg, 0 = along +x).
//          Kernels sum to 1 (brightness kept); borders reflect (BORDER_REFLECT_101).
// image.photometric — exposure and response differences between cameras: out = offset_dn +
//          255·(gain·in·v(r)/255)^gamma, rounded and clipped to 0..255, with v(r) = 1 -
//          vignetting·(r/r_corner)² the light kept towards the corners: r is the distance from
//          the vignetting centre (vignetting_centre, shares of width and height: [0.5, 0.5] = the
//          middle, pixel ((W-1)/2, (H-1)/2)), r_corner that of the corner farthest from it, so
//          the farthest corner keeps 1 - vignetting of its light (before gamma) and every other
//          pixel more. gain 1, gamma 1, offset 0, vignetting 0 pass the same packet on. 8-bit
//          images; the share of clipped samples is a metric. Applied to one view of a stereo
//          pair (pipelines/measurement/radiometric*.yaml) it gives the exposure, gamma and
//          vignetting differences that break matchers that compare raw intensities; sim.scene
//          renders such differences itself with a camera's `gain` and `bias`.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.noise` (.blur, .photometric).
// Errors:  process: an empty image, or a type the stage does not take (names the frame).
//
//   - id: noisy_left
//     stage: image.noise
//     params: {sigma_dn: 2.0, full_well_e: 10000}
//     inputs: {image: scene.image.0}
//
//   - id: altered_right
//     stage: image.photometric
//     params: {gain: 1.3, gamma: 0.8, vignetting: 0.3, vignetting_centre: [0.6, 0.5]}
//     inputs: {image: right.image}
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Noise final : public Stage {
 public:
  static constexpr std::string_view kName = "image.noise";
  static constexpr std::string_view kSummary = "Poisson shot noise and Gaussian read noise, seeded per camera and frame";
  static constexpr InputPort<Image> kIn{"image", "8-bit, 16-bit or float image, any channels"};
  static constexpr OutputPort<Image> kOut{"image", "the noisy image, same type"};

  struct Params {
    double sigma_dn = 0.0;
    double full_well_e = 0.0;
    int seed = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("measured_sigma_dn", "DN", MetricGoal::kNone, "standard deviation of output - input, every sample")
        .metric("clipped_pct", "pct", MetricGoal::kNone, "samples clipped at the type's range");
  }
  explicit Noise(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t frames_ = 0;
  double sum_squares_ = 0, sum_ = 0, samples_ = 0, clipped_ = 0;
};

class Blur final : public Stage {
 public:
  static constexpr std::string_view kName = "image.blur";
  static constexpr std::string_view kSummary = "Gaussian, defocus (disk) or motion (streak) blur";
  static constexpr InputPort<Image> kIn{"image", "any image"};
  static constexpr OutputPort<Image> kOut{"image", "the blurred image, same type"};

  struct Params {
    std::string kind = "gaussian";
    double size_px = 0.0;
    double angle_deg = 0.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut).metric("frames_count", "count", MetricGoal::kNone, "frames processed");
  }
  explicit Blur(const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;
  const cv::Mat& kernel() const { return kernel_; }  // CV_32F, sums to 1; empty = none (tests)

 private:
  Params params_;
  cv::Mat kernel_;
  std::uint64_t frames_ = 0;
};

class Photometric final : public Stage {
 public:
  static constexpr std::string_view kName = "image.photometric";
  static constexpr std::string_view kSummary = "exposure gain, offset, gamma and vignetting (one camera of a pair)";
  static constexpr InputPort<Image> kIn{"image", "8-bit image, any channels"};
  static constexpr OutputPort<Image> kOut{"image", "the changed image, 8-bit"};

  struct Params {
    double gain = 1.0;
    double offset_dn = 0.0;
    double gamma = 1.0;
    double vignetting = 0.0;
    std::vector<double> vignetting_centre = {0.5, 0.5};
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("clipped_pct", "pct", MetricGoal::kNone, "samples clipped at 0 or 255");
  }
  explicit Photometric(const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  cv::Size vignette_size_;
  std::array<float, 256> response_{};  // 255 (gain · in / 255)^gamma per input level
  cv::Mat vignette_;  // CV_32F v(r)^gamma for the last image size
  std::uint64_t frames_ = 0;
  double samples_ = 0, clipped_ = 0;
};

}  // namespace visionpipe::image
