// stereo.gc's matcher (gc::GcMatcher, the library the stage runs) on Middlebury tsukuba from the
// shared data folder, against OpenCV's SGBM and BM called directly on the same images, and with
// both max-flow solvers (the measurement that decided for the own one).
//
//   BM_GraphCut/<size>/<solver>/<disparities>/<threads>/<band>
//                                 one full match per iteration (data costs, winner-take-all start,
//                                 expansion cycles with the stage's defaults at 320 px wide: census,
//                                 truncated linear, lambda 7 x 320 / 450 = 5, edge factor 3, 2 cycles),
//                                 16 disparities (also 32 at 320x240); size 320x240 = tsukuba resized with INTER_AREA
//                                 (issue 5's speed goal: <= 1 s there; issue 20's: <= 0.25 s on two
//                                 cores), full = 384x288; threads: cv::setNumThreads, as the run's
//                                 --threads (the boost solver runs its cuts on one thread);
//                                 band 1: the stage's default search: support_points (support
//                                 points matched and triangulated, each pixel's band searched; the
//                                 time of all of it), band 0: search: full.
//                                 Counters: moves, ms_per_move (wall), bad_nonocc_percent (full size
//                                 only: error > 1 px on the nonocc mask), memory_bytes (held by
//                                 the matcher), energy (final, grey levels).
//   BM_OpenCvSgbm/<size>/<threads> cv::StereoSGBM (block 5, P1 = 200, P2 = 800, 16 disparities),
//   BM_OpenCvBm/<size>            cv::StereoBM (block 11): the ratio GC / OpenCV is the ratio of
//                                 the reported times.
//   BM_MiddleburyAccuracy/<pair>  the accuracy table on all six Middlebury pairs of the shared data
//                                 (see below): counters gc_colour_bad_percent,
//                                 gc_grey_bad_percent, sgbm_bad_percent; ~1 min in all.
// BM_OpenCvBm and BM_MiddleburyAccuracy run on OpenCV's default thread count (all cores).
//
// Run: build/bin/visionpipe_gc_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gc_matcher.hpp"
#include "support_matcher.hpp"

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

