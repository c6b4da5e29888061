#include "image_pairs.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"
#include "image_sequence.hpp"

namespace visionpipe::io {
namespace {

ValueCheck valid_regex() {
  return {"a regular expression (ECMAScript)", [](const ParamValue& v) -> std::string {
            const auto* text = std::get_if<std::string>(&v);
            if (!text) return {};
            try {
              std::regex re(*text);
            } catch (const std::regex_error& e) {
              return "is not a valid regular expression: " + std::string(e.what());
            }
            return {};
          }};
}

// One side's files by pair key, and each file's key in the files' order. Throws naming a file
// without a key and both files of a shared key.
struct KeyedFiles {
  std::vector<std::string> keys;               // keys[i] is files[i]'s
  std::map<std::string, std::string> file_of;  // key -> file
};

KeyedFiles keyed(const std::vector<std::string>& files, const std::regex& re, const std::string& pair_key,
                 const char* side) {
  KeyedFiles out;
  for (const std::string& file : files) {
    const std::string stem = std::filesystem::path(file).stem().string();
    std::smatch match;
    if (!std::regex_search(stem, match, re))
      VP_THROW(side << " file '" << file << "': pair_key '" << pair_key << "' does not match its name '" << stem
                    << "', so it cannot be paired");
    const std::string key = match.size() > 1 ? match[1].str() : match[0].str();
    const auto [it, inserted] = out.file_of.emplace(key, file);
    if (!inserted)
      VP_THROW(side << " files '" << it->second << "' and '" << file << "' share the pair key '" << key
                    << "'; each key must name one pair");
    out.keys.push_back(key);
  }
  return out;
}

}  // namespace

void ImagePairs::Params::declare(ParamBinder<Params>& b) {
  b.field("left", &Params::left, "glob of the left image files").path().check(checks::non_empty());
  b.field("right", &Params::right, "glob of the right image files").path().check(checks::non_empty());
  b.field("pair_key", &Params::pair_key,
          "regex searched in each file stem: its first group (or the whole match) pairs a left and a right file")
      .check(valid_regex());
  b.field("color", &Params::color, "how to decode: 8-bit BGR, 8-bit gray, or as stored")
      .choices({"color", "gray", "unchanged"});
  b.field("left_camera", &Params::left_camera, "camera name stored in the left images");
  b.field("right_camera", &Params::right_camera, "camera name stored in the right images");
  b.field("fps", &Params::fps, "frame rate used for timestamps (timestamp = frame / fps)")
      .unit("Hz")
      .max(1e6)
      .check(positive());
}

std::vector<std::pair<std::string, std::string>> ImagePairs::pair_files(const std::vector<std::string>& left,
                                                                        const std::vector<std::string>& right,
                                                                        const std::string& pair_key) {
  const std::regex re(pair_key);
  const auto left_keys = keyed(left, re, pair_key, "left");
  const auto right_keys = keyed(right, re, pair_key, "right");
  const auto counts = [&] {
    return " (" + std::to_string(left.size()) + " left, " + std::to_string(right.size()) + " right file(s))";
  };
  for (const auto& [key, file] : right_keys.file_of)
    if (!left_keys.file_of.count(key))
      VP_THROW("right file '" << file << "' (pair key '" << key << "') has no left partner" << counts());
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i < left.size(); ++i) {  // natural order of the left files
    const auto partner = right_keys.file_of.find(left_keys.keys[i]);
    if (partner == right_keys.file_of.end())
      VP_THROW("left file '" << left[i] << "' (pair key '" << left_keys.keys[i] << "') has no right partner"
                             << counts());
    pairs.emplace_back(left[i], partner->second);
  }
  return pairs;
}

void ImagePairs::open(const OpenContext&) {
  std::vector<std::string> files[2];
  const std::string* patterns[2] = {&params_.left, &params_.right};
  for (int side = 0; side < 2; ++side) {
    files[side] = ImageSequence::expand_glob(*patterns[side]);
    if (files[side].empty())
      VP_THROW((side == 0 ? "left" : "right") << " pattern '" << *patterns[side] << "' matches no file");
  }
  pairs_ = pair_files(files[0], files[1], params_.pair_key);
  next_ = 0;
  frames_emitted_ = 0;
}

void ImagePairs::process(ProcessContext& ctx) {
  if (next_ == pairs_.size()) {
    ctx.end_of_stream();
    return;
  }
  const auto& [left_file, right_file] = pairs_[next_++];
  cv::Mat left = read_image(left_file, imread_flags(params_.color), ctx.frame_index());
  cv::Mat right = read_image(right_file, imread_flags(params_.color), ctx.frame_index());
  ctx.set_timestamp_ns(std::llround(static_cast<double>(frames_emitted_) * 1e9 / params_.fps));
  ctx.put(kLeft, Image{std::move(left), params_.left_camera, std::filesystem::path(left_file).filename().string()});
  ctx.put(kRight, Image{std::move(right), params_.right_camera, std::filesystem::path(right_file).filename().string()});
  ++frames_emitted_;
}

Metrics ImagePairs::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_emitted_)}}};
}

}  // namespace visionpipe::io
