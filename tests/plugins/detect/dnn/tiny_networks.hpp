// Tiny networks written at test time (no weights can be downloaded): a Darknet cfg + .weights in
// Darknet's binary format, and an ONNX network written by make_tiny_onnx.py. Their outputs are
// known in closed form; see detect_dnn_test.cpp for the values.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "../../stage_test_support.hpp"

namespace vp_test {

inline const char* const kTinyCfg = R"([net]
width=64
height=64
channels=3

[convolutional]
filters=14
size=1
stride=16
pad=0
activation=linear

[yolo]
mask=0,1
anchors=16,16, 32,32
classes=2
num=2
)";

// Darknet .weights: int32 major, minor, revision; "seen" as uint64 (major·10 + minor >= 2); then
// per convolutional layer (no batch norm) its biases, then its weights [filters][channels][k][k].
inline void write_darknet_weights(const fs::path& file, size_t drop_bytes = 0) {
  constexpr int kFilters = 14, kChannels = 3;
  std::vector<float> biases(kFilters, 0.0f), weights(kFilters * kChannels, 0.0f);
  for (int a = 0; a < 2; ++a) {
    const int base = a * 7;
    biases[base + 2] = a == 0 ? static_cast<float>(std::log(2.0)) : 0.0f;  // tw
    biases[base + 4] = a == 0 ? -12.0f : -13.0f;                           // objectness
    weights[(base + 4) * kChannels + 0] = 16.0f;                           // from R
    biases[base + 5] = -8.0f;                                              // class 0
    weights[(base + 5) * kChannels + 1] = 16.0f;                           // from G
    biases[base + 6] = -8.0f;                                              // class 1
    weights[(base + 6) * kChannels + 2] = 16.0f;                           // from B
  }
  std::string bytes;
  const auto append = [&](const void* data, size_t size) { bytes.append(static_cast<const char*>(data), size); };
  const std::int32_t major = 0, minor = 2, revision = 0;
  const std::uint64_t seen = 0;
  append(&major, 4);
  append(&minor, 4);
  append(&revision, 4);
  append(&seen, 8);
  append(biases.data(), biases.size() * sizeof(float));
  append(weights.data(), weights.size() * sizeof(float));
  bytes.resize(bytes.size() - drop_bytes);
  std::ofstream(file, std::ios::binary) << bytes;
}

// The same network behind a batch-normalised 1x1 [convolutional] layer (as every YOLOv3 layer but
// the three before a [yolo] is) that passes its input through: identity weights, scale 1, mean 0,
// variance 1, shift 0, leaky (inputs are >= 0). Batch-norm layers store shift ("biases"), scales,
// rolling mean, rolling variance, then weights.
inline void write_tiny_darknet_with_batch_norm(const ScratchDir& dir) {
  std::string cfg = kTinyCfg;
  cfg.insert(cfg.find("[convolutional]"),
             "[convolutional]\nbatch_normalize=1\nfilters=3\nsize=1\nstride=1\npad=0\nactivation=leaky\n\n");
  write_text(dir / "bn.cfg", cfg);
  write_darknet_weights(dir / "plain.weights");
  const std::string plain = read_text(dir / "plain.weights");
  std::vector<float> bn_layer;
  for (float v : {0.f, 0.f, 0.f}) bn_layer.push_back(v);  // shift
  for (float v : {1.f, 1.f, 1.f}) bn_layer.push_back(v);  // scales
  for (float v : {0.f, 0.f, 0.f}) bn_layer.push_back(v);  // rolling mean
  for (float v : {1.f, 1.f, 1.f}) bn_layer.push_back(v);  // rolling variance
  for (int o = 0; o < 3; ++o)
    for (int i = 0; i < 3; ++i) bn_layer.push_back(o == i ? 1.f : 0.f);
  const size_t header = 20;
  std::string bytes = plain.substr(0, header);
  bytes.append(reinterpret_cast<const char*>(bn_layer.data()), bn_layer.size() * sizeof(float));
  bytes += plain.substr(header);
  write_text(dir / "bn.weights", bytes);
  write_text(dir / "bn_short.weights", bytes.substr(0, bytes.size() - 4));
}

// Two detection heads, as YOLOv3 has three: an identity 1x1 layer (0), head A = the network above
// on it (layers 1-2: stride 16, 4x4 grid, anchors 0 and 1), then [route] back to layer 0 and head B
// (layers 3-5: stride 32, 2x2 grid, anchors 2 = 48x48 and 3 = 64x64, objectness logits 16·R - 12
// and 16·R - 13, zero tw and th, the same class logits).
inline void write_two_head_darknet(const ScratchDir& dir) {
  write_text(dir / "heads.cfg", R"([net]
width=64
height=64
channels=3

[convolutional]
filters=3
size=1
stride=1
pad=0
activation=linear

[convolutional]
filters=14
size=1
stride=16
pad=0
activation=linear

[yolo]
mask=0,1
anchors=16,16, 32,32, 48,48, 64,64
classes=2
num=4

[route]
layers=0

[convolutional]
filters=14
size=1
stride=32
pad=0
activation=linear

[yolo]
mask=2,3
anchors=16,16, 32,32, 48,48, 64,64
classes=2
num=4
)");
  write_darknet_weights(dir / "head_a.weights");
  const std::string head_a = read_text(dir / "head_a.weights");
  const size_t header = 20;
  std::vector<float> identity = {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f};  // biases, weights
  std::vector<float> head_b_biases(14, 0.f), head_b_weights(14 * 3, 0.f);
  for (int a = 0; a < 2; ++a) {
    const int base = a * 7;
    head_b_biases[base + 4] = a == 0 ? -12.f : -13.f;
    head_b_weights[(base + 4) * 3 + 0] = 16.f;
    head_b_biases[base + 5] = -8.f;
    head_b_weights[(base + 5) * 3 + 1] = 16.f;
    head_b_biases[base + 6] = -8.f;
    head_b_weights[(base + 6) * 3 + 2] = 16.f;
  }
  std::string bytes = head_a.substr(0, header);
  const auto append = [&](const std::vector<float>& v) {
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  };
  append(identity);
  bytes += head_a.substr(header);
  append(head_b_biases);
  append(head_b_weights);
  write_text(dir / "heads.weights", bytes);
}

inline void write_tiny_darknet(const ScratchDir& dir) {
  write_text(dir / "tiny.cfg", kTinyCfg);
  write_darknet_weights(dir / "tiny.weights");
  write_text(dir / "tiny.names", "ball\nrobot\n");
}

// Runs make_tiny_onnx.py with the system python3 (python3-onnx, installed by .ci/setup). A missing
// python3 or onnx module fails the test: the ONNX path would otherwise go untested.
inline void write_tiny_onnx(const fs::path& file, const char* layout = "rows") {
  const std::string command = std::string(VISIONPIPE_PYTHON3) + " " + VISIONPIPE_SOURCE_DIR +
                              "/tests/plugins/detect/dnn/make_tiny_onnx.py '" + file.string() + "' --layout " + layout;
  ASSERT_EQ(std::system(command.c_str()), 0)
      << command << " failed: the ONNX tests need /usr/bin/python3 with python3-onnx (bash .ci/setup installs it)";
  ASSERT_TRUE(fs::exists(file));
}

}  // namespace vp_test