// cv::setNumThreads for one benchmark (the run's --threads sets it the same way), then back.
struct OpenCvThreads {
  int previous = cv::getNumThreads();
  explicit OpenCvThreads(int n) { cv::setNumThreads(n); }
  ~OpenCvThreads() { cv::setNumThreads(previous); }
};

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
  o.lambda = 5;  // 7 given at 450 px, scaled to 320 as the stage does
  o.max_cycles = 2;
  o.solver = state.range(1) == 0 ? gc::Solver::kOwn : gc::Solver::kBoost;
  const OpenCvThreads threads(static_cast<int>(state.range(3)));
  const bool banded = state.range(4) == 1;
  gc::GcMatcher matcher;
  gc::GcResult result;
  visionpipe::stereo::support::SupportMatcher support_matcher;
  visionpipe::stereo::support::SupportOptions support_options;  // stereo.gc's: its range, census 5x5
  support_options.num_disparities = o.num_disparities;
  std::vector<visionpipe::stereo::support::SupportPoint> points;
  cv::Mat prior, spread;
  double total_ms = 0;
  std::int64_t moves = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    if (banded) {
      support_matcher.match(im.left, im.right, support_options, points);
      visionpipe::stereo::support::triangulated_prior(points, im.left.size(), prior, &spread);
    }
    result = matcher.match(im.left, im.right, o, {}, banded ? &prior : nullptr, banded ? &spread : nullptr);
    benchmark::DoNotOptimize(result.labels.data);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    moves += result.moves;
  }
  state.counters["moves"] = result.moves;
  state.counters["ms_per_move"] = moves > 0 ? total_ms / static_cast<double>(moves) : 0.0;
  state.counters["memory_bytes"] = static_cast<double>(matcher.memory_bytes());
  state.counters["energy"] = result.final_energy();
  state.counters["searched_labels"] = result.searched_labels;
  if (state.range(0) == 0 && o.num_disparities == 16) state.counters["bad_nonocc_percent"] = bad_nonocc_percent(result.labels, im);
}
BENCHMARK(BM_GraphCut)
    ->ArgNames({"full0_qvga1", "boost", "disparities", "threads", "band"})
    ->Args({1, 0, 16, 1, 1})
    ->Args({1, 0, 16, 2, 1})
    ->Args({1, 0, 16, 1, 0})
    ->Args({1, 0, 16, 2, 0})
    ->Args({1, 0, 32, 1, 1})
    ->Args({1, 0, 32, 2, 1})
    ->Args({1, 0, 32, 1, 0})
    ->Args({1, 0, 32, 2, 0})
    ->Args({0, 0, 16, 1, 1})
    ->Args({0, 0, 16, 2, 1})
    ->Args({0, 0, 16, 1, 0})
    ->Args({0, 0, 16, 2, 0})
    ->Args({1, 1, 16, 1, 0})
    ->Args({0, 1, 16, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_OpenCvSgbm(benchmark::State& state) {
  const Images& im = images(static_cast<int>(state.range(0)));
  if (!im.ok) return state.SkipWithError("tsukuba not found (set VISIONPIPE_DATA)");
  const OpenCvThreads threads(static_cast<int>(state.range(1)));
  auto sgbm = cv::StereoSGBM::create(0, 16, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM);
  cv::Mat disparity;
  for (auto _ : state) {
    sgbm->compute(im.gray_left, im.gray_right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}
BENCHMARK(BM_OpenCvSgbm)
    ->ArgNames({"full0_qvga1", "threads"})
    ->ArgsProduct({{1, 0}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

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

// The accuracy table of the notes: every Middlebury pair of the shared data, GC with the stage's
// defaults (colour and grey input, the pair's exact range) against OpenCV SGBM (grey, block 5,
// P1 = 200, P2 = 800, the range rounded up to a multiple of 16). Error > 1 px, invalid = bad, on
// the nonocc mask where the pair has one, else on every pixel with ground truth. One iteration:
// the time is GC's on the colour pair.
struct Scene {
  const char* name;
  const char* folder;
  const char* left;
  const char* right;
  const char* gt;
  double gt_scale;
  int gc_disparities, sgbm_disparities;
  bool has_mask;
};
const Scene kScenes[] = {
    {"tsukuba", "middlebury2001/tsukuba", "scene1.row3.col3.ppm", "scene1.row3.col4.ppm", "truedisp.row3.col3.pgm",
     16, 16, 16, true},
    {"venus", "middlebury2001/venus", "im2.ppm", "im6.ppm", "disp2.pgm", 8, 20, 32, true},
    {"sawtooth", "middlebury2001/sawtooth", "im2.ppm", "im6.ppm", "disp2.pgm", 8, 20, 32, false},
    {"map", "middlebury2001/map", "im0.pgm", "im1.pgm", "disp0.pgm", 8, 30, 32, false},
    {"cones", "middlebury2003/cones", "im2.ppm", "im6.ppm", "disp2.pgm", 4, 60, 64, true},
    {"teddy", "middlebury2003/teddy", "im2.ppm", "im6.ppm", "disp2.pgm", 4, 60, 64, true},
};

// Percentage of evaluated pixels off by more than 1 px; `disparity(x, y)` < 0 = invalid.
template <class Get>
double bad_percent(const cv::Mat& gt, const cv::Mat& mask, double scale, Get disparity) {
  int counted = 0, bad = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      if (gt.at<unsigned char>(y, x) == 0 || (!mask.empty() && mask.at<unsigned char>(y, x) != 255)) continue;
      ++counted;
      const double d = disparity(x, y);
      bad += d < 0 || std::abs(d - gt.at<unsigned char>(y, x) / scale) > 1.0;
    }
  return 100.0 * bad / std::max(counted, 1);
}

void BM_MiddleburyAccuracy(benchmark::State& state) {
  const Scene& s = kScenes[state.range(0)];
  const fs::path dir = tsukuba_dir().parent_path().parent_path() / s.folder;
  const cv::Mat left = cv::imread((dir / s.left).string(), cv::IMREAD_COLOR);
  const cv::Mat right = cv::imread((dir / s.right).string(), cv::IMREAD_COLOR);
  const cv::Mat gt = cv::imread((dir / s.gt).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat mask = s.has_mask ? cv::imread((dir / "nonocc.png").string(), cv::IMREAD_GRAYSCALE) : cv::Mat();
  if (left.empty() || right.empty() || gt.empty() || (s.has_mask && mask.empty()))
    return state.SkipWithError(("pair not found in " + dir.string()).c_str());
  state.SetLabel(s.name);
  gc::GcOptions o;  // the stage's defaults
  o.num_disparities = s.gc_disparities;
  gc::GcMatcher matcher;
  gc::GcResult colour;
  for (auto _ : state) colour = matcher.match(left, right, o);
  auto labels_of = [](const gc::GcResult& r) { return [&r](int x, int y) { return double(r.labels.at<short>(y, x)); }; };
  state.counters["gc_colour_bad_percent"] = bad_percent(gt, mask, s.gt_scale, labels_of(colour));
  cv::Mat gray_left, gray_right;
  cv::cvtColor(left, gray_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right, gray_right, cv::COLOR_BGR2GRAY);
  const gc::GcResult gray = matcher.match(gray_left, gray_right, o);
  state.counters["gc_grey_bad_percent"] = bad_percent(gt, mask, s.gt_scale, labels_of(gray));
  cv::Mat fixed;
  cv::StereoSGBM::create(0, s.sgbm_disparities, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM)
      ->compute(gray_left, gray_right, fixed);
  state.counters["sgbm_bad_percent"] = bad_percent(gt, mask, s.gt_scale, [&](int x, int y) {
    const short v = fixed.at<short>(y, x);
    return v < 0 ? -1.0 : v / 16.0;
  });
}
BENCHMARK(BM_MiddleburyAccuracy)->DenseRange(0, 5)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
