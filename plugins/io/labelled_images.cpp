#include "labelled_images.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"

namespace visionpipe::io {

namespace fs = std::filesystem;

namespace {

constexpr std::array<std::string_view, 11> kImageExtensions = {
    ".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm", ".pnm", ".tif", ".tiff", ".webp", ".jpe"};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool is_image_file(const fs::path& file) {
  const std::string extension = lower(file.extension().string());
  return std::find(kImageExtensions.begin(), kImageExtensions.end(), extension) != kImageExtensions.end();
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

// Every image file of `folder` (and its sub-folders with `recursive`), natural order; `key` is the
// path relative to the folder.
std::vector<LabelledImages::Sample> images_in(const std::string& folder, bool recursive, const char* what,
                                              LabelledImages::Kind kind) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    VP_THROW("`" << what << "`: '" << folder << "' " << (fs::exists(folder, ec) ? "is not a folder" : "does not exist"));
  std::vector<LabelledImages::Sample> samples;
  const auto add = [&](const fs::directory_entry& entry) {
    std::error_code e;
    if (!entry.is_regular_file(e) || !is_image_file(entry.path())) return;
    samples.push_back({entry.path().string(), fs::relative(entry.path(), folder, e).generic_string(), kind, {}, {}});
  };
  try {
    if (recursive) {
      for (const auto& entry : fs::recursive_directory_iterator(folder)) add(entry);
    } else {
      for (const auto& entry : fs::directory_iterator(folder)) add(entry);
    }
  } catch (const fs::filesystem_error& e) {
    VP_THROW("`" << what << "`: cannot read folder '" << folder << "': " << e.code().message());
  }
  if (samples.empty()) {
    std::string extensions;
    for (auto x : kImageExtensions) {
      // Two += rather than one concatenation: the latter trips GCC 12's false -Wrestrict warning.
      if (!extensions.empty()) extensions += ' ';
      extensions += x;
    }
    VP_THROW("`" << what << "`: folder '" << folder << "' holds no image" << (recursive ? " (searched recursively)" : "")
                 << "; image files end in " << extensions);
  }
  std::sort(samples.begin(), samples.end(),
            [](const auto& a, const auto& b) { return natural_less(a.file, b.file); });
  return samples;
}

std::vector<std::string> read_names(const std::string& file) {
  std::ifstream in(file);
  if (!in) VP_THROW("`names`: cannot read '" << file << "'");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (!line.empty()) names.push_back(line);
  }
  if (names.empty()) VP_THROW("`names`: '" << file << "' lists no class name");
  return names;
}

bool parse_int(const std::string& text, int& value) {
  const auto* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

bool parse_double(const std::string& text, double& value) {
  const auto* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

const char* kind_name(LabelledImages::Kind kind) {
  switch (kind) {
    case LabelledImages::Kind::kPositive: return "positives";
    case LabelledImages::Kind::kNegative: return "negatives";
    case LabelledImages::Kind::kFrame: return "frames";
  }
  return "?";
}

}  // namespace

void LabelledImages::Params::declare(ParamBinder<Params>& b) {
  b.field("positives", &Params::positives, "folder of positive crops (every image file in it)").path();
  b.field("negatives", &Params::negatives, "folder of negative crops (every image file in it)").path();
  b.field("frames", &Params::frames, "folder of full frames, each with a YOLO label file <stem>.txt beside it").path();
  b.field("list", &Params::list,
          "list file: '<image> positive', '<image> negative' or '<image>' (a frame with its .txt label) per line")
      .path();
  b.field("recursive", &Params::recursive, "frames: also read the sub-folders of `frames`");
  b.field("names", &Params::names, "class names, one per line (darknet .names); class ids must be below their count")
      .path();
  b.field("classes", &Params::classes, "frames: keep only the objects of these class ids; [] = all").min(0);
  b.field("crop_label_name", &Params::crop_label_name,
          "label_name of a positive crop's box; empty = the first of `names`, or 'object' without names")
      .deprecated_alias("crop_label");
  b.field("missing_labels", &Params::missing_labels,
          "a frame without a label file: an error, skipped (counted), or a frame without objects")
      .choices({"error", "skip", "empty"});
  b.field("split_fraction", &Params::split_fraction, "fraction of each kind held back as the test part").range(0.0, 1.0);
  b.field("split_seed", &Params::split_seed, "seed of the split (a hash of seed and relative file path)");
  b.field("groups", &Params::groups,
          "CSV files 'image,group,...' (header line first; image relative to the CSV): split whole groups")
      .path();
  b.field("split_part", &Params::split_part, "which part to emit").choices({"all", "train", "test"});
  b.field("shuffle", &Params::shuffle, "emit the selected images in a seeded random order");
  b.field("shuffle_seed", &Params::shuffle_seed, "seed of the shuffle");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const int ways = (!p.positives.empty() || !p.negatives.empty() ? 1 : 0) + (p.frames.empty() ? 0 : 1) +
                     (p.list.empty() ? 0 : 1);
    if (ways == 0)
      issues.push_back({"positives", "set crop folders (`positives`, `negatives`), a `frames` folder, or a `list` file"});
    else if (ways > 1)
      issues.push_back({p.list.empty() ? "frames" : "list",
                        "set only one of: crop folders (`positives`, `negatives`), `frames`, `list`"});
    if (p.split_part == "test" && p.split_fraction <= 0.0)
      issues.push_back({"split_fraction", "split_part: test needs split_fraction > 0 (the test part is empty)"});
    if (p.split_part == "train" && p.split_fraction >= 1.0)
      issues.push_back({"split_fraction", "split_part: train needs split_fraction < 1 (the train part is empty)"});
  });
}

