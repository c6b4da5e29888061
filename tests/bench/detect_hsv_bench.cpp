// detect.hsv's segmentation (HsvSegment::detect, compiled in from plugins/detect/hsv.cpp) against
// the same steps with OpenCV called directly, at 640x480.
//
// Image: a noisy grey background (uniform 80..120 per channel) with 12 orange discs of radius 6..40
// px and 200 orange specks, fixed seed. Both sides do: BGR -> HSV, threshold, opening 3x3 and
// closing 5x5 (elliptic), 8-connected components with statistics, area filter (>= 20 px). The
// stage also sorts the regions, builds the Detections and writes the kept-regions mask (one pass
// over the label image), which the direct version does not.
//   BM_HsvStage/<wrap>     the stage; wrap 1 = a hue range across 0 ([170, 25]: 2 boxes in
//                          cv::inRange terms), wrap 0 = [5, 25]
//   BM_HsvDirect/<wrap>    cv::cvtColor + cv::inRange (twice, OR-ed, for the wrapped range) +
//                          cv::morphologyEx x 2 + cv::connectedComponentsWithStats
// Counters: regions (found per frame, checked equal on both sides).
//
// Run: build/bin/visionpipe_detect_hsv_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "hsv.hpp"

namespace {

using visionpipe::detect::HsvSegment;

cv::Mat scene() {
  static const cv::Mat image = [] {
    cv::RNG rng(42);
    cv::Mat im(480, 640, CV_8UC3);
    rng.fill(im, cv::RNG::UNIFORM, cv::Scalar::all(80), cv::Scalar::all(121));
    for (int i = 0; i < 12; ++i)
      cv::circle(im, {rng.uniform(50, 590), rng.uniform(50, 430)}, rng.uniform(6, 41), cv::Scalar(0, 128, 255), cv::FILLED);
    for (int i = 0; i < 200; ++i) im.at<cv::Vec3b>(rng.uniform(0, 480), rng.uniform(0, 640)) = cv::Vec3b(0, 128, 255);
    return im;
  }();
  return image;
}

HsvSegment::Params params(bool wrap) {
  HsvSegment::Params p;
  p.hue = wrap ? std::vector<int>{170, 25} : std::vector<int>{5, 25};
  p.saturation = {100, 255};
  p.value = {100, 255};
  p.open_kernel_px = 3;
  p.close_kernel_px = 5;
  p.kernel_shape = "ellipse";
  p.min_area_px = 20;
  p.max_regions = 1000;
  return p;
}

void BM_HsvStage(benchmark::State& state) {
  const bool wrap = state.range(0) != 0;
  HsvSegment stage(params(wrap));
  const cv::Mat image = scene();
  cv::Mat mask;
  size_t regions = 0;
  for (auto _ : state) {
    const auto d = stage.detect(image, mask);
    regions = d.items.size();
    benchmark::DoNotOptimize(d.items.data());
  }
  state.counters["regions"] = static_cast<double>(regions);
}

void BM_HsvDirect(benchmark::State& state) {
  const bool wrap = state.range(0) != 0;
  const cv::Mat image = scene();
  const cv::Mat open_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  const cv::Mat close_kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::Mat hsv, mask, upper, opened, closed, labels, stats, centroids;
  size_t regions = 0;
  for (auto _ : state) {
    cv::cvtColor(image, hsv, cv::COLOR_BGR2HSV);
    if (wrap) {
      cv::inRange(hsv, cv::Scalar(170, 100, 100), cv::Scalar(179, 255, 255), mask);
      cv::inRange(hsv, cv::Scalar(0, 100, 100), cv::Scalar(25, 255, 255), upper);
      cv::bitwise_or(mask, upper, mask);
    } else {
      cv::inRange(hsv, cv::Scalar(5, 100, 100), cv::Scalar(25, 255, 255), mask);
    }
    cv::morphologyEx(mask, opened, cv::MORPH_OPEN, open_kernel);
    cv::morphologyEx(opened, closed, cv::MORPH_CLOSE, close_kernel);
    const int n = cv::connectedComponentsWithStats(closed, labels, stats, centroids, 8, CV_32S);
    regions = 0;
    for (int c = 1; c < n; ++c) regions += stats.at<int>(c, cv::CC_STAT_AREA) >= 20;
    benchmark::DoNotOptimize(regions);
  }
  state.counters["regions"] = static_cast<double>(regions);
}

}  // namespace

BENCHMARK(BM_HsvStage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HsvDirect)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
