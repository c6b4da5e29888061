// Stereo matchers through the framework against OpenCV called directly, on Middlebury tsukuba
// (384x288, 16 disparities; read from the shared data folder, never from the repository).
//
// BM_Framework_vs_Direct/<matcher>/threads:<n> runs, in each benchmark iteration, the same number
// of frames twice, interleaved so that load from other processes hits both alike:
//   framework  a pipeline  source -> stereo.bm | stereo.sgbm (the real plugin) -> sink, run by the
//              executor (core::run_pipeline, <n> threads); the source re-emits the same shared
//              gray pair every frame, so no decoding is timed; the stage converts OpenCV's
//              CV_16S output to float pixels, which is part of what it does.
//   direct     matcher->compute(left, right, disparity16) with the same parameters;
//   direct_float  the same plus disparity16.convertTo(CV_32F, 1/16), what a user needs for pixels
//              (without marking invalid pixels, which the stage also does).
// Counters (per frame): framework_ms (wall time of the whole run, setup and close included),
// stage_ms (the executor's own timing of the matcher's process()), direct_ms, direct_float_ms;
// ratio = framework_ms / direct_ms (goal <= 1.05), ratio_float = framework_ms / direct_float_ms.
// OpenCV's matchers parallelise with TBB, inside the executor's arena when run by the framework,
// so threads:1 also limits the matcher to one core there.
// The first frame of the framework's output is checked bit-identical to the direct result.
//
// Run: build/bin/visionpipe_stereo_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/visionpipe.hpp>

#include "host_stage.hpp"
#include "pipeline_builder.hpp"

namespace {

using vp_test::host_stage;

namespace fs = std::filesystem;
using visionpipe::Disparity;
using visionpipe::Image;
using visionpipe::ProcessContext;
using Clock = std::chrono::steady_clock;

fs::path data_dir() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return env;
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
}

struct Inputs {
  std::shared_ptr<const Image> left, right;
  std::uint64_t frames = 0;  // frames the source emits per run
  bool ok = false;
};
Inputs g_in;

struct SinkLog {
  std::uint64_t frames = 0;
  cv::Mat first;  // the first disparity of the run (a deep copy), for the identity check
};
SinkLog g_sink;

class PairSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<Image> kLeft{"left", "tsukuba left, gray"};
  static constexpr visionpipe::OutputPort<Image> kRight{"right", "tsukuba right, gray"};
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() >= g_in.frames) return ctx.end_of_stream();
    ctx.put_shared(kLeft, g_in.left);
    ctx.put_shared(kRight, g_in.right);
  }
};

class DisparitySink final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<Disparity> kIn{"disparity", "the matcher's output"};
  void process(ProcessContext& ctx) override {
    const Disparity& d = ctx.require(kIn);
    if (g_sink.frames++ == 0) g_sink.first = d.values.clone();
  }
};

visionpipe::core::Registry& registry() {
  static visionpipe::core::Registry* r = [] {
    auto* reg = new visionpipe::core::Registry();
    reg->load_file(fs::path(VISIONPIPE_PLUGIN_DIR) / "visionpipe-stereo.so");
    reg->add_stage(host_stage("bench.pair", visionpipe::Contract{}.output(PairSource::kLeft).output(PairSource::kRight),
                              [] { return std::make_unique<PairSource>(); }));
    reg->add_stage(host_stage("bench.sink", visionpipe::Contract{}.input(DisparitySink::kIn),
                              [] { return std::make_unique<DisparitySink>(); }));
    for (const auto& e : reg->errors()) std::cerr << "plugin load error: " << e.message << "\n";
    return reg;
  }();
  return *r;
}

