#include "dnn.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>

namespace visionpipe::detect {

namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// A file the stage reads: it must exist, be a regular file and open for reading.
void check_readable(const std::string& path, const char* key) {
  std::error_code ec;
  if (!fs::exists(path, ec)) VP_THROW(key << " file '" << path << "' does not exist");
  if (!fs::is_regular_file(path, ec)) VP_THROW(key << " '" << path << "' is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) VP_THROW(key << " file '" << path << "' cannot be opened for reading");
}

// Darknet names file: one class name per line (trailing blanks and CR removed); trailing empty
// lines are ignored, an empty line before the last name is an error (it would shift every index).
std::vector<std::string> read_names(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    size_t start = 0;
    while (start < line.size() && std::isspace(static_cast<unsigned char>(line[start]))) ++start;
    names.push_back(line.substr(start));
  }
  while (!names.empty() && names.back().empty()) names.pop_back();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i].empty()) VP_THROW("names file '" << path << "': line " << i + 1 << " is empty (one class name per line)");
  if (names.empty()) VP_THROW("names file '" << path << "' names no class");
  return names;
}

// OpenCV's Darknet importer reads the .weights without checking its length: a truncated file
// gives a network with garbage weights and no error. The file must hold exactly the values of the
// loaded layers (every blob except the Region layers' anchors, which come from the cfg).
void check_darknet_weights_size(const cv::dnn::Net& net, const std::string& cfg, const std::string& weights) {
  std::ifstream in(weights, std::ios::binary);
  std::int32_t version[3] = {0, 0, 0};
  if (!in.read(reinterpret_cast<char*>(version), sizeof version))
    VP_THROW("weights file '" << weights << "' is too short for a Darknet header (major, minor, revision, seen)");
  // Darknet writes "seen" as 64 bits from version 0.2 on, as 32 bits before.
  const bool wide_seen = version[0] * 10 + version[1] >= 2 && version[0] < 1000 && version[1] < 1000;
  const std::uintmax_t header = 12 + (wide_seen ? 8 : 4);
  const std::uintmax_t size = fs::file_size(weights);
  std::uintmax_t needed = 0;
  for (const std::string& name : net.getLayerNames()) {
    const cv::Ptr<cv::dnn::Layer> layer = net.getLayer(net.getLayerId(name));
    if (layer->type == "Region") continue;
    for (const cv::Mat& blob : layer->blobs) needed += blob.total();
  }
  const std::uintmax_t held = size >= header ? (size - header) / sizeof(float) : 0;
  if (size < header || (size - header) % sizeof(float) != 0 || held != needed)
    VP_THROW("weights file '" << weights << "' holds " << held << " values but the network of '" << cfg << "' needs "
                              << needed << " (a truncated file, or weights for another cfg)");
}

std::string shape_text(const cv::Mat& m) {
  std::ostringstream os;
  os << '[';
  for (int i = 0; i < m.dims; ++i) os << (i ? ", " : "") << m.size[i];
  os << ']';
  return os.str();
}

}  // namespace

void DnnDetector::Params::declare(ParamBinder<Params>& b) {
  b.field("model", &Params::model, "network file: a Darknet .cfg (with weights) or an .onnx").path().required();
  b.field("weights", &Params::weights, "Darknet .weights of the .cfg model (not used with .onnx)").path();
  b.field("names", &Params::names, "class names, one per line (darknet obj.names / coco.names); optional").path();
  b.field("input_width", &Params::input_width, "network input width").range(1, 8192).unit("px");
  b.field("input_height", &Params::input_height, "network input height").range(1, 8192).unit("px");
  b.field("scale", &Params::scale, "multiplies every pixel value after the mean is subtracted (1/255: 0..1)")
      .range(1e-9, 1e3);
  b.field("mean", &Params::mean, "subtracted from each channel before scaling, in the network's channel order")
      .check(checks::list_size(3));
  b.field("swap_rb", &Params::swap_rb, "feed the network RGB instead of BGR (Darknet and YOLOv5 models want RGB)");
  b.field("resize", &Params::resize,
          "stretch: resize to the input size; letterbox: keep the aspect ratio, pad with pad_value")
      .choices({"stretch", "letterbox"});
  b.field("pad_value", &Params::pad_value, "letterbox padding grey level").range(0, 255);
  b.field("decoding", &Params::decoding,
          "yolo: normalised Region-layer rows (Darknet); yolo_raw: [1,N,5+C] in input pixels (YOLOv5 ONNX); "
          "auto: by the model's extension")
      .choices({"auto", "yolo", "yolo_raw"});
  b.field("score_threshold", &Params::score_threshold, "smallest score kept (objectness x class)")
      .range(0.0, 1.0).deprecated_alias("confidence_threshold").reconfigurable();
  b.field("classes", &Params::classes, "class filter: indices (\"0\") or names from the names file; [] = all");
  b.field("nms_threshold", &Params::nms_threshold, "IoU above which the weaker of two boxes is dropped; 1 = keep all")
      .range(0.0, 1.0).reconfigurable();
  b.field("nms_per_class", &Params::nms_per_class, "true: suppress only among boxes of the same class");
  b.field("max_detections", &Params::max_detections, "highest-scoring boxes kept per image").range(1, 100000);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const std::string ext = lower_extension(p.model);
    if (ext != ".cfg" && ext != ".onnx")
      issues.push_back({"model", "must be a Darknet .cfg or an .onnx file, got '" + p.model + "'"});
    if (ext == ".cfg" && p.weights.empty())
      issues.push_back({"weights", "a Darknet .cfg model needs its .weights file"});
    if (ext == ".onnx" && !p.weights.empty())
      issues.push_back({"weights", "an .onnx model holds its own weights; remove 'weights' (got '" + p.weights + "')"});
    for (const std::string& c : p.classes) {
      if (c.empty()) issues.push_back({"classes", "an entry is empty"});
      else if (!is_index(c) && p.names.empty())
        issues.push_back({"classes", "class name '" + c + "' needs a names file ('names'), or give its index"});
    }
  });
}

