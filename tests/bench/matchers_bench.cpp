// The dense matchers side by side in one run, on the Middlebury cones pair of the shared data
// (450x375 grey, and resized to 320x240 with INTER_AREA), one full match per iteration:
//
//   BM_Matcher/<matcher>/<size>/<disparities>/<threads>
//     matcher 0 stereo.gc, data_term bt (gc::GcMatcher, the stage's other defaults)
//             1 stereo.gc, data_term census (the stage's default)
//             2 stereo.sgm (sgm::SgmMatcher, the stage's defaults: census 5x5, 8 paths, median)
//             3 OpenCV cv::StereoSGBM (stereo.sgbm's defaults: block 5, P1 200, P2 800, MODE_SGBM)
//             4 stereo.gc, data_term rank      5 stereo.gc, data_term zncc
//             6 stereo.sgm, data_term rank     7 stereo.sgm, data_term zncc
//             8 stereo.support_points + stereo.sgm with its prior and spread (both stages' defaults:
//               support::SupportMatcher, the triangulation, then sgm::SgmMatcher; the time of all three)
//             9 stereo.gc with search: support_points (census; the support points, the triangulation
//               and the banded graph cuts, the time of all three)
//            10 stereo.sgm with the gradient term (census + gradient_weight 1, gradient_truncation
//               4, as pipelines/measurement/sgm-gradient.yaml)
//     (the other options at the stage's defaults: the data terms' cost of preparing and reading;
//     stereo.gc's lambda and stereo.sgm's p2 scaled to the width as the stages do)
//     size 0 = 320x240, 1 = 450x375; threads: cv::setNumThreads (the run's --threads caps it the
//     same way). stereo.gc runs its max-flow strips, move setup and data costs on those threads
//     (the same map at any count).
//   Counter bad_nonocc_percent: error > 1 px on the nonocc mask (invalid counted as bad) at
//   450x375; the GT is 1/4 px, scaled to the size.
// The ratio of a matcher's time to OpenCV SGBM's at the same size and threads is the comparison.
//
// Run: build/bin/visionpipe_matchers_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <iostream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gc_matcher.hpp"
#include "matcher_common.hpp"
#include "sgm_matcher.hpp"
#include "support_matcher.hpp"

namespace {

namespace fs = std::filesystem;
namespace gc = visionpipe::stereo::gc;
namespace sgm = visionpipe::stereo::sgm;
namespace support = visionpipe::stereo::support;
using visionpipe::stereo::DataTerm;

bool is_graph_cut(int matcher) { return matcher <= 1 || matcher == 4 || matcher == 5 || matcher == 9; }

DataTerm term_of(int matcher) {
  switch (matcher) {
    case 0: return DataTerm::kBirchfieldTomasi;
    case 4: case 6: return DataTerm::kRank;
    case 5: case 7: return DataTerm::kZncc;
    default: return DataTerm::kCensus;
  }
}

fs::path cones_dir() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return fs::path(env) / "middlebury2003/cones";
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data" / "middlebury2003" / "cones";
}

struct Pair {
  cv::Mat left, right, gt, nonocc;  // grey; gt and nonocc at 450x375 only
  bool ok = false;
};

