#include "top_view.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include <visionpipe/common/png_file.hpp>

namespace visionpipe::eval {

namespace {

// Distinct colours (BGR) by id, the truth drawn in a lighter shade of its id's colour.
const cv::Scalar kColours[] = {{40, 40, 220}, {200, 120, 30}, {40, 160, 40}, {160, 40, 160}, {30, 150, 220}, {120, 120, 40}};
cv::Scalar colour_of(size_t k) { return kColours[k % (sizeof(kColours) / sizeof(kColours[0]))]; }
cv::Scalar lighter(const cv::Scalar& c) { return {(c[0] + 2 * 255) / 3, (c[1] + 2 * 255) / 3, (c[2] + 2 * 255) / 3}; }

// The grid step giving 4 to 10 lines over `extent` metres.
double grid_step(double extent) {
  for (double step : {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0})
    if (extent / step <= 10) return step;
  return std::pow(10.0, std::ceil(std::log10(extent / 10)));
}

}  // namespace

void TopView::Params::declare(ParamBinder<Params>& b) {
  b.field("path", &Params::path, "the PNG written at the end, relative to the run's --output folder").output_path()
      .check(checks::non_empty());
  b.field("ids", &Params::ids, "draw only these target ids; empty = all").min(0);
  b.field("size_px", &Params::size_px, "the picture's longer side").unit("px").range(200, 8000);
  b.field("margin_m", &Params::margin_m, "space around the points' extent").unit("m").range(0, 1000);
  b.field("require_same_frame", &Params::require_same_frame,
          "fail when a packet names no frame or another than the first (the plot is of one frame's x-y plane)");
}

Contract TopView::contract() {
  return Contract{}
      .input(kEstimate)
      .input(kTruth)
      .metric("estimates_count", "count", MetricGoal::kNone, "estimated positions drawn")
      .metric("truths_count", "count", MetricGoal::kNone, "true positions drawn")
      .metric("written_count", "count", MetricGoal::kNone, "pictures written (1, or 0 when no point came)");
}

void TopView::open(const OpenContext& ctx) {
  log_ = &ctx;
  refuse_run_report_path(params_.path, ctx.output_dir());
  estimates_.clear();
  truths_.clear();
  frame_.clear();
  estimate_count_ = truth_count_ = written_ = 0;
}

void TopView::collect(const Points3D& points, std::map<int, std::vector<cv::Point2d>>& into, std::uint64_t& count,
                      const char* which) {
  if (params_.require_same_frame) {
    if (points.frame.empty())
      VP_THROW("the " << which << " names no coordinate frame (require_same_frame): a top view is of one frame's x-y plane");
    if (frame_.empty()) frame_ = points.frame;
    if (points.frame != frame_)
      VP_THROW("the " << which << " is in frame '" << points.frame << "' but the earlier points in '" << frame_
                      << "': move one into the other's frame with geometry.transform (require_same_frame)");
  }
  if (points.ids.size() != points.points.size())
    VP_THROW("the " << which << " has " << points.points.size() << " points but " << points.ids.size()
                    << " ids (one id per point: each target is its own line)");
  for (size_t k = 0; k < points.points.size(); ++k) {
    const int id = points.ids[k];
    if (!params_.ids.empty() && std::find(params_.ids.begin(), params_.ids.end(), id) == params_.ids.end()) continue;
    into[id].push_back({points.points[k].x, points.points[k].y});
    ++count;
  }
}

void TopView::process(ProcessContext& ctx) {
  collect(ctx.require(kEstimate), estimates_, estimate_count_, "estimate");
  if (const auto truth = ctx.get(kTruth)) collect(*truth, truths_, truth_count_, "truth");
}

cv::Mat TopView::render() const {
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const auto* series : {&estimates_, &truths_})
    for (const auto& [id, points] : *series)
      for (const cv::Point2d& p : points) {
        lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
        lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
      }
  if (!(lo_x <= hi_x)) return {};
  lo_x -= params_.margin_m, lo_y -= params_.margin_m, hi_x += params_.margin_m, hi_y += params_.margin_m;
  const double extent = std::max({hi_x - lo_x, hi_y - lo_y, 1e-3});
  const int border = 40;
  const double scale = (params_.size_px - 2 * border) / extent;  // px per metre, both axes
  const int width = static_cast<int>(std::ceil((hi_x - lo_x) * scale)) + 2 * border;
  const int height = static_cast<int>(std::ceil((hi_y - lo_y) * scale)) + 2 * border;
  cv::Mat image(std::max(height, 2 * border + 1), std::max(width, 2 * border + 1), CV_8UC3, cv::Scalar(255, 255, 255));
  // x to the right, y up (the frame seen from above, down its z axis).
  const auto to_px = [&](const cv::Point2d& p) {
    return cv::Point(static_cast<int>(std::lround(border + (p.x - lo_x) * scale)),
                     static_cast<int>(std::lround(image.rows - border - (p.y - lo_y) * scale)));
  };
  const double step = grid_step(extent);
  const auto label = [](double v) {
    std::ostringstream s;
    s << std::setprecision(3) << v;
    return s.str();
  };
  for (double x = std::ceil(lo_x / step) * step; x <= hi_x; x += step) {
    cv::line(image, to_px({x, lo_y}), to_px({x, hi_y}), cv::Scalar(225, 225, 225), 1);
    cv::putText(image, label(x), to_px({x, lo_y}) + cv::Point(-10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(90, 90, 90));
  }
  for (double y = std::ceil(lo_y / step) * step; y <= hi_y; y += step) {
    cv::line(image, to_px({lo_x, y}), to_px({hi_x, y}), cv::Scalar(225, 225, 225), 1);
    cv::putText(image, label(y), to_px({lo_x, y}) + cv::Point(-36, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(90, 90, 90));
  }
  size_t k = 0;
  std::map<int, size_t> colour_index;
  for (const auto* series : {&truths_, &estimates_})
    for (const auto& [id, points] : *series) colour_index.emplace(id, colour_index.size());
  for (const auto& [id, points] : truths_) {
    std::vector<cv::Point> line;
    for (const cv::Point2d& p : points) line.push_back(to_px(p));
    cv::polylines(image, line, false, lighter(colour_of(colour_index.at(id))), 3, cv::LINE_AA);
  }
  for (const auto& [id, points] : estimates_)
    for (const cv::Point2d& p : points) cv::circle(image, to_px(p), 2, colour_of(colour_index.at(id)), cv::FILLED, cv::LINE_AA);
  std::ostringstream caption;
  caption << "frame '" << (frame_.empty() ? std::string("?") : frame_) << "', x right, y up; grid " << label(step)
          << " m; dots: estimates, light lines: truth";
  cv::putText(image, caption.str(), {8, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(40, 40, 40));
  for (const auto& [id, index] : colour_index) {
    cv::putText(image, "id " + std::to_string(id), {8, 34 + 16 * static_cast<int>(k++)}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                colour_of(index));
  }
  return image;
}

void TopView::close() {
  const cv::Mat image = render();
  if (image.empty()) {
    if (log_) log_->log(LogLevel::kWarning, "no position came: no top view written to '" + params_.path + "'");
    return;
  }
  common::write_png_atomically(params_.path, image);
  ++written_;
}

Metrics TopView::metrics() const {
  Metrics m;
  m.values["estimates_count"] = static_cast<double>(estimate_count_);
  m.values["truths_count"] = static_cast<double>(truth_count_);
  m.values["written_count"] = static_cast<double>(written_);
  return m;
}

}  // namespace visionpipe::eval