DnnDetector::DnnDetector(const Params& params) : params_(params) {
  decoding_ = params_.decoding;
  if (decoding_ == "auto") decoding_ = lower_extension(params_.model) == ".cfg" ? "yolo" : "yolo_raw";
}

void DnnDetector::reconfigure(const OpenContext& /*ctx*/, const Params& params) {
  params_.score_threshold = params.score_threshold;
  params_.nms_threshold = params.nms_threshold;
}

void DnnDetector::open(const OpenContext& /*ctx*/) {
  const bool darknet = lower_extension(params_.model) == ".cfg";
  check_readable(params_.model, "model");
  if (darknet) check_readable(params_.weights, "weights");
  if (!params_.names.empty()) {
    check_readable(params_.names, "names");
    names_ = read_names(params_.names);
  }
  selected_.clear();
  for (const std::string& c : params_.classes) {
    int index = -1;
    if (is_index(c)) {
      index = std::stoi(c);
      if (!names_.empty() && index >= static_cast<int>(names_.size()))
        VP_THROW("classes: index " << index << " is out of range of names file '" << params_.names << "' ("
                                   << names_.size() << " names, indices 0.." << names_.size() - 1 << ")");
    } else {
      const auto it = std::find(names_.begin(), names_.end(), c);
      if (it == names_.end())
        VP_THROW("classes: '" << c << "' is not a class of names file '" << params_.names << "'");
      index = static_cast<int>(it - names_.begin());
    }
    selected_.push_back(index);
  }
  std::sort(selected_.begin(), selected_.end());
  selected_.erase(std::unique(selected_.begin(), selected_.end()), selected_.end());

  try {
    net_ = darknet ? cv::dnn::readNetFromDarknet(params_.model, params_.weights) : cv::dnn::readNetFromONNX(params_.model);
  } catch (const cv::Exception& e) {
    VP_THROW("OpenCV DNN could not load " << (darknet ? "Darknet model '" : "ONNX model '") << params_.model << "'"
                                          << (darknet ? " with weights '" + params_.weights + "'" : std::string())
                                          << ": " << e.err);
  }
  if (net_.empty()) VP_THROW("OpenCV DNN loaded an empty network from '" << params_.model << "'");
  if (darknet) check_darknet_weights_size(net_, params_.model, params_.weights);
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  output_names_ = net_.getUnconnectedOutLayersNames();
  if (output_names_.empty()) VP_THROW("the network in '" << params_.model << "' has no output layer");
}