std::uint64_t LabelledImages::split_hash(int seed, const std::string& key) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return splitmix64(h ^ splitmix64(static_cast<std::uint64_t>(static_cast<std::int64_t>(seed))));
}

void LabelledImages::split(std::vector<Sample> samples, double fraction, int seed, std::vector<Sample>& test,
                           std::vector<Sample>& train) {
  std::vector<std::pair<std::uint64_t, size_t>> ranking;
  ranking.reserve(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) ranking.emplace_back(split_hash(seed, samples[i].key), i);
  // Ties (equal hashes) are broken by the key, so the ranking never depends on the input order.
  std::sort(ranking.begin(), ranking.end(), [&](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : samples[a.second].key < samples[b.second].key;
  });
  const auto test_count = static_cast<size_t>(std::llround(fraction * static_cast<double>(samples.size())));
  std::vector<Sample> test_part, train_part;
  for (size_t r = 0; r < ranking.size(); ++r)
    (r < test_count ? test_part : train_part).push_back(std::move(samples[ranking[r].second]));
  const auto natural = [](const Sample& a, const Sample& b) { return natural_less(a.file, b.file); };
  std::sort(test_part.begin(), test_part.end(), natural);
  std::sort(train_part.begin(), train_part.end(), natural);
  test.insert(test.end(), std::make_move_iterator(test_part.begin()), std::make_move_iterator(test_part.end()));
  train.insert(train.end(), std::make_move_iterator(train_part.begin()), std::make_move_iterator(train_part.end()));
}

std::vector<std::string> LabelledImages::test_groups(std::vector<std::string> groups, double fraction, int seed) {
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
  std::vector<std::pair<std::uint64_t, std::string>> ranking;
  for (auto& g : groups) ranking.emplace_back(split_hash(seed, g), std::move(g));
  std::sort(ranking.begin(), ranking.end());
  const auto test_count = static_cast<size_t>(std::llround(fraction * static_cast<double>(ranking.size())));
  std::vector<std::string> test;
  for (size_t r = 0; r < test_count; ++r) test.push_back(ranking[r].second);
  std::sort(test.begin(), test.end());
  return test;
}

