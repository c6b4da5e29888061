// detect.dnn (DnnDetector::detect, compiled in from plugins/detect/dnn.cpp) against OpenCV DNN
// called directly, on a network shaped like YOLOv3-tiny (the panoramic paper's detector family;
// 13 convolutional layers, two [yolo] heads, 80 classes, 416x416 input, 8.86 M weights) whose
// weights the benchmark writes itself (tests/plugins/detect/dnn/yolov3_tiny_layout.hpp; no
// weights can be downloaded): Gaussian, sigma 0.01, batch norm as identity. Timings do not depend on the weight values; no box passes the threshold, so
// the decoding scans all 2535 rows and NMS has nothing to do, on both sides.
//   BM_DnnStage    the stage on a 640x480 BGR image: stretch to 416x416, forward, decode, NMS
//   BM_DnnDirect   cv::dnn::blobFromImage + setInput + forward, the OpenCV sample's row loop
//                  (best class score, threshold) and cv::dnn::NMSBoxes
//   BM_PanoramicNetStage   the stage with the shipped network (share/models/panoramic-robot-net.onnx,
//                  share/training/train_detector.py) on an 858x400 frame of the panoramic rig's
//                  size: letterbox to 448x208, forward, decode its 364 rows, NMS
//   BM_PanoramicNetDirect  the same with OpenCV called directly: cv::resize + cv::copyMakeBorder,
//                  blobFromImage, forward, the row loop (objectness x class, threshold), NMSBoxes
// The frame is noise: the cost does not depend on what it shows beyond the few boxes kept.
// OpenCV DNN runs on all cores, so the times are wall times (UseRealTime).
// Run: build/bin/visionpipe_detect_dnn_bench [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "dnn.hpp"
#include "yolov3_tiny_layout.hpp"

namespace {

namespace fs = std::filesystem;

// Removes the model folder when the program ends.
struct ScratchFolder {
  fs::path path;
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The network, written once per process. detect.dnn's open() checks the .weights length against
// the loaded layers, so this also exercises that count on YOLOv3-tiny's layout.
const fs::path& model_dir() {
  static const ScratchFolder folder{[] {
    const fs::path d = fs::temp_directory_path() / ("visionpipe-dnn-bench-" + std::to_string(::getpid()));
    fs::create_directories(d);
    vp_test::write_yolov3_tiny(d, 416);
    return d;
  }()};
  return folder.path;
}

cv::Mat noise_image(int rows, int cols) {
  cv::Mat m(rows, cols, CV_8UC3);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(256));
  return m;
}

cv::Mat image() {
  static const cv::Mat im = noise_image(480, 640);
  return im;
}

class NullOpenContext final : public visionpipe::OpenContext {
 public:
  const std::string& node_id() const override { return id_; }
  const fs::path& output_dir() const override { return dir_; }
  void log(visionpipe::LogLevel, std::string_view) const override {}
  void set_output_size(std::string_view, size_t) const override {}

 private:
  std::string id_ = "bench";
  fs::path dir_ = ".";
};

// The stage opened with `p`, timed on `frame`.
void time_stage(benchmark::State& state, const visionpipe::detect::DnnDetector::Params& p, const cv::Mat& frame) {
  visionpipe::detect::DnnDetector stage(p);
  stage.open(NullOpenContext{});
  size_t boxes = 0;
  for (auto _ : state) boxes = stage.detect(frame).items.size();
  state.counters["boxes"] = static_cast<double>(boxes);
}

void BM_DnnStage(benchmark::State& state) {
  visionpipe::detect::DnnDetector::Params p;
  p.model = (model_dir() / "yolov3-tiny.cfg").string();
  p.weights = (model_dir() / "yolov3-tiny.weights").string();
  time_stage(state, p, image());
}

void BM_DnnDirect(benchmark::State& state) {
  cv::dnn::Net net = cv::dnn::readNetFromDarknet((model_dir() / "yolov3-tiny.cfg").string(), (model_dir() / "yolov3-tiny.weights").string());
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

const std::string& panoramic_model() {
  static const std::string path = VISIONPIPE_SOURCE_DIR "/share/models/panoramic-robot-net.onnx";
  return path;
}

cv::Mat panoramic_frame() {
  static const cv::Mat im = noise_image(400, 858);
  return im;
}

void BM_PanoramicNetStage(benchmark::State& state) {
  visionpipe::detect::DnnDetector::Params p;
  p.model = panoramic_model();
  p.input_width = 448;
  p.input_height = 208;
  p.resize = "letterbox";
  p.pad_value = 127;
  p.score_threshold = 0.05;
  time_stage(state, p, panoramic_frame());
}

void BM_PanoramicNetDirect(benchmark::State& state) {
  cv::dnn::Net net = cv::dnn::readNetFromONNX(panoramic_model());
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  cv::Mat resized, padded, blob, out;
  size_t boxes = 0;
  for (auto _ : state) {
    const cv::Mat& im = panoramic_frame();
    const double factor = std::min(448.0 / im.cols, 208.0 / im.rows);
    const int w = static_cast<int>(std::lround(im.cols * factor)), h = static_cast<int>(std::lround(im.rows * factor));
    cv::resize(im, resized, cv::Size(w, h));
    const int left = (448 - w) / 2, top = (208 - h) / 2;
    cv::copyMakeBorder(resized, padded, top, 208 - h - top, left, 448 - w - left, cv::BORDER_CONSTANT,
                       cv::Scalar::all(127));
    cv::dnn::blobFromImage(padded, blob, 1 / 255.0, cv::Size(), cv::Scalar(), true, false, CV_32F);
    net.setInput(blob);
    out = net.forward();
    const cv::Mat rows(out.size[1], out.size[2], CV_32F, out.ptr<float>());
    std::vector<cv::Rect2d> rects;
    std::vector<float> scores;
    for (int r = 0; r < rows.rows; ++r) {
      const float* row = rows.ptr<float>(r);
      const float score = row[4] * row[5];
      if (score < 0.05f) continue;
      rects.emplace_back((row[0] - row[2] / 2 - left) / factor, (row[1] - row[3] / 2 - top) / factor, row[2] / factor,
                         row[3] / factor);
      scores.push_back(score);
    }
    std::vector<int> kept;
    cv::dnn::NMSBoxes(rects, scores, 0.05f, 0.4f, kept);
    boxes = kept.size();
  }
  state.counters["boxes"] = static_cast<double>(boxes);
}

}  // namespace

BENCHMARK(BM_PanoramicNetStage)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_PanoramicNetDirect)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_DnnStage)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_DnnDirect)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_MAIN();