void DnnDetector::make_blob(const cv::Mat& bgr, Mapping& mapping) {
  const cv::Size input(params_.input_width, params_.input_height);
  const cv::Scalar mean(params_.mean[0], params_.mean[1], params_.mean[2]);
  if (params_.resize == "stretch") {
    mapping.factor_x = static_cast<double>(input.width) / bgr.cols;
    mapping.factor_y = static_cast<double>(input.height) / bgr.rows;
    mapping.offset_x = mapping.offset_y = 0;
    cv::dnn::blobFromImage(bgr, blob_, params_.scale, input, mean, params_.swap_rb, false, CV_32F);
    return;
  }
  // Letterbox: one factor for both axes, the image centred, the rest padded.
  const double factor = std::min(static_cast<double>(input.width) / bgr.cols, static_cast<double>(input.height) / bgr.rows);
  const cv::Size fitted(std::clamp(static_cast<int>(std::lround(bgr.cols * factor)), 1, input.width),
                        std::clamp(static_cast<int>(std::lround(bgr.rows * factor)), 1, input.height));
  const int left = (input.width - fitted.width) / 2, top = (input.height - fitted.height) / 2;
  cv::resize(bgr, resized_, fitted, 0, 0, cv::INTER_LINEAR);
  cv::copyMakeBorder(resized_, letterboxed_, top, input.height - fitted.height - top, left,
                     input.width - fitted.width - left, cv::BORDER_CONSTANT, cv::Scalar::all(params_.pad_value));
  mapping.factor_x = static_cast<double>(fitted.width) / bgr.cols;
  mapping.factor_y = static_cast<double>(fitted.height) / bgr.rows;
  mapping.offset_x = left;
  mapping.offset_y = top;
  cv::dnn::blobFromImage(letterboxed_, blob_, params_.scale, cv::Size(), mean, params_.swap_rb, false, CV_32F);
}

bool DnnDetector::class_selected(int class_index) const {
  return selected_.empty() || std::binary_search(selected_.begin(), selected_.end(), class_index);
}

void DnnDetector::decode(const cv::Mat& output, const std::string& output_name, const Mapping& mapping,
                         const cv::Size& image_size) {
  // Both decodings take rows of 5 + C values: [N, 5+C], or [1, N, 5+C] with a batch of one.
  cv::Mat rows;
  if (output.dims == 2) rows = output;
  else if (output.dims == 3 && output.size[0] == 1) rows = cv::Mat(output.size[1], output.size[2], output.type(), output.data);
  else
    VP_THROW("network output '" << output_name << "' has shape " << shape_text(output) << "; decoding " << decoding_
                                << " needs rows of [cx, cy, w, h, objectness, class scores...]: [N, 5+C] or [1, N, 5+C]");
  if (rows.type() != CV_32F)
    VP_THROW("network output '" << output_name << "' holds " << cv::typeToString(rows.type()) << ", expected 32-bit float");
  const int class_count = rows.cols - 5;
  if (class_count < 1)
    VP_THROW("network output '" << output_name << "' has shape " << shape_text(output) << ": rows of " << rows.cols
                                << " values, decoding " << decoding_ << " needs at least 6 (4 box, objectness, 1 class)");
  if (!names_.empty() && class_count != static_cast<int>(names_.size()))
    VP_THROW("network output '" << output_name << "' scores " << class_count << " classes but names file '"
                                << params_.names << "' names " << names_.size());
  if (!selected_.empty() && selected_.back() >= class_count)
    VP_THROW("classes: index " << selected_.back() << " is out of range of the network's " << class_count
                               << " classes (output '" << output_name << "')");

  const bool normalised = decoding_ == "yolo";
  const double unit_x = normalised ? params_.input_width : 1.0, unit_y = normalised ? params_.input_height : 1.0;
  for (int r = 0; r < rows.rows; ++r) {
    const float* row = rows.ptr<float>(r);
    int best = -1;
    float best_score = -1.0f;
    for (int c = 0; c < class_count; ++c) {
      if (!class_selected(c)) continue;
      if (row[5 + c] > best_score) {
        best_score = row[5 + c];
        best = c;
      }
    }
    if (best < 0) continue;
    // yolo: the Region layer already multiplied the class scores by the objectness.
    const float score = normalised ? best_score : row[4] * best_score;
    if (!(score >= params_.score_threshold) || score <= 0.0f) continue;
    const double cx = row[0] * unit_x, cy = row[1] * unit_y, w = row[2] * unit_x, h = row[3] * unit_y;
    // Network-input pixels (origin at the input's corner) -> image pixels, SDK convention (-0.5).
    double x0 = (cx - w / 2 - mapping.offset_x) / mapping.factor_x - 0.5;
    double y0 = (cy - h / 2 - mapping.offset_y) / mapping.factor_y - 0.5;
    double x1 = (cx + w / 2 - mapping.offset_x) / mapping.factor_x - 0.5;
    double y1 = (cy + h / 2 - mapping.offset_y) / mapping.factor_y - 0.5;
    x0 = std::clamp(x0, -0.5, image_size.width - 0.5);
    x1 = std::clamp(x1, -0.5, image_size.width - 0.5);
    y0 = std::clamp(y0, -0.5, image_size.height - 0.5);
    y1 = std::clamp(y1, -0.5, image_size.height - 0.5);
    if (!(x1 > x0 && y1 > y0)) continue;  // degenerate, or entirely outside the image (padding)
    boxes_.emplace_back(x0, y0, x1 - x0, y1 - y0);
    scores_.push_back(score);
    labels_.push_back(best);
  }
}

