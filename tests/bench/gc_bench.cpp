// stereo.gc's matcher (gc::GcMatcher, the library the stage runs) on Middlebury tsukuba from the
// shared data folder, against OpenCV's SGBM and BM called directly on the same images, and with
// both max-flow solvers (the measurement that decided for the own one).
//
//   BM_GraphCut/<size>/<solver>   one full match per iteration (data costs, winner-take-all start,
//                                 expansion cycles with the stage's defaults: lambda 10, 3 cycles),
//                                 16 disparities (also 32 at 320x240); size 320x240 = tsukuba resized with INTER_AREA
//                                 (issue 5's speed goal: <= 1 s there), full = 384x288.
//                                 Counters: moves, ms_per_move (wall), bad_nonocc_percent (full size
//                                 only: error > 1 px on the nonocc mask), memory_bytes (held by
//                                 the matcher), energy (final, grey levels).
//   BM_OpenCvSgbm/<size>          cv::StereoSGBM (block 5, P1 = 200, P2 = 800, 16 disparities),
//   BM_OpenCvBm/<size>            cv::StereoBM (block 11): the ratio GC / OpenCV is the ratio of
//                                 the reported times.
// All single-threaded work: the GC code uses one thread; OpenCV's matchers may use more.
//
// Run: build/bin/visionpipe_gc_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gc_matcher.hpp"

namespace {

namespace fs = std::filesystem;
namespace gc = visionpipe::stereo::gc;

fs::path tsukuba_dir() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return fs::path(env) / "middlebury2001/tsukuba";
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data" / "middlebury2001" / "tsukuba";
}

struct Images {
  cv::Mat left, right, gray_left, gray_right, gt, nonocc;
  bool ok = false;
};

// size 0 = full 384x288, 1 = 320x240.
const Images& images(int size) {
  static Images sets[2];
  static bool loaded = false;
  if (!loaded) {
    loaded = true;
    const fs::path dir = tsukuba_dir();
    Images full;
    full.left = cv::imread((dir / "scene1.row3.col3.ppm").string(), cv::IMREAD_COLOR);
    full.right = cv::imread((dir / "scene1.row3.col4.ppm").string(), cv::IMREAD_COLOR);
    full.gt = cv::imread((dir / "truedisp.row3.col3.pgm").string(), cv::IMREAD_GRAYSCALE);
    full.nonocc = cv::imread((dir / "nonocc.png").string(), cv::IMREAD_GRAYSCALE);
    full.ok = !full.left.empty() && !full.right.empty() && !full.gt.empty() && !full.nonocc.empty();
    if (full.ok) {
      cv::cvtColor(full.left, full.gray_left, cv::COLOR_BGR2GRAY);
      cv::cvtColor(full.right, full.gray_right, cv::COLOR_BGR2GRAY);
      Images small;
      cv::resize(full.left, small.left, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
      cv::resize(full.right, small.right, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
      cv::cvtColor(small.left, small.gray_left, cv::COLOR_BGR2GRAY);
      cv::cvtColor(small.right, small.gray_right, cv::COLOR_BGR2GRAY);
      small.ok = true;
      sets[1] = small;
    } else {
      std::cerr << "gc_bench: tsukuba not found in " << dir << " (set VISIONPIPE_DATA)\n";
    }
    sets[0] = full;
  }
  return sets[size];
}

double bad_nonocc_percent(const cv::Mat& labels, const Images& im) {
  int counted = 0, bad = 0;
  for (int y = 0; y < im.gt.rows; ++y)
    for (int x = 0; x < im.gt.cols; ++x) {
      if (im.nonocc.at<unsigned char>(y, x) != 255 || im.gt.at<unsigned char>(y, x) == 0) continue;
      ++counted;
      bad += std::abs(labels.at<short>(y, x) - im.gt.at<unsigned char>(y, x) / 16.0) > 1.0;
    }
  return 100.0 * bad / counted;
}

void BM_GraphCut(benchmark::State& state) {
  const Images& im = images(static_cast<int>(state.range(0)));
  if (!im.ok) return state.SkipWithError("tsukuba not found (set VISIONPIPE_DATA)");
  gc::GcOptions o;  // the stage's defaults
  o.num_disparities = static_cast<int>(state.range(2));
  o.lambda = 10;
  o.max_cycles = 3;
  o.solver = state.range(1) == 0 ? gc::Solver::kOwn : gc::Solver::kBoost;
  gc::GcMatcher matcher;
  gc::GcResult result;
  double total_ms = 0;
  std::int64_t moves = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    result = matcher.match(im.left, im.right, o);
    benchmark::DoNotOptimize(result.labels.data);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    moves += result.moves;
  }
  state.counters["moves"] = result.moves;
  state.counters["ms_per_move"] = moves > 0 ? total_ms / static_cast<double>(moves) : 0.0;
  state.counters["memory_bytes"] = static_cast<double>(matcher.memory_bytes());
  state.counters["energy"] = result.final_energy();
  if (state.range(0) == 0 && o.num_disparities == 16) state.counters["bad_nonocc_percent"] = bad_nonocc_percent(result.labels, im);
}
BENCHMARK(BM_GraphCut)
    ->ArgNames({"full0_qvga1", "boost", "disparities"})
    ->Args({1, 0, 16})
    ->Args({1, 0, 32})
    ->Args({0, 0, 16})
    ->Args({1, 1, 16})
    ->Args({0, 1, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OpenCvSgbm(benchmark::State& state) {
  const Images& im = images(static_cast<int>(state.range(0)));
  if (!im.ok) return state.SkipWithError("tsukuba not found (set VISIONPIPE_DATA)");
  auto sgbm = cv::StereoSGBM::create(0, 16, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity;
  for (auto _ : state) {
    sgbm->compute(im.gray_left, im.gray_right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}
BENCHMARK(BM_OpenCvSgbm)->ArgName("full0_qvga1")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvBm(benchmark::State& state) {
  const Images& im = images(static_cast<int>(state.range(0)));
  if (!im.ok) return state.SkipWithError("tsukuba not found (set VISIONPIPE_DATA)");
  auto bm = cv::StereoBM::create(16, 11);
  cv::Mat disparity;
  for (auto _ : state) {
    bm->compute(im.gray_left, im.gray_right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}
BENCHMARK(BM_OpenCvBm)->ArgName("full0_qvga1")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
