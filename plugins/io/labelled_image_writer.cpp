#include "labelled_image_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"

namespace visionpipe::io {

namespace fs = std::filesystem;

namespace {

// 10 significant digits: a box read back differs from the written one by < 1e-9 of the image size.
std::string yolo_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

}  // namespace

void LabelledImageWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "folder of the labelled set").output_path();
  b.field("layout", &Params::layout, "frames: image + YOLO .txt; crops: pos/ (truth has a box) and neg/ (none)")
      .choices({"frames", "crops"});
  b.field("filename", &Params::filename,
          "image file name pattern: {index}, {index:06} (zero-padded frame index), {camera}; the extension picks the format")
      .check({"contains {index}, an image extension, no '/'", [](const ParamValue& v) -> std::string {
                auto* s = std::get_if<std::string>(&v);
                return s ? FilenamePattern::problem(*s) : std::string{};
              }});
  b.field("names", &Params::names, "class names written to obj.names (one per line); [] = no names file");
}

LabelledImageWriter::LabelledImageWriter(const Params& params) : params_(params) {
  if (auto problem = FilenamePattern::problem(params_.filename); !problem.empty())
    VP_THROW("filename '" << params_.filename << "': " << problem);
  extension_ = params_.filename.substr(params_.filename.rfind('.'));
}

void LabelledImageWriter::open(const OpenContext&) {
  std::error_code ec;
  for (const char* sub : {"", "pos", "neg"}) {
    if (params_.layout == "frames" && *sub) continue;
    const fs::path folder = fs::path(params_.directory) / sub;
    fs::create_directories(folder, ec);
    if (ec) VP_THROW("cannot create folder '" << folder.string() << "': " << ec.message());
  }
  list_.clear();
  images_ = positives_ = negatives_ = boxes_ = clipped_ = dropped_ = 0;
  opened_ = true;
}

void LabelledImageWriter::process(ProcessContext& ctx) {
  const std::uint64_t index = ctx.frame_index();
  const Image& image = ctx.require(kImage);
  const Detections& truth = ctx.require(kTruth);
  const bool crops = params_.layout == "crops";
  const bool positive = !truth.items.empty();
  const std::string name = FilenamePattern::expand(params_.filename, index, image.camera);
  const std::string relative = crops ? (positive ? "pos/" : "neg/") + name : name;
  const fs::path file = fs::path(params_.directory) / relative;
  if (image.mat.empty()) VP_THROW("frame " << index << ": cannot write '" << file.string() << "': the image is empty");
  if (image.mat.depth() != CV_8U || image.mat.channels() == 2)
    VP_THROW("frame " << index << ": cannot write '" << file.string() << "': a labelled set holds 8-bit images with 1, 3"
                      << " or 4 channels, got depth " << cv::depthToString(image.mat.depth()) << " with "
                      << image.mat.channels() << " channel(s)");

  std::string label_text;
  if (!crops) {
    const double width = image.mat.cols, height = image.mat.rows;
    const cv::Rect2d bounds(0, 0, width, height);
    for (size_t i = 0; i < truth.items.size(); ++i) {
      const Detection& d = truth.items[i];
      if (d.label < 0 || (!params_.names.empty() && d.label >= static_cast<int>(params_.names.size())))
        VP_THROW("frame " << index << ": truth box " << i << " has label " << d.label << ", outside [0, "
                          << (params_.names.empty() ? std::string("inf") : std::to_string(params_.names.size() - 1))
                          << "]" << (params_.names.empty() ? "" : " of `names`"));
      const cv::Rect2d box = d.box & bounds;
      if (box.width <= 0 || box.height <= 0) {
        ++dropped_;
        continue;
      }
      // Label files round to 10 digits: only a clip of more than a thousandth of a pixel counts.
      if (std::abs(box.x - d.box.x) + std::abs(box.y - d.box.y) + std::abs(box.width - d.box.width) +
              std::abs(box.height - d.box.height) > 1e-3)
        ++clipped_;
      label_text += std::to_string(d.label) + " " + yolo_number((box.x + box.width / 2) / width) + " " +
                    yolo_number((box.y + box.height / 2) / height) + " " + yolo_number(box.width / width) + " " +
                    yolo_number(box.height / height) + "\n";
      ++boxes_;
    }
  }

  bool encoded = false;
  std::string reason = "OpenCV cannot encode this image in " + extension_;
  try {
    encoded = cv::imencode(extension_, image.mat, encoded_);
  } catch (const cv::Exception& e) {
    reason = e.err;
  }
  if (!encoded) VP_THROW("frame " << index << ": cannot write '" << file.string() << "': " << reason);
  try {
    write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(encoded_.data()), encoded_.size()));
    if (!crops) write_file_atomically(fs::path(file).replace_extension(".txt"), label_text);
  } catch (const Error& e) {
    VP_THROW("frame " << index << ": " << e.what());
  }
  list_ += relative;
  if (crops) list_ += positive ? " positive" : " negative";
  list_ += "\n";
  ++images_;
  if (crops) ++(positive ? positives_ : negatives_);
}

void LabelledImageWriter::close() {
  if (!opened_) return;
  opened_ = false;
  write_file_atomically(fs::path(params_.directory) / "list.txt", list_);
  if (!params_.names.empty()) {
    std::string text;
    for (const auto& n : params_.names) text += n + "\n";
    write_file_atomically(fs::path(params_.directory) / "obj.names", text);
  }
}

Metrics LabelledImageWriter::metrics() const {
  return {{{"images_written_count", static_cast<double>(images_)},
           {"positives_written_count", static_cast<double>(positives_)},
           {"negatives_written_count", static_cast<double>(negatives_)},
           {"boxes_written_count", static_cast<double>(boxes_)},
           {"boxes_clipped_count", static_cast<double>(clipped_)},
           {"boxes_dropped_count", static_cast<double>(dropped_)}}};
}

}  // namespace visionpipe::io