const Pair& pair_of(int size) {
  static Pair pairs[2];
  static bool loaded = false;
  if (!loaded) {
    loaded = true;
    Pair full;
    full.left = cv::imread((cones_dir() / "im2.ppm").string(), cv::IMREAD_GRAYSCALE);
    full.right = cv::imread((cones_dir() / "im6.ppm").string(), cv::IMREAD_GRAYSCALE);
    full.gt = cv::imread((cones_dir() / "disp2.pgm").string(), cv::IMREAD_GRAYSCALE);
    full.nonocc = cv::imread((cones_dir() / "nonocc.png").string(), cv::IMREAD_GRAYSCALE);
    full.ok = !full.left.empty() && !full.right.empty() && !full.gt.empty() && !full.nonocc.empty();
    if (full.ok) {
      Pair small;
      cv::resize(full.left, small.left, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
      cv::resize(full.right, small.right, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
      small.ok = true;
      pairs[0] = small;
    } else {
      std::cerr << "matchers_bench: cones not found in " << cones_dir() << " (set VISIONPIPE_DATA)\n";
    }
    pairs[1] = full;
  }
  return pairs[size];
}

double bad_nonocc_percent(const cv::Mat& disparity, const Pair& p) {
  int counted = 0, bad = 0;
  for (int y = 0; y < p.gt.rows; ++y)
    for (int x = 0; x < p.gt.cols; ++x) {
      if (p.nonocc.at<unsigned char>(y, x) != 255 || p.gt.at<unsigned char>(y, x) == 0) continue;
      ++counted;
      const float d = disparity.at<float>(y, x);
      bad += !std::isfinite(d) || std::abs(d - p.gt.at<unsigned char>(y, x) / 4.0) > 1.0;
    }
  return 100.0 * bad / std::max(counted, 1);
}

void BM_Matcher(benchmark::State& state) {
  const int matcher = static_cast<int>(state.range(0)), size = static_cast<int>(state.range(1));
  const int disparities = static_cast<int>(state.range(2)), threads = static_cast<int>(state.range(3));
  const Pair& p = pair_of(size);
  if (!p.ok) return state.SkipWithError("cones not found (set VISIONPIPE_DATA)");
  const int previous_threads = cv::getNumThreads();
  cv::setNumThreads(threads);
  cv::Mat disparity;
  gc::GcMatcher graph_cut;
  sgm::SgmMatcher semi_global;
  auto sgbm = cv::StereoSGBM::create(0, disparities, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM);
  gc::GcOptions gc_options;
  gc_options.num_disparities = disparities;
  gc_options.data_term = term_of(matcher);
  // As the stages scale them (matcher_common.hpp): stereo.gc's lambda given at 450 px, stereo.sgm's p2 at 320.
  gc_options.lambda = visionpipe::stereo::scaled_to_width(gc_options.lambda, p.left.cols, 450);
  sgm::SgmOptions sgm_options;
  sgm_options.num_disparities = disparities;
  sgm_options.data_term = term_of(matcher);
  sgm_options.p2 = std::max(sgm_options.p1, visionpipe::stereo::scaled_to_width(sgm_options.p2, p.left.cols, 320));
  if (matcher == 10) sgm_options.gradient = {1.0, 4};
  support::SupportMatcher support_matcher;
  support::SupportOptions support_options;
  support_options.num_disparities = disparities;
  std::vector<support::SupportPoint> points;
  cv::Mat prior, spread;
  for (auto _ : state) {
    if (is_graph_cut(matcher)) {
      const bool banded = matcher == 9;
      if (banded) {
        support_matcher.match(p.left, p.right, support_options, points);
        support::triangulated_prior(points, p.left.size(), prior, &spread);
      }
      const gc::GcResult r =
          graph_cut.match(p.left, p.right, gc_options, {}, banded ? &prior : nullptr, banded ? &spread : nullptr);
      r.labels.convertTo(disparity, CV_32F);
    } else if (matcher == 8) {
      support_matcher.match(p.left, p.right, support_options, points);
      support::triangulated_prior(points, p.left.size(), prior, &spread);
      semi_global.match(p.left, p.right, sgm_options, disparity, &prior, &spread);
    } else if (matcher != 3) {
      semi_global.match(p.left, p.right, sgm_options, disparity);
    } else {
      cv::Mat fixed;
      sgbm->compute(p.left, p.right, fixed);
      fixed.convertTo(disparity, CV_32F, 1.0 / 16);
      disparity.setTo(-std::numeric_limits<float>::infinity(), fixed < 0);
    }
    benchmark::DoNotOptimize(disparity.data);
  }
  if (size == 1) state.counters["bad_nonocc_percent"] = bad_nonocc_percent(disparity, p);
  cv::setNumThreads(previous_threads);
}
BENCHMARK(BM_Matcher)
    ->ArgNames({"gc_bt0_census1_rank4_zncc5_sgm2_rank6_zncc7_prior8_gc_prior9_sgm_gradient10_opencv_sgbm3", "qvga0_450x375_1", "disparities",
                "threads"})
    ->ArgsProduct({{0, 1, 9, 4, 5, 2, 6, 7, 3}, {0}, {16}, {1, 2}})
    ->ArgsProduct({{2, 6, 7, 8, 10, 3}, {0, 1}, {64}, {1, 2}})
    ->ArgsProduct({{0, 1, 9, 4, 5}, {1}, {64}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
