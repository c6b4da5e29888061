// sim.signal — synthetic scalar readings: a level that steps or ramps from one value to
// another, with seeded Gaussian noise (a pressure sensor as the robot dives, a depth, a battery).
//
// Purpose: drives what reads a scalar (a runtime profile's selector, README "Runtime profiles")
//          with a known signal: `start` until frame `change_frame`, then a linear ramp over
//          `ramp_frames` frames (0: a step) to `end`, held there; plus noise N(0, noise_sigma)
//          drawn from a mt19937_64 seeded with `seed` (Box-Muller on its raw 64-bit words, so one
//          seed gives the same readings on every compiler and thread count). A timed source (like
//          sim.scene, beside which it runs): reading k is stamped k / rate_hz seconds, so at the
//          scene's fps reading k and image k share a timestamp. Ends after `count` readings.
// Output:  value  scalar  the reading, in `unit`.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe sim.signal`.
//
//   - id: pressure
//     stage: sim.signal
//     params: {start: 1.013, end: 1.25, change_frame: 40, ramp_frames: 20, noise_sigma: 0.01, unit: bar, count: 100,
//              rate_hz: 10}
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::sim {

class SignalStage final : public Stage {
 public:
  static constexpr std::string_view kName = "sim.signal";
  static constexpr std::string_view kSummary =
      "timed synthetic scalar readings: a step or ramp between two levels with seeded Gaussian noise";
  static constexpr OutputPort<Scalar> kValue{"value", "the reading, in `unit`"};

  struct Params {
    double start = 1.013;
    double end = 1.013;
    int change_frame = 0;
    int ramp_frames = 0;
    double noise_sigma = 0.0;
    int seed = 1;
    int count = 100;
    double rate_hz = 10.0;
    std::string unit;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kValue).timed_source().metric("frames_count", "count", MetricGoal::kNone,
                                                           "readings emitted");
  }
  explicit SignalStage(const Params& params) : params_(params), random_(static_cast<std::uint64_t>(params.seed)) {}

  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The noiseless level of reading k.
  static double level(const Params& p, std::uint64_t k);

 private:
  Params params_;
  std::mt19937_64 random_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::sim
