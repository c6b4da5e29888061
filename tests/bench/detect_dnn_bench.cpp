// detect.dnn (DnnDetector::detect, compiled in from plugins/detect/dnn.cpp) against OpenCV DNN
// called directly, on a network shaped like YOLOv3-tiny (the panoramic paper's detector family;
// 13 convolutional layers, two [yolo] heads, 80 classes, 416x416 input, 8.86 M weights) whose
// weights the benchmark writes itself (no weights can be downloaded): Gaussian, sigma 0.01, batch
// norm as identity. Timings do not depend on the weight values; no box passes the threshold, so
// the decoding scans all 2535 rows and NMS has nothing to do, on both sides.
//   BM_DnnStage    the stage on a 640x480 BGR image: stretch to 416x416, forward, decode, NMS
//   BM_DnnDirect   cv::dnn::blobFromImage + setInput + forward, the OpenCV sample's row loop
//                  (best class score, threshold) and cv::dnn::NMSBoxes
// OpenCV DNN runs on all cores, so the times are wall times (UseRealTime).
// Run: build/bin/visionpipe_detect_dnn_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "dnn.hpp"

namespace {

namespace fs = std::filesystem;

struct ConvSpec {
  int filters, size, in_channels;
  bool batch_norm;
};

// YOLOv3-tiny's convolutional layers in file order, with their input channels.
const std::vector<ConvSpec> kConvs = {
    {16, 3, 3, true},     {32, 3, 16, true},    {64, 3, 32, true},   {128, 3, 64, true},
    {256, 3, 128, true},  {512, 3, 256, true},  {1024, 3, 512, true}, {256, 1, 1024, true},
    {512, 3, 256, true},  {255, 1, 512, false}, {128, 1, 256, true}, {256, 3, 384, true},
    {255, 1, 256, false}};

const char* kCfg = R"([net]
width=416
height=416
channels=3

[convolutional]
batch_normalize=1
filters=16
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=2

[convolutional]
batch_normalize=1
filters=32
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=2

[convolutional]
batch_normalize=1
filters=64
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=2

[convolutional]
batch_normalize=1
filters=128
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=2

[convolutional]
batch_normalize=1
filters=256
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=2

[convolutional]
batch_normalize=1
filters=512
size=3
stride=1
pad=1
activation=leaky

[maxpool]
size=2
stride=1

[convolutional]
batch_normalize=1
filters=1024
size=3
stride=1
pad=1
activation=leaky

[convolutional]
batch_normalize=1
filters=256
size=1
stride=1
pad=1
activation=leaky

[convolutional]
batch_normalize=1
filters=512
size=3
stride=1
pad=1
activation=leaky

[convolutional]
size=1
stride=1
pad=1
filters=255
activation=linear

[yolo]
mask=3,4,5
anchors=10,14, 23,27, 37,58, 81,82, 135,169, 344,319
classes=80
num=6

[route]
layers=-4

[convolutional]
batch_normalize=1
filters=128
size=1
stride=1
pad=1
activation=leaky

[upsample]
stride=2

[route]
layers=-1,8

[convolutional]
batch_normalize=1
filters=256
size=3
stride=1
pad=1
activation=leaky

[convolutional]
size=1
stride=1
pad=1
filters=255
activation=linear

[yolo]
mask=0,1,2
anchors=10,14, 23,27, 37,58, 81,82, 135,169, 344,319
classes=80
num=6
)";

