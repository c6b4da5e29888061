// sim.signal through the one-stage harness: the level (step and ramp), the seeded noise, the
// timestamps and the end of the stream, and parameter errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Scalar;

std::vector<double> readings(const std::string& params, int frames, std::string* unit = nullptr) {
  ScratchDir dir;
  auto h = make_stage("stage: sim.signal\nparams: " + params + "\n", dir.path());
  for (int k = 0; k < frames; ++k) EXPECT_TRUE(h.run_frame()) << "frame " << k;
  std::vector<double> values;
  const auto out = h.outputs_as<Scalar>("value");
  for (const auto& s : out) values.push_back(s->value);
  if (unit && !out.empty()) *unit = out.front()->unit;
  return values;
}

TEST(SimSignal, RampAndStepWithoutNoiseAreTheLevelsAndTheStreamEndsAfterCount) {
  std::string unit;
  const auto ramp = readings("{start: 1, end: 2, change_frame: 3, ramp_frames: 4, unit: bar, count: 9}", 9, &unit);
  EXPECT_EQ(ramp, (std::vector<double>{1, 1, 1, 1, 1.25, 1.5, 1.75, 2, 2}));
  EXPECT_EQ(unit, "bar");
  const auto step = readings("{start: 5, end: -1, change_frame: 2, count: 4}", 4);
  EXPECT_EQ(step, (std::vector<double>{5, 5, -1, -1}));

  ScratchDir dir;
  auto h = make_stage("stage: sim.signal\nparams: {count: 2, rate_hz: 20}\n", dir.path());
  EXPECT_TRUE(h.run_frame());
  EXPECT_TRUE(h.run_frame());
  EXPECT_FALSE(h.run_frame()) << "the stream ends after count readings";
  const auto& packets = h.outputs("value");
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(packets[0].timestamp_ns(), 0);
  EXPECT_EQ(packets[1].timestamp_ns(), 50'000'000) << "reading k at k / rate_hz";
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 2);
}

TEST(SimSignal, TheNoiseIsGaussianOfItsSigmaAndFixedByTheSeed) {
  constexpr int kFrames = 4000;
  const std::string params = "{start: 1.013, end: 1.013, noise_sigma: 0.01, count: 4000, seed: ";
  const auto a = readings(params + "3}", kFrames);
  const auto again = readings(params + "3}", kFrames);
  const auto other = readings(params + "4}", kFrames);
  EXPECT_EQ(a, again) << "one seed, the same readings";
  EXPECT_NE(a, other);
  double sum = 0, sum2 = 0;
  int beyond_3_sigma = 0;
  for (double v : a) {
    sum += v - 1.013;
    sum2 += (v - 1.013) * (v - 1.013);
    if (std::abs(v - 1.013) > 0.03) ++beyond_3_sigma;
  }
  const double mean = sum / kFrames, sigma = std::sqrt(sum2 / kFrames - mean * mean);
  EXPECT_LT(std::abs(mean), 4 * 0.01 / std::sqrt(kFrames)) << mean;
  EXPECT_NEAR(sigma, 0.01, 0.0006) << "sample sigma";
  EXPECT_LT(beyond_3_sigma, 30) << "a Gaussian has 0.27 % beyond 3 sigma (11 of 4000)";
}

TEST(SimSignal, BadParametersAreNamed) {
  ScratchDir dir;
  for (const auto& [params, key] : std::vector<std::pair<std::string, std::string>>{
           {"{count: 0}", "count"}, {"{noise_sigma: -1}", "noise_sigma"}, {"{ramp_frames: 1.5}", "ramp_frames"},
           {"{change_frme: 3}", "change_frame"}}) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build) does not capture structured bindings.
    const std::string message =
        error_of([&, yaml = params] { make_stage("stage: sim.signal\nparams: " + yaml + "\n", dir.path()); });
    EXPECT_NE(message.find(key), std::string::npos) << message;
    EXPECT_NE(message.find("harness YAML:2:"), std::string::npos) << message;
  }
}

}  // namespace
