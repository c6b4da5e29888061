// depth.sensor_model — what an RGB-D camera's depth sensor does to an exact depth image.
//
// Purpose: sim.scene renders exact z-depth (CV_32F, metres, 0 = no surface); a real depth camera
//          adds noise that grows with distance, loses pixels at depth edges and out of its range,
//          and, under water behind a flat port, reads distances off by a linear bias (the RGB-D +
//          IMU cooperative localisation paper corrects it with D = 0.778 D_measured + 7.289 cm,
//          its Eq. 12). Like image.noise it is a stage on images, not a sensor inside sim.scene.
// Model, per valid pixel of true depth z (in this order):
//   1. holes: z outside [min_range_m, max_range_m] -> 0; a pixel whose 3x3 neighbourhood holds a
//      depth differing by more than edge_threshold_m (or no surface) -> 0 (the mixed pixels a
//      time-of-flight or structured-light sensor drops at object edges); dropout_pct of the
//      remaining pixels at random -> 0.
//   2. underwater: the reading the paper's linear model corrects, z_m = (z - b) / a, with a
//      (unitless) and b (metres) the parameters underwater_a, underwater_b_m. Off: z_m = z. A
//      reading that comes out <= 0 (true depth below b, or noise) is a hole, counted in holes_pct.
//   3. noise: z_m + N(0, sigma(z)^2), with noise_model
//        quadratic   sigma = noise_k * z^2   (noise_k in 1/m; 0.0012 is about a Kinect v1)
//        kinect      sigma = 0.0012 + 0.0019 (z - 0.4)^2 (Nguyen, Izadi, Lovell 2012, Kinect v1
//                    axial noise, z in m), times noise_k / 0.0012 so noise_k still scales it
//        none        no noise
//      sigma is taken of the true distance z (the physics), applied to the reading.
// Deterministic: the random stream of a frame is seeded by (seed, the image's camera name, the
// frame index) as image.noise's is (visionpipe/common/seeding.hpp).
// Ports:   depth (image, CV_32FC1 metres, 0 = none) in; depth (image, same) out.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe depth.sensor_model`.
// Errors:  validate: a range with min_range_m >= max_range_m, a value out of its range; process: an
//          empty image or one that is not CV_32FC1 (names the frame).
//
//   - id: depth_sensor
//     stage: depth.sensor_model
//     params: {noise_model: quadratic, noise_k: 0.0012, underwater: true, underwater_a: 0.778,
//              underwater_b_m: 0.07289, seed: 3}
//     inputs: {depth: scene.depth.1}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::depth {

class SensorModel final : public Stage {
 public:
  static constexpr std::string_view kName = "depth.sensor_model";
  static constexpr std::string_view kSummary =
      "depth camera errors on an exact depth image: distance-dependent noise, holes, underwater linear bias";
  static constexpr InputPort<Image> kIn{"depth", "exact z-depth, CV_32FC1 metres, 0 = no surface"};
  static constexpr OutputPort<Image> kOut{"depth", "the measured depth, CV_32FC1 metres, 0 = hole"};

  struct Params {
    std::string noise_model = "quadratic";
    double noise_k = 0.0012;
    double min_range_m = 0.1;
    double max_range_m = 10.0;
    double edge_threshold_m = 0.05;
    double dropout_pct = 0.0;
    bool underwater = false;
    double underwater_a = 0.778;
    double underwater_b_m = 0.07289;
    int seed = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("holes_pct", "pct", MetricGoal::kNone, "surface pixels made holes (range, edges, dropout, bias)")
        .metric("edge_holes_pct", "pct", MetricGoal::kNone, "surface pixels dropped as depth edges")
        .metric("measured_sigma_mm", "mm", MetricGoal::kNone,
                "standard deviation of the noise added (reading minus biased true depth), valid pixels");
  }
  explicit SensorModel(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  double sigma_of(double z) const;

  Params params_;
  std::uint64_t frames_ = 0;
  double surface_pixels_ = 0, holes_ = 0, edge_holes_ = 0;
  double noise_count_ = 0, noise_sum_ = 0, noise_squares_ = 0;
};

}  // namespace visionpipe::depth
