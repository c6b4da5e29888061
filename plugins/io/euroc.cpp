#include "euroc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

#include "common.hpp"

namespace visionpipe::io {
namespace {

namespace fs = std::filesystem;

// The mav0 folder `folder` names: folder/mav0, or folder itself when it holds the sensor folders.
fs::path mav0_folder(const fs::path& folder) {
  std::error_code ec;
  if (fs::is_directory(folder / "mav0", ec)) return folder / "mav0";
  if (fs::is_directory(folder / "cam0", ec) || fs::is_directory(folder / "imu0", ec)) return folder;
  VP_THROW("'" << folder.string() << "' is no EuRoC/ASL recording: it holds neither mav0/ nor cam0/ or imu0/");
}

std::string milliseconds(std::int64_t nanoseconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f ms", static_cast<double>(nanoseconds) / 1e6);
  return text;
}

std::string listed(const fs::path& list, const TimedFile& row) {
  return list.string() + ":" + std::to_string(row.line) + " (" + row.path.filename().string() + ")";
}

// The row of `rows` nearest in time to `timestamp_ns` (ties: the earlier); rows sorted, not empty.
size_t nearest_row(const std::vector<TimedFile>& rows, std::int64_t timestamp_ns) {
  const auto after = std::lower_bound(rows.begin(), rows.end(), timestamp_ns,
                                      [](const TimedFile& r, std::int64_t t) { return r.timestamp_ns < t; });
  size_t best = static_cast<size_t>(std::min(after, rows.end() - 1) - rows.begin());
  if (after != rows.begin()) {
    const size_t before = static_cast<size_t>(after - rows.begin()) - 1;
    if (after == rows.end() || timestamp_ns - rows[before].timestamp_ns <= after->timestamp_ns - timestamp_ns)
      best = before;
  }
  return best;
}

}  // namespace

void Euroc::Params::declare(ParamBinder<Params>& b) {
  b.field("folder", &Params::folder, "the recording: the folder holding mav0/ (or mav0 itself)").path().required();
  b.field("cameras", &Params::cameras, "replay the camera frames (cam0 on `left`)");
  b.field("stereo", &Params::stereo, "with cameras: also cam1 on `right`, paired with cam0");
  b.field("imu", &Params::imu, "replay imu0 on `imu`");
  b.field("color", &Params::color, "how to decode the images: 8-bit BGR, 8-bit gray, or as stored")
      .choices({"color", "gray", "unchanged"});
  b.field("pair_tolerance_ms", &Params::pair_tolerance_ms,
          "largest cam0/cam1 timestamp difference of a stereo pair")
      .unit("ms").range(0, 1000);
  b.field("start", &Params::start, "camera frames (rows of cam0/data.csv) skipped at the start").min(0);
  b.field("limit", &Params::limit, "most camera frames replayed; 0 = all").min(0);
  b.field("imu_span", &Params::imu_span,
          "with cameras: replay IMU samples from the first selected frame to the last (frames), or all of them")
      .choices({"frames", "all"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.cameras && !p.imu) issues.push_back({"cameras", "nothing to replay: set cameras or imu (or both)"});
    if (!p.cameras && p.start > 0)
      issues.push_back({"start", "start selects camera frames and cameras is false (io.imu_csv selects IMU samples)"});
    if (!p.cameras && p.limit > 0)
      issues.push_back({"limit", "limit selects camera frames and cameras is false (io.imu_csv selects IMU samples)"});
  });
}

