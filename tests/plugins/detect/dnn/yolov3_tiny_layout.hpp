// A network with YOLOv3-tiny's layout (13 convolutional layers with batch norm, maxpool, route,
// upsample, two [yolo] heads, 80 classes), its Darknet cfg and a .weights file in Darknet's format
// with Gaussian weights (sigma 0.01, seeded) and identity batch norm: no weights can be downloaded,
// and the layout is what matters for loading, the weights-length check and timing. Used by
// detect_dnn_test.cpp and tests/bench/detect_dnn_bench.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace vp_test {

struct YoloConvSpec {
  int filters, size, in_channels;
  bool batch_norm;
};

// YOLOv3-tiny's convolutional layers in file order, with their input channels.
inline const std::vector<YoloConvSpec> kYoloV3TinyConvs = {
    {16, 3, 3, true},     {32, 3, 16, true},    {64, 3, 32, true},   {128, 3, 64, true},
    {256, 3, 128, true},  {512, 3, 256, true},  {1024, 3, 512, true}, {256, 1, 1024, true},
    {512, 3, 256, true},  {255, 1, 512, false}, {128, 1, 256, true}, {256, 3, 384, true},
    {255, 1, 256, false}};

// Values the .weights file holds: per layer biases [+ scales, mean, variance] + weights.
inline std::uint64_t yolov3_tiny_weight_count() {
  std::uint64_t n = 0;
  for (const YoloConvSpec& c : kYoloV3TinyConvs)
    n += static_cast<std::uint64_t>(c.filters) * ((c.batch_norm ? 4 : 1) + c.in_channels * c.size * c.size);
  return n;
}

// Writes <dir>/yolov3-tiny.cfg (input `input_px` square, a multiple of 32) and
// <dir>/yolov3-tiny.weights, `drop_bytes` short of complete.
inline void write_yolov3_tiny(const std::filesystem::path& dir, int input_px, size_t drop_bytes = 0) {
  std::string cfg = R"([net]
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
  const std::string size = std::to_string(input_px);
  cfg.replace(cfg.find("width=416"), 9, "width=" + size);
  cfg.replace(cfg.find("height=416"), 10, "height=" + size);
  std::ofstream(dir / "yolov3-tiny.cfg") << cfg;
  std::string bytes;
  const auto put = [&](const std::vector<float>& v) {
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  };
  const std::int32_t version[3] = {0, 2, 0};
  const std::uint64_t seen = 0;
  bytes.append(reinterpret_cast<const char*>(version), sizeof version);
  bytes.append(reinterpret_cast<const char*>(&seen), sizeof seen);
  std::mt19937 rng(7);
  std::normal_distribution<float> weight(0.0f, 0.01f);
  for (const YoloConvSpec& c : kYoloV3TinyConvs) {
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
  bytes.resize(bytes.size() - drop_bytes);
  std::ofstream(dir / "yolov3-tiny.weights", std::ios::binary) << bytes;
}

}  // namespace vp_test