// Removes the model folder when the program ends.
struct ScratchFolder {
  fs::path path;
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Writes the cfg and a .weights file in Darknet's format (header, then per layer: biases,
// [scales, rolling mean, rolling variance], weights) once per process. detect.dnn's open() checks
// the file's length against the loaded layers, so this also checks that count on YOLOv3-tiny's
// layout (batch norm, maxpool, route, upsample, two heads).
const fs::path& model_dir() {
  static const ScratchFolder folder{[] {
    const fs::path d = fs::temp_directory_path() / ("visionpipe-dnn-bench-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::ofstream(d / "tiny.cfg") << kCfg;
    std::ofstream out(d / "tiny.weights", std::ios::binary);
    const std::int32_t version[3] = {0, 2, 0};
    const std::uint64_t seen = 0;
    out.write(reinterpret_cast<const char*>(version), sizeof version);
    out.write(reinterpret_cast<const char*>(&seen), sizeof seen);
    std::mt19937 rng(7);
    std::normal_distribution<float> weight(0.0f, 0.01f);
    const auto put = [&](const std::vector<float>& v) {
      out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
    };
    for (const ConvSpec& c : kConvs) {
      const size_t f = static_cast<size_t>(c.filters);
      put(std::vector<float>(f, 0.0f));  // biases (batch norm: shift)
      if (c.batch_norm) {
        put(std::vector<float>(f, 1.0f));  // scales
        put(std::vector<float>(f, 0.0f));  // rolling mean
        put(std::vector<float>(f, 1.0f));  // rolling variance
      }
      std::vector<float> w(f * static_cast<size_t>(c.in_channels * c.size * c.size));
      for (float& x : w) x = weight(rng);
      put(w);
    }
    return d;
  }()};
  return folder.path;
}

cv::Mat image() {
  static const cv::Mat im = [] {
    cv::Mat m(480, 640, CV_8UC3);
    cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(256));
    return m;
  }();
  return im;
}

class NullOpenContext final : public visionpipe::OpenContext {
 public:
  const std::string& node_id() const override { return id_; }
  const fs::path& output_dir() const override { return dir_; }
  void log(visionpipe::LogLevel, std::string_view) const override {}

 private:
  std::string id_ = "bench";
  fs::path dir_ = ".";
};

void BM_DnnStage(benchmark::State& state) {
  visionpipe::detect::DnnDetector::Params p;
  p.model = (model_dir() / "tiny.cfg").string();
  p.weights = (model_dir() / "tiny.weights").string();
  visionpipe::detect::DnnDetector stage(p);
  stage.open(NullOpenContext{});
  size_t boxes = 0;
  for (auto _ : state) boxes = stage.detect(image()).items.size();
  state.counters["boxes"] = static_cast<double>(boxes);
}

void BM_DnnDirect(benchmark::State& state) {
  cv::dnn::Net net = cv::dnn::readNetFromDarknet((model_dir() / "tiny.cfg").string(), (model_dir() / "tiny.weights").string());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const std::vector<std::string> names = net.getUnconnectedOutLayersNames();
  cv::Mat blob;
  std::vector<cv::Mat> outs;
  size_t boxes = 0;
  for (auto _ : state) {
    const cv::Mat& im = image();
    cv::dnn::blobFromImage(im, blob, 1 / 255.0, cv::Size(416, 416), cv::Scalar(), true, false, CV_32F);
    net.setInput(blob);
    net.forward(outs, names);
    std::vector<cv::Rect2d> rects;
    std::vector<float> scores;
    for (const cv::Mat& out : outs)
      for (int r = 0; r < out.rows; ++r) {
        const float* row = out.ptr<float>(r);
        cv::Point best;
        double score = 0;
        cv::minMaxLoc(out.row(r).colRange(5, out.cols), nullptr, &score, nullptr, &best);
        if (score < 0.5) continue;
        rects.emplace_back((row[0] - row[2] / 2) * im.cols, (row[1] - row[3] / 2) * im.rows, row[2] * im.cols,
                           row[3] * im.rows);
        scores.push_back(static_cast<float>(score));
      }
    std::vector<int> kept;
    cv::dnn::NMSBoxes(rects, scores, 0.5f, 0.4f, kept);
    boxes = kept.size();
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}

}  // namespace

BENCHMARK(BM_DnnStage)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_DnnDirect)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_MAIN();