void Euroc::open_cameras(const fs::path& mav0, const OpenContext& ctx) {
  const fs::path cam0_list = mav0 / "cam0" / "data.csv";
  const std::vector<TimedFile> cam0 = read_timed_file_list(cam0_list, TimeUnit::kNanoseconds, mav0 / "cam0" / "data");
  if (cam0.empty()) VP_THROW("'" << cam0_list.string() << "' lists no frame");
  std::vector<Frame> all(cam0.size());
  for (size_t i = 0; i < cam0.size(); ++i) all[i].left = cam0[i];

  const fs::path cam1_list = mav0 / "cam1" / "data.csv";
  if (params_.stereo) {
    const std::vector<TimedFile> cam1 = read_timed_file_list(cam1_list, TimeUnit::kNanoseconds, mav0 / "cam1" / "data");
    if (cam1.empty()) VP_THROW("'" << cam1_list.string() << "' lists no frame, so cam0's have no partner");
    const auto tolerance_ns = static_cast<std::int64_t>(std::llround(params_.pair_tolerance_ms * 1e6));
    std::vector<std::optional<size_t>> cam0_partner_of(cam1.size());
    for (size_t i = 0; i < cam0.size(); ++i) {
      const size_t j = nearest_row(cam1, cam0[i].timestamp_ns);
      const std::int64_t gap = std::abs(cam1[j].timestamp_ns - cam0[i].timestamp_ns);
      if (gap > tolerance_ns)
        VP_THROW("cam0 frame " << listed(cam0_list, cam0[i]) << " has no cam1 partner: the nearest cam1 frame, "
                               << listed(cam1_list, cam1[j]) << ", is " << milliseconds(gap)
                               << " away, more than pair_tolerance_ms = " << params_.pair_tolerance_ms);
      if (cam0_partner_of[j])
        VP_THROW("cam0 frame " << listed(cam0_list, cam0[i]) << " has no cam1 partner of its own: the nearest cam1 frame, "
                               << listed(cam1_list, cam1[j]) << ", is the partner of cam0 frame "
                               << listed(cam0_list, cam0[*cam0_partner_of[j]]));
      cam0_partner_of[j] = i;
      all[i].right = cam1[j];
    }
    for (size_t j = 0; j < cam1.size(); ++j) {
      if (cam0_partner_of[j]) continue;
      const std::int64_t t = cam1[j].timestamp_ns;
      if (t >= cam0.front().timestamp_ns && t <= cam0.back().timestamp_ns) {
        const size_t i = nearest_row(cam0, t);
        VP_THROW("cam1 frame " << listed(cam1_list, cam1[j]) << " has no cam0 partner: the nearest cam0 frame, "
                               << listed(cam0_list, cam0[i]) << ", is " << milliseconds(std::abs(cam0[i].timestamp_ns - t))
                               << " away and paired with a nearer cam1 frame (pair_tolerance_ms = "
                               << params_.pair_tolerance_ms << ")");
      }
      ++cam1_unpaired_;
    }
    if (cam1_unpaired_ > 0)
      ctx.log(LogLevel::kInfo, std::to_string(cam1_unpaired_) + " cam1 row(s) of '" + cam1_list.string() +
                                   "' lie outside cam0's time span and are not replayed");
  }

  frames_ = select_rows(std::move(all), params_.start, params_.limit, "frame(s) of '" + cam0_list.string() + "'");
  for (const Frame& frame : frames_) {
    check_listed_file_exists(cam0_list, frame.left);
    if (frame.right) check_listed_file_exists(cam1_list, *frame.right);
  }
}

void Euroc::open(const OpenContext& ctx) {
  frames_.clear();
  next_frame_ = 0;
  imu_.reset();
  frames_emitted_ = imu_emitted_ = cam1_unpaired_ = 0;
  const fs::path mav0 = mav0_folder(fs::path(params_.folder).lexically_normal());
  if (params_.cameras) open_cameras(mav0, ctx);
  if (params_.imu) {
    imu_ = std::make_unique<ImuTableReader>(mav0 / "imu0" / "data.csv", ImuTableFormat{});
    std::int64_t begin_ns = std::numeric_limits<std::int64_t>::min();
    imu_end_ns_ = std::numeric_limits<std::int64_t>::max();
    if (params_.cameras && params_.imu_span == "frames") {
      begin_ns = frames_.front().left.timestamp_ns;
      imu_end_ns_ = frames_.back().left.timestamp_ns;
    }
    while (imu_->peek() && imu_->peek()->timestamp_ns < begin_ns) imu_->pop();
  }
}

std::optional<std::int64_t> Euroc::next_imu_timestamp_ns() {
  if (!imu_) return std::nullopt;
  const TimedImuRow* row = imu_->peek();
  if (!row || row->timestamp_ns > imu_end_ns_) return std::nullopt;
  return row->timestamp_ns;
}

std::optional<std::int64_t> Euroc::next_timestamp_ns() {
  std::optional<std::int64_t> next = next_imu_timestamp_ns();
  if (next_frame_ < frames_.size()) {
    const std::int64_t frame_ns = frames_[next_frame_].left.timestamp_ns;
    if (!next || frame_ns < *next) next = frame_ns;
  }
  return next;
}

void Euroc::process(ProcessContext& ctx) {
  const std::optional<std::int64_t> now = next_timestamp_ns();
  if (!now) {
    ctx.end_of_stream();
    return;
  }
  ctx.set_timestamp_ns(*now);
  if (next_frame_ < frames_.size() && frames_[next_frame_].left.timestamp_ns == *now) {
    const Frame& frame = frames_[next_frame_];
    const int flags = imread_flags(params_.color);
    const std::string left_file = frame.left.path.string();
    ctx.put(kLeft, Image{read_image(left_file, flags, ctx.frame_index()), "cam0", left_file});
    if (frame.right) {
      const std::string right_file = frame.right->path.string();
      ctx.put(kRight, Image{read_image(right_file, flags, ctx.frame_index()), "cam1", right_file});
    }
    ++next_frame_;
    ++frames_emitted_;
  }
  if (const TimedImuRow* row = imu_ ? imu_->peek() : nullptr; row && row->timestamp_ns == *now) {
    ctx.put(kImu, row->sample("imu0"));
    imu_->pop();
    ++imu_emitted_;
  }
}

Metrics Euroc::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_emitted_);
  m.values["imu_samples_count"] = static_cast<double>(imu_emitted_);
  m.values["cam1_unpaired_count"] = static_cast<double>(cam1_unpaired_);
  return m;
}

}  // namespace visionpipe::io
