#include "compose.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace visionpipe::view {

namespace {

const cv::Scalar kLabelColour(255, 255, 255);
const cv::Scalar kStripColour(40, 40, 40);
const cv::Scalar kRoiColour(255, 255, 255);
// Detection boxes, one colour per label (label modulo the count), BGR.
const cv::Scalar kBoxColours[] = {{0, 255, 0}, {0, 0, 255}, {255, 0, 0}, {0, 255, 255}, {255, 0, 255}, {255, 255, 0}};

void put_text(cv::Mat& canvas, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour) {
  cv::putText(canvas, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// Any image as 8-bit BGR: grey expanded, 16-bit and float stretched from their minimum to their maximum.
void to_bgr8(const cv::Mat& in, cv::Mat& out) {
  cv::Mat eight = in;
  if (in.depth() != CV_8U) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(in.reshape(1), &lo, &hi);
    const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
    in.convertTo(eight, CV_MAKETYPE(CV_8U, in.channels()), scale, -lo * scale);
  }
  if (eight.channels() == 1) cv::cvtColor(eight, out, cv::COLOR_GRAY2BGR);
  else if (eight.channels() == 4) cv::cvtColor(eight, out, cv::COLOR_BGRA2BGR);
  else if (eight.channels() == 3) eight.copyTo(out);
  else VP_THROW("cannot show an image of " << in.channels() << " channels (1, 3 or 4 only)");
}

std::string seconds_text(std::int64_t ns) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f s", static_cast<double>(ns) / 1e9);
  return text;
}

}  // namespace

size_t ViewComposer::tile_of(const std::string& camera, size_t index, const ViewFrame& frame) const {
  if (!camera.empty())
    for (size_t k = 0; k < frame.images.size(); ++k)
      if (frame.images[k] && frame.images[k]->camera == camera) return k;
  return std::min(index, frame.images.size() - 1);
}

cv::Rect ViewComposer::tile_rect(size_t k) const {
  const int col = static_cast<int>(k) % columns_, row = static_cast<int>(k) / columns_;
  return {col * tile_size_.width, row * (tile_size_.height + kLabelHeight) + kLabelHeight, tile_size_.width,
          tile_size_.height};
}

const cv::Mat& ViewComposer::compose(const ViewFrame& frame) {
  const size_t n = frame.images.size();
  if (n == 0) VP_THROW("nothing to show: no image input");
  // Tiles take the size of the first image there is (a camera may miss a frame).
  const Image* first = nullptr;
  for (const Image* image : frame.images)
    if (image && !image->mat.empty()) {
      first = image;
      break;
    }
  if (!first) VP_THROW("frame " << frame.frame_index << ": no image to show (every image input is empty)");
  const cv::Size first_size = first->mat.size();
  tile_size_ = first_size;
  if (options_.tile_width > 0)
    tile_size_ = {options_.tile_width,
                  std::max(1, static_cast<int>(std::lround(static_cast<double>(first_size.height) * options_.tile_width /
                                                            first_size.width)))};
  columns_ = options_.columns > 0 ? options_.columns : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  columns_ = std::min<int>(columns_, static_cast<int>(n));
  const int rows = static_cast<int>((n + columns_ - 1) / columns_);
  const cv::Size size(columns_ * tile_size_.width, rows * (tile_size_.height + kLabelHeight) + kStatusHeight);
  canvas_.create(size, CV_8UC3);
  canvas_.setTo(cv::Scalar::all(0));
  scales_.assign(n, 1.0);

  for (size_t k = 0; k < n; ++k) {
    const cv::Rect tile = tile_rect(k);
    cv::rectangle(canvas_, cv::Rect(tile.x, tile.y - kLabelHeight, tile.width, kLabelHeight), kStripColour,
                  cv::FILLED);
    std::string label = k < options_.labels.size() ? options_.labels[k] : "";
    if (label.empty() && frame.images[k]) label = frame.images[k]->camera;
    if (label.empty()) label = "image " + std::to_string(k);
    put_text(canvas_, label, {tile.x + 4, tile.y - 6}, 0.45, kLabelColour);
    if (frame.images[k] && !frame.images[k]->mat.empty()) draw_tile(k, *frame.images[k]);
  }
  for (size_t i = 0; i < frame.rois.size(); ++i)
    if (frame.rois[i]) draw_roi(*frame.rois[i], tile_of(frame.rois[i]->camera, i, frame));
  for (size_t i = 0; i < frame.detections.size(); ++i)
    if (frame.detections[i]) draw_detections(*frame.detections[i], tile_of(frame.detections[i]->camera, i, frame));
  for (size_t i = 0; i < frame.positions.size(); ++i)
    if (frame.positions[i]) draw_positions(*frame.positions[i], tile_of(frame.positions[i]->frame, i, frame));

  const int status_y = size.height - kStatusHeight;
  cv::rectangle(canvas_, cv::Rect(0, status_y, size.width, kStatusHeight), kStripColour, cv::FILLED);
  std::string status = "frame " + std::to_string(frame.frame_index) + "  " + seconds_text(frame.timestamp_ns);
  if (!frame.state.empty()) status += "  " + frame.state;
  put_text(canvas_, status, {4, status_y + 16}, 0.45, kLabelColour);
  return canvas_;
}