std::vector<LabelledImages::LabelBox> LabelledImages::read_label_file(const std::string& file, int class_count) {
  std::ifstream in(file);
  if (!in) VP_THROW("cannot read label file '" << file << "'");
  std::vector<LabelBox> boxes;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) continue;
    std::istringstream fields(line);
    std::vector<std::string> tokens;
    for (std::string t; fields >> t;) tokens.push_back(t);
    const auto where = [&] { return file + ":" + std::to_string(line_number) + ": "; };
    if (tokens.size() != 5)
      VP_THROW(where() << "expected 'class cx cy w h' (5 fields), got " << tokens.size() << " field(s): '" << trim(line)
                       << "'");
    LabelBox box;
    if (!parse_int(tokens[0], box.class_id))
      VP_THROW(where() << "class '" << tokens[0] << "' is not an integer");
    if (box.class_id < 0 || (class_count > 0 && box.class_id >= class_count))
      VP_THROW(where() << "class " << box.class_id << " is out of range"
                       << (class_count > 0 ? " [0, " + std::to_string(class_count - 1) + "] of the names file"
                                           : std::string(": class ids are >= 0")));
    double* values[4] = {&box.cx, &box.cy, &box.w, &box.h};
    const char* names[4] = {"cx", "cy", "w", "h"};
    for (int i = 0; i < 4; ++i) {
      if (!parse_double(tokens[static_cast<size_t>(i) + 1], *values[i]))
        VP_THROW(where() << names[i] << " '" << tokens[static_cast<size_t>(i) + 1] << "' is not a number");
      const bool size = i >= 2;
      if (*values[i] < 0.0 || *values[i] > 1.0 || (size && *values[i] == 0.0))
        VP_THROW(where() << names[i] << " = " << tokens[static_cast<size_t>(i) + 1] << " is outside "
                         << (size ? "(0, 1]" : "[0, 1]") << " (YOLO labels are normalised by the image size)");
    }
    boxes.push_back(box);
  }
  return boxes;
}

