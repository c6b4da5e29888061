#include "disparity_filters.hpp"

#include <cmath>

namespace visionpipe::stereo {

std::int64_t left_right_check(cv::Mat& left, const cv::Mat& right, bool right_negated, float max_difference) {
  CV_Assert(left.type() == CV_32FC1 && right.type() == CV_32FC1 && left.size() == right.size());
  const float sign = right_negated ? -1.0f : 1.0f;
  std::int64_t invalidated = 0;
  for (int y = 0; y < left.rows; ++y) {
    float* row = left.ptr<float>(y);
    const float* partner = right.ptr<float>(y);
    for (int x = 0; x < left.cols; ++x) {
      const float d = row[x];
      if (!Disparity::is_valid(d)) continue;
      const int xr = static_cast<int>(std::lround(static_cast<float>(x) - d));
      const bool consistent = xr >= 0 && xr < left.cols && Disparity::is_valid(partner[xr]) &&
                              std::abs(sign * partner[xr] - d) <= max_difference;
      if (!consistent) {
        row[x] = Disparity::kInvalid;
        ++invalidated;
      }
    }
  }
  return invalidated;
}

std::int64_t remove_small_segments(cv::Mat& values, int max_size, float max_difference, std::vector<int>& labels) {
  CV_Assert(values.type() == CV_32FC1 && values.isContinuous());
  const int w = values.cols, h = values.rows;
  const std::size_t n = values.total();
  float* v = values.ptr<float>();
  labels.assign(n, -1);  // -1 not visited; else the pixel's segment size is decided in its flood
  std::vector<int> stack, members;
  std::int64_t invalidated = 0;
  for (std::size_t start = 0; start < n; ++start) {
    if (labels[start] >= 0 || !Disparity::is_valid(v[start])) continue;
    // Flood fill of the segment holding `start` (4-neighbours, |d_p - d_q| <= max_difference).
    members.clear();
    stack.assign(1, static_cast<int>(start));
    labels[start] = 0;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      members.push_back(p);
      const int x = p % w, y = p / w;
      const int neighbours[4] = {x > 0 ? p - 1 : -1, x + 1 < w ? p + 1 : -1, y > 0 ? p - w : -1,
                                 y + 1 < h ? p + w : -1};
      for (const int q : neighbours) {
        if (q < 0 || labels[q] >= 0 || !Disparity::is_valid(v[q]) || std::abs(v[q] - v[p]) > max_difference) continue;
        labels[q] = 0;
        stack.push_back(q);
      }
    }
    if (static_cast<int>(members.size()) <= max_size) {
      for (const int p : members) v[p] = Disparity::kInvalid;
      invalidated += static_cast<std::int64_t>(members.size());
    }
  }
  return invalidated;
}

void LeftRightCheck::Params::declare(ParamBinder<Params>& b) {
  b.field("max_difference", &Params::max_difference,
          "largest difference between a pixel's disparity and its match's in the right view")
      .unit("px").range(0, 1024);
}

void LeftRightCheck::process(ProcessContext& ctx) {
  const Disparity& left = ctx.require(kLeft);
  const Disparity& right = ctx.require(kRight);
  if (left.values.size() != right.values.size())
    VP_THROW("frame " << ctx.frame_index() << ": the left disparity is " << left.values.cols << "x" << left.values.rows
                      << " but the right one is " << right.values.cols << "x" << right.values.rows
                      << "; both views of one rectified pair have one size");
  Disparity out = left;
  out.values = left.values.clone();
  // OpenCV's right matchers search [-(min + num) + 1, -min]: a range entirely <= 0 holds -d.
  const bool negated = right.num_disparities > 0 && right.min_disparity + right.num_disparities - 1 <= 0 &&
                       left.min_disparity + left.num_disparities - 1 > 0;
  invalidated_ += static_cast<std::uint64_t>(
      left_right_check(out.values, right.values, negated, static_cast<float>(params_.max_difference)));
  ++frames_;
  ctx.put(kChecked, std::move(out));
}

Metrics LeftRightCheck::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["invalidated_count"] = static_cast<double>(invalidated_);
  return m;
}

void SmallSegmentRemoval::Params::declare(ParamBinder<Params>& b) {
  b.field("max_size", &Params::max_size, "segments of at most this many pixels are invalidated; 0 = none")
      .unit("px").range(0, 1 << 24);
  b.field("max_difference", &Params::max_difference,
          "neighbours whose disparities differ by at most this belong to one segment")
      .unit("px").range(0, 1024);
}

void SmallSegmentRemoval::process(ProcessContext& ctx) {
  const Disparity& in = ctx.require(kDisparity);
  Disparity out = in;
  out.values = in.values.clone();
  invalidated_ += static_cast<std::uint64_t>(
      remove_small_segments(out.values, params_.max_size, static_cast<float>(params_.max_difference), labels_));
  ++frames_;
  ctx.put(kFiltered, std::move(out));
}

Metrics SmallSegmentRemoval::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["invalidated_count"] = static_cast<double>(invalidated_);
  return m;
}

}  // namespace visionpipe::stereo