void ViewComposer::draw_tile(size_t k, const Image& image) {
  to_bgr8(image.mat, scratch_);
  const cv::Rect tile = tile_rect(k);
  const double scale = std::min(static_cast<double>(tile.width) / scratch_.cols,
                                static_cast<double>(tile.height) / scratch_.rows);
  scales_[k] = scale;
  cv::Mat target = canvas_(tile);
  if (scale == 1.0) {
    scratch_.copyTo(target(cv::Rect(0, 0, scratch_.cols, scratch_.rows)));
    return;
  }
  const cv::Size scaled(std::max(1, static_cast<int>(std::lround(scratch_.cols * scale))),
                        std::max(1, static_cast<int>(std::lround(scratch_.rows * scale))));
  cv::resize(scratch_, target(cv::Rect(cv::Point(0, 0), scaled)), scaled, 0, 0,
             scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
}

void ViewComposer::draw_detections(const Detections& detections, size_t k) {
  const cv::Rect tile = tile_rect(k);
  cv::Mat target = canvas_(tile);
  const double s = scales_[k];
  for (const Detection& d : detections.items) {
    const cv::Scalar& colour = kBoxColours[static_cast<size_t>(std::abs(d.label)) % std::size(kBoxColours)];
    const cv::Rect box(cv::Point(static_cast<int>(std::lround(d.box.x * s)), static_cast<int>(std::lround(d.box.y * s))),
                       cv::Point(static_cast<int>(std::lround((d.box.x + d.box.width) * s)),
                                 static_cast<int>(std::lround((d.box.y + d.box.height) * s))));
    cv::rectangle(target, box, colour, 2);
    char score[32];
    std::snprintf(score, sizeof score, "%.2f", d.score);
    const std::string name = d.label_name.empty() ? std::to_string(d.label) : d.label_name;
    put_text(target, name + " " + score, {box.x, std::max(12, box.y - 4)}, 0.4, colour);
  }
}

void ViewComposer::draw_roi(const Roi& roi, size_t k) {
  if (roi.rect.empty()) return;
  const double s = scales_[k];
  const cv::Rect scaled(static_cast<int>(std::lround(roi.rect.x * s)), static_cast<int>(std::lround(roi.rect.y * s)),
                        static_cast<int>(std::lround(roi.rect.width * s)),
                        static_cast<int>(std::lround(roi.rect.height * s)));
  cv::Mat target = canvas_(tile_rect(k));
  cv::rectangle(target, scaled, kRoiColour, 1);
}

void ViewComposer::draw_positions(const Points3D& positions, size_t k) {
  cv::Mat target = canvas_(tile_rect(k));
  const double s = scales_[k];
  const cv::Scalar colour(0, 255, 255);
  auto id_of = [&](size_t i) { return i < positions.ids.size() ? std::to_string(positions.ids[i]) : std::to_string(i); };
  if (options_.positions_intrinsics.size() == 4) {
    const double fx = options_.positions_intrinsics[0], fy = options_.positions_intrinsics[1];
    const double cx = options_.positions_intrinsics[2], cy = options_.positions_intrinsics[3];
    for (size_t i = 0; i < positions.points.size(); ++i) {
      const cv::Point3d& p = positions.points[i];
      if (!(p.z > 0)) continue;  // behind the camera (or not a number): nowhere in the image
      const cv::Point at(static_cast<int>(std::lround((fx * p.x / p.z + cx) * s)),
                         static_cast<int>(std::lround((fy * p.y / p.z + cy) * s)));
      cv::drawMarker(target, at, colour, cv::MARKER_CROSS, 12, 2);
      put_text(target, "#" + id_of(i), at + cv::Point(6, -6), 0.4, colour);
    }
    return;
  }
  const size_t lines = std::min<size_t>(positions.points.size(), kMaxPositionLines);
  for (size_t i = 0; i < lines; ++i) {
    const cv::Point3d& p = positions.points[i];
    char text[128];
    std::snprintf(text, sizeof text, "#%s %.3f %.3f %.3f m %s", id_of(i).c_str(), p.x, p.y, p.z,
                  positions.frame.c_str());
    put_text(target, text, {4, target.rows - 6 - 16 * static_cast<int>(lines - 1 - i)}, 0.4, colour);
  }
}

}  // namespace visionpipe::view
