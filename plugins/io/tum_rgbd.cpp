#include "tum_rgbd.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"

namespace visionpipe::io {
namespace {

namespace fs = std::filesystem;

}  // namespace

void TumRgbd::Params::declare(ParamBinder<Params>& b) {
  // May be written by an earlier run (io.tum_rgbd_writer) after this pipeline is validated; open()
  // names a missing list.
  b.field("folder", &Params::folder, "the recording: the folder holding rgb.txt and depth.txt (may not exist at validate time)")
      .path()
      .may_not_exist()
      .required();
  b.field("color", &Params::color, "how to decode the rgb images: 8-bit BGR, 8-bit gray, or as stored")
      .choices({"color", "gray", "unchanged"});
  b.field("tolerance_ms", &Params::tolerance_ms,
          "largest rgb/depth timestamp difference of a pair (associate.py's max_difference, 0.02 s)")
      .unit("ms").range(0, 10000).check(positive());
  b.field("depth_scale", &Params::depth_scale, "depth PNG units per metre (5000 in the TUM benchmark)")
      .unit("1/m").max(1e9).check(positive());
  b.field("start", &Params::start, "pairs skipped at the start").min(0);
  b.field("limit", &Params::limit, "most pairs replayed; 0 = all").min(0);
}

std::vector<TumRgbd::Pair> TumRgbd::associate(const std::vector<TimedFile>& rgb, const std::vector<TimedFile>& depth,
                                              std::int64_t tolerance_ns) {
  // Both lists are in time order, so each rgb row's candidates are a window of depth rows.
  std::vector<std::tuple<std::int64_t, size_t, size_t>> candidates;  // |dt|, rgb row, depth row
  size_t first = 0;
  for (size_t i = 0; i < rgb.size(); ++i) {
    const std::int64_t t = rgb[i].timestamp_ns;
    while (first < depth.size() && depth[first].timestamp_ns <= t - tolerance_ns) ++first;
    for (size_t j = first; j < depth.size() && depth[j].timestamp_ns < t + tolerance_ns; ++j)
      candidates.emplace_back(std::abs(depth[j].timestamp_ns - t), i, j);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> rgb_used(rgb.size()), depth_used(depth.size());
  std::vector<size_t> depth_of(rgb.size());
  for (const auto& [gap, i, j] : candidates) {
    if (rgb_used[i] || depth_used[j]) continue;
    rgb_used[i] = depth_used[j] = true;
    depth_of[i] = j;
  }
  std::vector<Pair> pairs;
  for (size_t i = 0; i < rgb.size(); ++i)
    if (rgb_used[i]) pairs.push_back({rgb[i], depth[depth_of[i]]});
  return pairs;
}

void TumRgbd::open(const OpenContext& ctx) {
  const fs::path folder = fs::path(params_.folder).lexically_normal();
  const fs::path rgb_list = folder / "rgb.txt", depth_list = folder / "depth.txt";
  // The lists name their files relative to the recording's folder ("rgb/1305031102.175304.png").
  const std::vector<TimedFile> rgb = read_timed_file_list(rgb_list, TimeUnit::kSeconds, folder);
  const std::vector<TimedFile> depth = read_timed_file_list(depth_list, TimeUnit::kSeconds, folder);
  const auto tolerance_ns = static_cast<std::int64_t>(std::llround(params_.tolerance_ms * 1e6));
  std::vector<Pair> all = associate(rgb, depth, tolerance_ns);
  if (all.empty())
    VP_THROW("no rgb frame of '" << rgb_list.string() << "' (" << rgb.size() << " rows) has a depth frame of '"
                                 << depth_list.string() << "' (" << depth.size() << " rows) within tolerance_ms = "
                                 << params_.tolerance_ms);
  rgb_unpaired_ = rgb.size() - all.size();
  depth_unpaired_ = depth.size() - all.size();
  if (rgb_unpaired_ + depth_unpaired_ > 0)
    ctx.log(LogLevel::kInfo, std::to_string(all.size()) + " rgb + depth pairs; " + std::to_string(rgb_unpaired_) +
                                 " rgb and " + std::to_string(depth_unpaired_) + " depth frame(s) without a partner within " +
                                 std::to_string(params_.tolerance_ms) + " ms are skipped");
  pairs_ = select_rows(std::move(all), params_.start, params_.limit, "rgb + depth pair(s) of '" + folder.string() + "'");
  for (const Pair& pair : pairs_) {
    check_listed_file_exists(rgb_list, pair.rgb);
    check_listed_file_exists(depth_list, pair.depth);
  }
  next_ = 0;
  emitted_ = 0;
}

std::optional<std::int64_t> TumRgbd::next_timestamp_ns() {
  if (next_ == pairs_.size()) return std::nullopt;
  return pairs_[next_].rgb.timestamp_ns;
}

void TumRgbd::process(ProcessContext& ctx) {
  if (next_ == pairs_.size()) {
    ctx.end_of_stream();
    return;
  }
  const Pair& pair = pairs_[next_];
  const std::uint64_t frame = ctx.frame_index();
  const std::string rgb_file = pair.rgb.path.string(), depth_file = pair.depth.path.string();
  cv::Mat rgb = read_image(rgb_file, imread_flags(params_.color), frame);
  const cv::Mat raw_depth = read_image(depth_file, cv::IMREAD_UNCHANGED, frame);
  if (raw_depth.type() != CV_16UC1)
    VP_THROW("frame " << frame << ": depth image '" << depth_file << "' is not 16-bit single-channel (got "
                      << raw_depth.channels() << " channel(s) of " << raw_depth.elemSize1() * 8 << "-bit)");
  if (raw_depth.size() != rgb.size())
    VP_THROW("frame " << frame << ": depth image '" << depth_file << "' is " << raw_depth.cols << "x" << raw_depth.rows
                      << " but its rgb image '" << rgb_file << "' is " << rgb.cols << "x" << rgb.rows);
  cv::Mat metres;
  raw_depth.convertTo(metres, CV_32F, 1.0 / params_.depth_scale);
  ctx.set_timestamp_ns(pair.rgb.timestamp_ns);
  ctx.put(kRgb, Image{std::move(rgb), "rgb", rgb_file});
  ctx.put(kDepth, Image{std::move(metres), "depth", depth_file});
  ++next_;
  ++emitted_;
}

Metrics TumRgbd::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(emitted_);
  m.values["rgb_unpaired_count"] = static_cast<double>(rgb_unpaired_);
  m.values["depth_unpaired_count"] = static_cast<double>(depth_unpaired_);
  return m;
}

}  // namespace visionpipe::io
