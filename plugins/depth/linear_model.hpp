// depth.correct_linear and depth.fit_linear — the linear depth correction of the RGB-D + IMU
// cooperative localisation paper (its Eq. 12, D_corrected = 0.778 D_measured + 7.289, in cm):
// true = a * measured + b, a unitless, b in metres.
//
// depth.fit_linear (a sink) — estimates a and b by least squares from (measured, true) pairs: the
//          pixels of a measured depth image (depth.sensor_model, a real camera) against the exact
//          depth of the same frame (sim.scene's depth.k, a surveyed plane), both CV_32FC1 metres;
//          pixels where either is 0 (a hole) or beyond max_depth_m are skipped, every `stride`-th
//          pixel of each row and column is used. At close() it fits true = a measured + b over all
//          frames' pairs (ordinary least squares: the reading's noise is small against the spread
//          of depths, so the slope's errors-in-variables bias is sigma^2 / var(measured), 1e-5 for
//          1 mm noise over depths 0.3-3 m), and writes `path` atomically (io.hpp): a YAML file
//            depth_linear_model: {a: .., b_m: .., pairs: .., rms_residual_m: .., max_residual_m: ..,
//                                 measured_min_m: .., measured_max_m: ..}
//          which depth.correct_linear reads (`model`). Residual = true - (a measured + b). With
//          `plot`, also a PNG (atomically, at close): the pairs (up to 4000, evenly taken) as true
//          against measured depth with the fitted line and the identity (no correction), and below
//          them the residuals against measured depth; `visionpipe compare` shows it in its report.
// depth.correct_linear — applies true = a * measured + b to a depth image (every non-zero pixel;
//          0 stays a hole) and/or to 3-D points in a camera's optical frame (each point moved along
//          its ray so that its z becomes a z + b; covariance scaled by (z'/z)^2). a and b come from
//          the parameters, or from `model`, a file depth.fit_linear wrote (then a and b must keep
//          their defaults).
// Ports:   fit_linear: measured (image), truth (image), both exact and required; no outputs.
//          correct_linear: depth (image, optional) -> depth; points (points3d, optional) -> points;
//          a call needs one of the two.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe depth.fit_linear` (.correct_linear).
// Errors:  validate: correct_linear with both a model and a or b set; fit_linear's path the run's own
//          report. open: a model file that is missing, not YAML, or without depth_linear_model.a /
//          .b_m (naming file, line and key), a non-positive or non-finite a. process: images not
//          CV_32FC1 or of different sizes (names the frame), points with z <= 0. close: fewer than
//          two pairs, or all measured depths equal (no slope to fit); nothing is written then, nor
//          when the run failed or was stopped (the pairs would be incomplete).
//
//   - id: fit
//     stage: depth.fit_linear
//     params: {path: underwater-linear.yaml}
//     inputs: {measured: sensor.depth, truth: scene.depth.1}
//   - id: correct
//     stage: depth.correct_linear
//     params: {model: ../../share/depth/underwater-linear.yaml}
//     inputs: {depth: sensor.depth}
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::depth {

// true = a * measured + b (b in metres).
struct LinearDepthModel {
  double a = 1.0;
  double b_m = 0.0;
  double apply(double measured) const { return a * measured + b_m; }
};

// The least-squares fit and its residuals.
struct LinearFit {
  LinearDepthModel model;
  std::size_t pairs = 0;
  double rms_residual_m = 0, max_residual_m = 0;
  double measured_min_m = 0, measured_max_m = 0;
};

// Fits true = a measured + b to the pairs; throws with fewer than two pairs or no spread.
LinearFit fit_linear_depth(const std::vector<float>& measured, const std::vector<float>& truth);
// The fit's picture: the pairs, the line, the residuals (depth.fit_linear's `plot`).
cv::Mat linear_fit_plot(const std::vector<float>& measured, const std::vector<float>& truth, const LinearFit& fit);
// The file depth.fit_linear writes, and its reader (errors name file, line and key).
std::string linear_fit_yaml(const LinearFit& fit);
LinearDepthModel load_linear_depth_model(const std::filesystem::path& file);

class FitLinear final : public Stage {
 public:
  static constexpr std::string_view kName = "depth.fit_linear";
  static constexpr std::string_view kSummary =
      "least-squares fit of true = a * measured + b over depth image pairs, written to a model file";
  static constexpr InputPort<Image> kMeasured{"measured", "measured depth, CV_32FC1 metres, 0 = hole"};
  static constexpr InputPort<Image> kTruth{"truth", "true depth of the same frame and camera, CV_32FC1 metres, 0 = none"};

  struct Params {
    std::string path;
    std::string plot;
    int stride = 4;
    double max_depth_m = 100.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kMeasured).input(kTruth)
        .metric("frames_count", "count", MetricGoal::kNone, "frames read")
        .metric("pairs_count", "count", MetricGoal::kNone, "(measured, true) pairs fitted")
        .metric("a", "-", MetricGoal::kNone, "fitted slope of true = a * measured + b")
        .metric("b_mm", "mm", MetricGoal::kNone, "fitted offset b")
        .metric("rms_residual_mm", "mm", MetricGoal::kLower, "root mean square of true - (a measured + b)")
        .metric("max_residual_mm", "mm", MetricGoal::kLower, "largest |true - (a measured + b)|");
  }
  explicit FitLinear(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  void read_pairs(ProcessContext& ctx);

  Params params_;
  const OpenContext* open_context_ = nullptr;  // valid until close() returns: asks whether the run is stopping
  std::uint64_t frames_ = 0;
  std::vector<float> measured_, truth_;
  LinearFit fit_;
  bool fitted_ = false, failed_ = false;
};

class CorrectLinear final : public Stage {
 public:
  static constexpr std::string_view kName = "depth.correct_linear";
  static constexpr std::string_view kSummary = "linear depth correction true = a * measured + b on a depth image or 3-D points";
  static constexpr InputPort<Image> kDepthIn{"depth", "depth image, CV_32FC1 metres, 0 = hole", false};
  static constexpr InputPort<Points3D> kPointsIn{"points", "points in a camera's optical frame (z forward), metres", false};
  static constexpr OutputPort<Image> kDepthOut{"depth", "the corrected depth image (0 stays 0)"};
  static constexpr OutputPort<Points3D> kPointsOut{"points", "the points moved along their rays to the corrected z"};

  struct Params {
    double a = 1.0;
    double b_m = 0.0;
    std::string model;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDepthIn).input(kPointsIn).output(kDepthOut).output(kPointsOut)
        .metric("frames_count", "count", MetricGoal::kNone, "calls")
        .metric("pixels_count", "count", MetricGoal::kNone, "depth pixels corrected")
        .metric("points_count", "count", MetricGoal::kNone, "points corrected")
        .metric("a", "-", MetricGoal::kNone, "slope used")
        .metric("b_mm", "mm", MetricGoal::kNone, "offset used");
  }
  explicit CorrectLinear(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  LinearDepthModel model_;
  std::uint64_t frames_ = 0, pixels_ = 0, points_ = 0;
};

}  // namespace visionpipe::depth