void LabelledImages::open(const OpenContext& ctx) {
  class_names_.clear();
  if (!params_.names.empty()) class_names_ = read_names(params_.names);
  const int class_count = static_cast<int>(class_names_.size());
  for (int c : params_.classes)
    if (class_count > 0 && c >= class_count)
      VP_THROW("`classes`: class " << c << " is out of range [0, " << class_count - 1 << "] of names file '"
                                   << params_.names << "'");

  std::vector<Sample> positives, negatives, frames;
  if (!params_.positives.empty()) positives = images_in(params_.positives, false, "positives", Kind::kPositive);
  if (!params_.negatives.empty()) negatives = images_in(params_.negatives, false, "negatives", Kind::kNegative);
  if (!params_.frames.empty()) frames = images_in(params_.frames, params_.recursive, "frames", Kind::kFrame);
  if (!params_.list.empty()) {
    std::ifstream in(params_.list);
    if (!in) VP_THROW("`list`: cannot read '" << params_.list << "'");
    const fs::path base = fs::path(params_.list).parent_path();
    std::string line;
    int line_number = 0;
    while (std::getline(in, line)) {
      ++line_number;
      const std::string text = trim(line);
      if (text.empty() || text[0] == '#') continue;
      std::istringstream fields(text);
      std::vector<std::string> tokens;
      for (std::string t; fields >> t;) tokens.push_back(t);
      const std::string where = params_.list + ":" + std::to_string(line_number) + ": ";
      if (tokens.size() > 2)
        VP_THROW(where << "expected '<image> [positive|negative]', got '" << text << "' (paths with spaces are not supported)");
      Kind kind = Kind::kFrame;
      if (tokens.size() == 2) {
        if (tokens[1] == "positive") kind = Kind::kPositive;
        else if (tokens[1] == "negative") kind = Kind::kNegative;
        else VP_THROW(where << "unknown tag '" << tokens[1] << "' (expected positive or negative)");
      }
      const fs::path file = fs::path(tokens[0]).is_absolute() ? fs::path(tokens[0]) : base / tokens[0];
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) VP_THROW(where << "'" << file.string() << "' does not exist or is not a file");
      Sample sample{file.string(), fs::path(tokens[0]).lexically_normal().generic_string(), kind, {}, {}};
      (kind == Kind::kPositive ? positives : kind == Kind::kNegative ? negatives : frames).push_back(std::move(sample));
    }
    if (positives.empty() && negatives.empty() && frames.empty())
      VP_THROW("`list`: '" << params_.list << "' names no image");
  }

  // Groups: image -> group key, from the CSV files.
  std::vector<std::string> test_group_keys;
  if (!params_.groups.empty()) {
    std::map<std::string, std::string> group_of;
    for (const auto& csv : params_.groups) {
      std::ifstream in(csv);
      if (!in) VP_THROW("`groups`: cannot read '" << csv << "'");
      const fs::path base = fs::path(csv).parent_path();
      std::string line;
      int line_number = 0;
      while (std::getline(in, line)) {
        if (++line_number == 1 || trim(line).empty()) continue;  // the header
        const auto first = line.find(',');
        const auto second = first == std::string::npos ? std::string::npos : line.find(',', first + 1);
        const std::string image = first == std::string::npos ? std::string() : trim(line.substr(0, first));
        const std::string group = first == std::string::npos ? std::string() : trim(line.substr(first + 1, second - first - 1));
        if (image.empty() || group.empty())
          VP_THROW(csv << ":" << line_number << ": expected 'image,group,...', got '" << trim(line) << "'");
        group_of[fs::weakly_canonical(base / image).string()] = group;
      }
    }
    std::vector<std::string> keys;
    for (auto* kind : {&positives, &negatives, &frames}) {
      for (auto& sample : *kind) {
        const auto it = group_of.find(fs::weakly_canonical(sample.file).string());
        if (it == group_of.end()) VP_THROW("`groups`: '" << sample.file << "' is in none of the group files");
        sample.group = it->second;
        keys.push_back(sample.group);
      }
    }
    test_group_keys = test_groups(std::move(keys), params_.split_fraction, params_.split_seed);
  }

  // Frames: read the label files now, so a malformed one fails before the first frame.
  std::vector<Sample> labelled;
  skipped_unlabelled_ = 0;
  for (auto& sample : frames) {
    const fs::path label = fs::path(sample.file).replace_extension(".txt");
    std::error_code ec;
    if (!fs::is_regular_file(label, ec)) {
      if (params_.missing_labels == "error")
        VP_THROW("frame '" << sample.file << "' has no label file '" << label.string()
                           << "' (set missing_labels: skip or empty to accept that)");
      if (params_.missing_labels == "skip") {
        ++skipped_unlabelled_;
        continue;
      }
    } else {
      for (const auto& box : read_label_file(label.string(), class_count))
        if (params_.classes.empty() ||
            std::find(params_.classes.begin(), params_.classes.end(), box.class_id) != params_.classes.end())
          sample.objects.push_back(box);
    }
    labelled.push_back(std::move(sample));
  }
  if (!frames.empty() && labelled.empty())
    VP_THROW("`" << (params_.list.empty() ? "frames" : "list") << "`: all " << frames.size()
                 << " frame(s) lack a label file (missing_labels: skip)");
  frames = std::move(labelled);
  if (skipped_unlabelled_ > 0)
    ctx.log(LogLevel::kWarning, std::to_string(skipped_unlabelled_) + " frame(s) without a label file skipped");

  available_ = positives.size() + negatives.size() + frames.size();
  selected_.clear();
  std::ostringstream summary;
  for (auto* kind : {&positives, &negatives, &frames}) {
    if (kind->empty()) continue;
    const size_t total = kind->size();
    const char* name = kind_name(kind->front().kind);
    std::vector<Sample> test, train;
    if (params_.groups.empty()) {
      split(std::move(*kind), params_.split_fraction, params_.split_seed, test, train);
    } else {
      for (auto& sample : *kind)
        (std::binary_search(test_group_keys.begin(), test_group_keys.end(), sample.group) ? test : train)
            .push_back(std::move(sample));
    }
    auto& part = params_.split_part == "test" ? test : train;
    if (params_.split_part == "all") {
      // Both parts, back in natural order.
      part.insert(part.end(), std::make_move_iterator(test.begin()), std::make_move_iterator(test.end()));
      std::sort(part.begin(), part.end(), [](const Sample& a, const Sample& b) { return natural_less(a.file, b.file); });
    }
    if (part.empty())
      VP_THROW("the " << params_.split_part << " part of the " << total << " " << name << " is empty (split_fraction "
                      << params_.split_fraction << "); use more images or another split_fraction");
    summary << (summary.tellp() > 0 ? ", " : "") << part.size() << " of " << total << " " << name;
    selected_.insert(selected_.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  if (params_.shuffle) {
    // Fisher-Yates with splitmix64, not std::shuffle: the same order with every standard library.
    std::uint64_t state = static_cast<std::uint64_t>(static_cast<std::int64_t>(params_.shuffle_seed));
    for (size_t i = selected_.size(); i > 1; --i) {
      state = splitmix64(state);
      std::swap(selected_[i - 1], selected_[state % i]);
    }
  }
  std::string split_text = "split_part " + params_.split_part + ", split_fraction " +
                           format_number(params_.split_fraction) + ", split_seed " + std::to_string(params_.split_seed);
  if (!params_.groups.empty()) split_text += ", " + std::to_string(test_group_keys.size()) + " test group(s)";
  ctx.log(LogLevel::kInfo, "selected " + summary.str() + " (" + split_text + ")");
  next_ = 0;
  frames_ = positives_ = negatives_ = labelled_frames_ = objects_ = 0;
}

void LabelledImages::process(ProcessContext& ctx) {
  if (next_ == selected_.size()) {
    ctx.end_of_stream();
    return;
  }
  const Sample& sample = selected_[next_++];
  cv::Mat mat = read_image(sample.file, cv::IMREAD_COLOR, ctx.frame_index());

  const std::string stem = fs::path(sample.file).stem().string();
  Detections truth;
  truth.camera = stem;
  truth.image_size = mat.size();
  switch (sample.kind) {
    case Kind::kPositive: {
      std::string label = params_.crop_label_name;
      if (label.empty()) label = class_names_.empty() ? "object" : class_names_.front();
      truth.items.push_back({cv::Rect2d(0, 0, mat.cols, mat.rows), 1.0, 0, label});
      ++positives_;
      break;
    }
    case Kind::kNegative: ++negatives_; break;
    case Kind::kFrame: {
      const double width = mat.cols, height = mat.rows;
      for (const auto& box : sample.objects) {
        const std::string name = box.class_id < static_cast<int>(class_names_.size())
                                     ? class_names_[static_cast<size_t>(box.class_id)]
                                     : std::to_string(box.class_id);
        truth.items.push_back({cv::Rect2d((box.cx - box.w / 2) * width, (box.cy - box.h / 2) * height,
                                          box.w * width, box.h * height),
                               1.0, box.class_id, name});
      }
      ++labelled_frames_;
      objects_ += sample.objects.size();
      break;
    }
  }
  ctx.put(kImage, Image{std::move(mat), stem});
  ctx.put(kTruth, std::move(truth));
  ++frames_;
}

Metrics LabelledImages::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"positives_count", static_cast<double>(positives_)},
           {"negatives_count", static_cast<double>(negatives_)},
           {"labelled_frames_count", static_cast<double>(labelled_frames_)},
           {"objects_count", static_cast<double>(objects_)},
           {"available_count", static_cast<double>(available_)},
           {"skipped_unlabelled_count", static_cast<double>(skipped_unlabelled_)}}};
}

}  // namespace visionpipe::io