bool load_inputs() {
  if (g_in.ok) return true;
  const fs::path dir = data_dir() / "middlebury2001" / "tsukuba";
  const cv::Mat l = cv::imread((dir / "scene1.row3.col3.ppm").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat r = cv::imread((dir / "scene1.row3.col4.ppm").string(), cv::IMREAD_GRAYSCALE);
  if (l.empty() || r.empty()) return false;
  g_in.left = std::make_shared<const Image>(Image{l, "left"});
  g_in.right = std::make_shared<const Image>(Image{r, "right"});
  g_in.ok = true;
  return true;
}

// The stage's output for OpenCV's fixed-point map, as the stage documents it.
bool identical(const cv::Mat& ours, const cv::Mat& fixed) {
  if (ours.size() != fixed.size() || ours.type() != CV_32FC1) return false;
  for (int y = 0; y < fixed.rows; ++y)
    for (int x = 0; x < fixed.cols; ++x) {
      const short v = fixed.at<short>(y, x);
      const float expected = v < 0 ? Disparity::kInvalid : static_cast<float>(v) / 16.0f;
      if (std::memcmp(&expected, &ours.at<float>(y, x), sizeof expected) != 0) return false;
    }
  return true;
}

struct MatcherCase {
  const char* stage;
  std::map<std::string, visionpipe::ParamValue> params;
  cv::Ptr<cv::StereoMatcher> direct;
  std::uint64_t frames_per_run;
};

MatcherCase make_case(int which) {
  if (which == 0)
    return {"stereo.bm",
            {{"num_disparities", std::int64_t{16}}, {"block_size", std::int64_t{11}}},
            cv::StereoBM::create(16, 11),
            100};
  // The stage's other defaults: disp12_max_diff 1, pre_filter_cap 15, uniqueness_ratio 10.
  return {"stereo.sgbm",
          {{"num_disparities", std::int64_t{16}}, {"block_size", std::int64_t{5}}, {"p1", std::int64_t{200}},
           {"p2", std::int64_t{800}}},
          cv::StereoSGBM::create(0, 16, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM),
          30};
}

// Args: matcher (0 = BM, 1 = SGBM), executor threads.
void BM_Framework_vs_Direct(benchmark::State& state) {
  if (!load_inputs()) {
    state.SkipWithError(("shared data not found under " + data_dir().string() + " (set VISIONPIPE_DATA)").c_str());
    return;
  }
  MatcherCase c = make_case(static_cast<int>(state.range(0)));
  state.SetLabel(c.stage);
  g_in.frames = c.frames_per_run;
  visionpipe_test::PipelineBuilder b(registry(), "stereo-bench");
  b.node("pair", "bench.pair");
  b.node("match", c.stage, c.params, {{"left", "pair.left"}, {"right", "pair.right"}});
  b.node("sink", "bench.sink", {}, {{"disparity", "match.disparity"}});
  visionpipe::core::RunOptions options;
  options.threads = static_cast<int>(state.range(1));

  cv::Mat fixed;
  c.direct->compute(g_in.left->mat, g_in.right->mat, fixed);  // warm-up, and the reference map
  double framework_s = 0, direct_s = 0, direct_float_s = 0, stage_ms_sum = 0;
  cv::Mat as_float;
  std::uint64_t frames = 0;
  for (auto _ : state) {
    g_sink = {};
    auto t0 = Clock::now();
    const auto result = visionpipe::core::run_pipeline(b.pipeline(), registry(), options);
    framework_s += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!result.ok) {
      state.SkipWithError(result.failure->str().c_str());
      return;
    }
    for (const auto& t : result.timing)
      if (t.node_id == "match") stage_ms_sum += t.total_ms;
    if (g_sink.frames != c.frames_per_run || !identical(g_sink.first, fixed)) {
      state.SkipWithError("the framework's disparity differs from OpenCV's");
      return;
    }
    t0 = Clock::now();
    for (std::uint64_t f = 0; f < c.frames_per_run; ++f) {
      c.direct->compute(g_in.left->mat, g_in.right->mat, fixed);
      benchmark::DoNotOptimize(fixed.data);
    }
    direct_s += std::chrono::duration<double>(Clock::now() - t0).count();
    t0 = Clock::now();
    for (std::uint64_t f = 0; f < c.frames_per_run; ++f) {
      c.direct->compute(g_in.left->mat, g_in.right->mat, fixed);
      fixed.convertTo(as_float, CV_32F, 1.0 / 16);
      benchmark::DoNotOptimize(as_float.data);
    }
    direct_float_s += std::chrono::duration<double>(Clock::now() - t0).count();
    frames += c.frames_per_run;
  }
  const double n = static_cast<double>(frames);
  state.counters["framework_ms"] = 1e3 * framework_s / n;
  state.counters["direct_ms"] = 1e3 * direct_s / n;
  state.counters["stage_ms"] = stage_ms_sum / n;
  state.counters["direct_float_ms"] = 1e3 * direct_float_s / n;
  state.counters["ratio"] = framework_s / direct_s;
  state.counters["ratio_float"] = framework_s / direct_float_s;
}
BENCHMARK(BM_Framework_vs_Direct)
    ->ArgNames({"sgbm", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
