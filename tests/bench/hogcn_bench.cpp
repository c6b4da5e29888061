// Benchmark of the HOG-CN detector (Google Benchmark, target visionpipe_hogcn_bench).
//
//   BM_WindowFeatures/<set>     one 64x64 crop -> descriptor (hog 1984, cn 704, hog+cn 2688 values)
//   BM_Detect/<w>/<h>/<set>/<threads>  hogcn.detect_svm's scan on a whole frame with the defaults
//                               (min_object_px 64, scale_step 1.2, stride 1 cell, NMS): the issue's
//                               goal is >= 10 frames/s at 640x480 on this 2-core machine; threads =
//                               OpenCV threads for the pyramid levels (the 2-thread runs report
//                               wall time)
//   BM_DlibFhogPyramid/<w>/<h>  reference: dlib extract_fhog_features on the same pyramid levels,
//                               called directly (the HOG part of the scan, nothing else)
//   BM_OpenCvHogPeople/<w>/<h>  reference: cv::HOGDescriptor (64x128 window, default people SVM)
//                               detectMultiScale with the same pyramid step 1.2 and an 8 px stride
// items_per_second = frames (or windows) per second. The model is trained at start-up on synthetic
// crops (tests/plugins/hogcn/synthetic_targets.hpp); its weights do not change the scan's cost.
// All other runs single-threaded (OpenCV threads set to 1) so that they compare like with like.
//   <build>/bin/visionpipe_hogcn_bench
#include <benchmark/benchmark.h>

#include <cmath>

#include <dlib/image_transforms/fhog.h>
#include <dlib/opencv/cv_image.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "../plugins/hogcn/synthetic_targets.hpp"
#include "color_names_table.hpp"
#include "detector.hpp"
#include "features.hpp"
#include "train_stage.hpp"

namespace {

using namespace visionpipe::hogcn;

const FeatureSet kSets[] = {FeatureSet::kHog, FeatureSet::kCn, FeatureSet::kHogCn};

FeatureOptions options_for(FeatureSet set) {
  FeatureOptions o;
  o.features = set;
  return o;
}

const ColorNamesTable* table_for(FeatureSet set) { return uses_cn(set) ? &ColorNamesTable::derived() : nullptr; }

LinearModel trained_model(FeatureSet set) {
  FeatureExtractor extractor(options_for(set), table_for(set));
  TrainingSet training;
  for (unsigned i = 0; i < 40; ++i) {
    training.add(extractor.crop_descriptor(vp_hogcn_test::target_crop(64, 2 * i)), 1);
    training.add(extractor.crop_descriptor(vp_hogcn_test::textured_background({64, 64}, 2 * i + 1)), -1);
  }
  LinearModel model;
  model.options = options_for(set);
  model.color_names_source = table_for(set) ? table_for(set)->source() : "";
  double accuracy = 0;
  train_linear_svm(training, model.options.descriptor_length(), 1.0, model.weights, model.bias, accuracy);
  return model;
}

cv::Mat bench_frame(cv::Size size) {
  return vp_hogcn_test::frame_with_target(size, {size.width * 0.6, size.height * 0.4}, size.height / 7.0, 42);
}

void BM_WindowFeatures(benchmark::State& state) {
  cv::setNumThreads(1);
  const FeatureSet set = kSets[state.range(0)];
  FeatureExtractor extractor(options_for(set), table_for(set));
  const cv::Mat crop = vp_hogcn_test::target_crop(64, 7);
  for (auto _ : state) {
    auto d = extractor.crop_descriptor(crop);
    benchmark::DoNotOptimize(d.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(feature_set_name(set)));
}
BENCHMARK(BM_WindowFeatures)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_Detect(benchmark::State& state) {
  cv::setNumThreads(state.range(3));
  const FeatureSet set = kSets[state.range(2)];
  const LinearModel model = trained_model(set);
  SlidingWindowDetector detector(model, table_for(set));
  const cv::Mat frame = bench_frame({static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
  const ScanOptions scan;
  size_t detections = 0;
  const auto windows_before = detector.windows_scored();
  for (auto _ : state) {
    auto found = detector.detect(frame, scan);
    detections = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["windows"] =
      static_cast<double>(detector.windows_scored() - windows_before) / static_cast<double>(state.iterations());
  state.counters["detections"] = static_cast<double>(detections);
  state.SetLabel(std::string(feature_set_name(set)));
}
BENCHMARK(BM_Detect)
    ->Args({640, 480, 0, 1})->Args({640, 480, 1, 1})->Args({640, 480, 2, 1})->Args({1280, 720, 2, 1})
    ->Unit(benchmark::kMillisecond);
// The pyramid levels on two threads: wall time (CPU time would count only this thread).
BENCHMARK(BM_Detect)->Args({640, 480, 2, 2})->Args({1280, 720, 2, 2})->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_DlibFhogPyramid(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = bench_frame({static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
  cv::Mat level, padded;
  for (auto _ : state) {
    for (int k = 0;; ++k) {
      const double f = 1.0 / std::pow(1.2, k);
      const cv::Size size(static_cast<int>(std::lround(frame.cols * f)), static_cast<int>(std::lround(frame.rows * f)));
      if (size.width < 64 || size.height < 64) break;
      resize_for_features(frame, level, size);
      cv::copyMakeBorder(level, padded, 8, 8, 8, 8, cv::BORDER_REPLICATE);
      dlib::array2d<dlib::matrix<float, 31, 1>> hog;
      dlib::extract_fhog_features(dlib::cv_image<dlib::bgr_pixel>(padded), hog, 8);
      benchmark::DoNotOptimize(&hog[0][0]);
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DlibFhogPyramid)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

void BM_OpenCvHogPeople(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat frame = bench_frame({static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  std::vector<cv::Rect> found;
  std::vector<double> weights;
  for (auto _ : state) {
    hog.detectMultiScale(frame, found, weights, 0, cv::Size(8, 8), cv::Size(), 1.2);
    benchmark::DoNotOptimize(found.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OpenCvHogPeople)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
