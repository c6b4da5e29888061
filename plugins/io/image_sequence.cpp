#include "image_sequence.hpp"

#include <glob.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"

namespace visionpipe::io {

void ImageSequence::Params::declare(ParamBinder<Params>& b) {
  b.field("pattern", &Params::pattern,
          "glob of the image files, sorted in natural order (set this or `files`)")
      .path();
  b.field("files", &Params::files, "explicit list of image files, read in this order (set this or `pattern`)")
      .path();
  b.field("color", &Params::color, "how to decode: 8-bit BGR, 8-bit gray, or as stored")
      .choices({"color", "gray", "unchanged"});
  b.field("camera", &Params::camera, "camera name stored in every image");
  b.field("fps", &Params::fps, "frame rate used for timestamps (timestamp = frame / fps)")
      .unit("Hz")
      .max(1e6)
      .check(positive());
  b.field("loop", &Params::loop, "start again at the first file after the last (endless source)");
  b.field("start", &Params::start, "index of the first file to read, in sorted order").min(0);
  b.field("step", &Params::step, "read every step-th file from start").min(1);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.pattern.empty() && !p.files.empty())
      issues.push_back({"files", "set either `pattern` or `files`, not both"});
    else if (p.pattern.empty() && p.files.empty())
      issues.push_back({"pattern", "set `pattern` (a glob) or `files` (a list of images)"});
  });
}

std::vector<std::string> ImageSequence::expand_glob(const std::string& pattern) {
  glob_t matches{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> files;
  if (rc == 0) {
    for (size_t i = 0; i < matches.gl_pathc; ++i) {
      std::error_code ec;
      // A glob such as "data/*" also matches folders; only files are frames.
      if (std::filesystem::is_regular_file(matches.gl_pathv[i], ec)) files.emplace_back(matches.gl_pathv[i]);
    }
  }
  ::globfree(&matches);
  if (rc != 0 && rc != GLOB_NOMATCH) VP_THROW("cannot expand pattern '" << pattern << "': a folder could not be read");
  natural_sort(files);
  return files;
}

void ImageSequence::open(const OpenContext&) {
  std::vector<std::string> all;
  if (!params_.pattern.empty()) {
    all = expand_glob(params_.pattern);
    if (all.empty()) {
      std::error_code ec;
      if (std::filesystem::is_directory(params_.pattern, ec))
        VP_THROW("pattern '" << params_.pattern << "' is a folder, not a glob of files; did you mean '"
                             << (std::filesystem::path(params_.pattern) / "*.png").string() << "'?");
      VP_THROW("pattern '" << params_.pattern << "' matches no file");
    }
  } else {
    for (size_t i = 0; i < params_.files.size(); ++i) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(params_.files[i], ec))
        VP_THROW("files[" << i << "]: '" << params_.files[i] << "' does not exist or is not a file");
    }
    all = params_.files;
  }
  selected_.clear();
  for (size_t i = static_cast<size_t>(params_.start); i < all.size(); i += static_cast<size_t>(params_.step))
    selected_.push_back(all[i]);
  if (selected_.empty())
    VP_THROW("start = " << params_.start << " skips all " << all.size() << " file(s) of the sequence");
  next_ = 0;
  frames_emitted_ = 0;
}

void ImageSequence::process(ProcessContext& ctx) {
  if (next_ == selected_.size()) {
    if (!params_.loop) {
      ctx.end_of_stream();
      return;
    }
    next_ = 0;
  }
  const std::string& file = selected_[next_++];
  cv::Mat mat = read_image(file, imread_flags(params_.color), ctx.frame_index());
  ctx.set_timestamp_ns(std::llround(static_cast<double>(frames_emitted_) * 1e9 / params_.fps));
  ctx.put(kImage, Image{std::move(mat), params_.camera, std::filesystem::path(file).filename().string()});
  ++frames_emitted_;
}

Metrics ImageSequence::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_emitted_)}}};
}

}  // namespace visionpipe::io