Detections DnnDetector::detect(const cv::Mat& bgr) {
  VP_CHECK(!net_.empty(), "detect.dnn: detect() before open()");
  VP_CHECK(!bgr.empty() && bgr.type() == CV_8UC3, "detect.dnn needs a non-empty 8-bit BGR image");
  Mapping mapping;
  make_blob(bgr, mapping);
  const auto start = std::chrono::steady_clock::now();
  try {
    net_.setInput(blob_);
    net_.forward(outputs_, output_names_);
  } catch (const cv::Exception& e) {
    VP_THROW("network forward pass failed on a " << params_.input_width << "x" << params_.input_height
                                                 << " input (input_width x input_height): " << e.err);
  }
  forward_ms_total_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  boxes_.clear();
  scores_.clear();
  labels_.clear();
  for (size_t i = 0; i < outputs_.size(); ++i) decode(outputs_[i], output_names_[i], mapping, bgr.size());

  std::vector<int> kept;
  const auto suppress = [&](const std::vector<int>& candidates) {
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    for (int i : candidates) {
      boxes.push_back(boxes_[static_cast<size_t>(i)]);
      scores.push_back(scores_[static_cast<size_t>(i)]);
    }
    std::vector<int> survivors;
    // Every candidate already passed the score threshold; 0 here keeps them all eligible.
    cv::dnn::NMSBoxes(boxes, scores, 0.0f, static_cast<float>(params_.nms_threshold), survivors);
    for (int s : survivors) kept.push_back(candidates[static_cast<size_t>(s)]);
  };
  if (params_.nms_threshold >= 1.0) {
    for (size_t i = 0; i < boxes_.size(); ++i) kept.push_back(static_cast<int>(i));
  } else if (params_.nms_per_class) {
    std::map<int, std::vector<int>> by_class;
    for (size_t i = 0; i < boxes_.size(); ++i) by_class[labels_[i]].push_back(static_cast<int>(i));
    for (const auto& [label, candidates] : by_class) suppress(candidates);
  } else {
    std::vector<int> all(boxes_.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    suppress(all);
  }
  // Highest score first; equal scores keep the network's row order.
  std::sort(kept.begin(), kept.end());
  std::stable_sort(kept.begin(), kept.end(),
                   [&](int a, int b) { return scores_[static_cast<size_t>(a)] > scores_[static_cast<size_t>(b)]; });
  if (kept.size() > static_cast<size_t>(params_.max_detections)) kept.resize(static_cast<size_t>(params_.max_detections));

  Detections out;
  out.image_size = bgr.size();
  for (int i : kept) {
    Detection d;
    d.box = boxes_[static_cast<size_t>(i)];
    d.score = scores_[static_cast<size_t>(i)];
    d.label = labels_[static_cast<size_t>(i)];
    d.label_name = names_.empty() ? std::to_string(d.label) : names_[static_cast<size_t>(d.label)];
    out.items.push_back(std::move(d));
  }
  return out;
}

void DnnDetector::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  ++frames_;
  if (image.mat.empty() || image.mat.depth() != CV_8U ||
      (image.mat.channels() != 1 && image.mat.channels() != 3 && image.mat.channels() != 4))
    VP_THROW("frame " << ctx.frame_index() << ": detect.dnn needs a non-empty 8-bit grey, BGR or BGRA image, got "
                      << image.mat.cols << "x" << image.mat.rows << " " << cv::typeToString(image.mat.type()));
  cv::Mat bgr = image.mat;
  if (bgr.channels() == 1) cv::cvtColor(image.mat, bgr, cv::COLOR_GRAY2BGR);
  else if (bgr.channels() == 4) cv::cvtColor(image.mat, bgr, cv::COLOR_BGRA2BGR);
  Detections detections;
  try {
    detections = detect(bgr);
  } catch (const Error& e) {
    VP_THROW("frame " << ctx.frame_index() << ": " << e.what());
  }
  detections.camera = image.camera;
  if (!detections.items.empty()) ++frames_with_detection_;
  detections_ += detections.items.size();
  ctx.put(kDetections, std::move(detections));
}

Metrics DnnDetector::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"frames_with_detection_count", static_cast<double>(frames_with_detection_)},
           {"detections_count", static_cast<double>(detections_)},
           {"forward_ms_mean", frames_ ? forward_ms_total_ / static_cast<double>(frames_) : 0.0}}};
}

}  // namespace visionpipe::detect
