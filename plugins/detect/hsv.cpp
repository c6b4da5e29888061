#include "hsv.hpp"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace visionpipe::detect {

namespace {

// A [lo, hi] pair, or (when `optional`) an empty list.
ValueCheck range_pair(bool optional) {
  return {optional ? "[] or [lo, hi]" : "[lo, hi]", [optional](const ParamValue& v) -> std::string {
            const auto* l = std::get_if<std::vector<std::int64_t>>(&v);
            if (!l) return {};
            if (l->size() == 2 || (optional && l->empty())) return {};
            return std::string("must be ") + (optional ? "empty or " : "") + "two numbers [lo, hi], got " +
                   std::to_string(l->size());
          }};
}

// Sets `bit` of every entry of `bits` inside [lo, hi]; lo > hi wraps through 0 (hue only).
void mark_range(std::array<std::uint8_t, 256>& bits, int lo, int hi, int period, std::uint8_t bit) {
  for (int v = 0; v < period; ++v) {
    const bool inside = lo <= hi ? (v >= lo && v <= hi) : (v >= lo || v <= hi);
    if (inside) bits[static_cast<size_t>(v)] |= bit;
  }
}

cv::Mat make_kernel(int size, const std::string& shape) {
  if (size <= 1) return {};
  return cv::getStructuringElement(shape == "rect" ? cv::MORPH_RECT : cv::MORPH_ELLIPSE, cv::Size(size, size));
}

}  // namespace

void HsvSegment::Params::declare(ParamBinder<Params>& b) {
  b.field("hue", &Params::hue, "hue range [lo, hi], OpenCV 8-bit hue 0..179; lo > hi wraps through 0 (red: [170, 10])")
      .range(0, 179).check(range_pair(false));
  b.field("saturation", &Params::saturation, "saturation range [lo, hi], 0..255").range(0, 255).check(range_pair(false));
  b.field("value", &Params::value, "value (brightness) range [lo, hi], 0..255").range(0, 255).check(range_pair(false));
  b.field("second_hue", &Params::second_hue, "optional second colour box's hue range; [] = no second box")
      .range(0, 179).check(range_pair(true));
  b.field("second_saturation", &Params::second_saturation,
          "second box's saturation range; [] = the same as saturation")
      .range(0, 255).check(range_pair(true));
  b.field("second_value", &Params::second_value, "second box's value range; [] = the same as value")
      .range(0, 255).check(range_pair(true));
  b.field("blur_kernel_px", &Params::blur_kernel_px, "median filter before the conversion (odd); 0 = none")
      .range(0, 31).unit("px");
  b.field("open_kernel_px", &Params::open_kernel_px, "opening kernel size (removes specks smaller than it); 0/1 = none")
      .range(0, 101).unit("px");
  b.field("close_kernel_px", &Params::close_kernel_px, "closing kernel size (fills holes and gaps); 0/1 = none")
      .range(0, 101).unit("px");
  b.field("kernel_shape", &Params::kernel_shape, "shape of the morphology kernels").choices({"ellipse", "rect"});
  b.field("connectivity", &Params::connectivity, "pixel connectivity of a region: 4 or 8").range(4, 8);
  b.field("min_area_px", &Params::min_area_px, "smallest region kept (pixels)").range(0.0, 1e9).unit("px^2");
  b.field("max_area_px", &Params::max_area_px, "largest region kept (pixels); 0 = no limit").range(0.0, 1e9).unit("px^2");
  b.field("min_fill_ratio", &Params::min_fill_ratio,
          "smallest area / bounding-box area kept (a disc fills pi/4 = 0.785 of its box)")
      .range(0.0, 1.0);
  b.field("max_regions", &Params::max_regions, "highest-scoring regions kept").range(1, 100000);
  b.field("score", &Params::score, "detection score: area (px) or fill_ratio (area / box area)")
      .choices({"area", "fill_ratio"});
  b.field("label", &Params::label, "class index given to every region").range(0, 1e6);
  b.field("label_name", &Params::label_name, "class name given to every region");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    auto ordered = [&](const char* key, const std::vector<int>& r) {
      if (r.size() == 2 && r[0] > r[1])
        issues.push_back({key, "lo must not exceed hi (only hue wraps around), got [" + std::to_string(r[0]) + ", " +
                                   std::to_string(r[1]) + "]"});
    };
    ordered("saturation", p.saturation);
    ordered("value", p.value);
    ordered("second_saturation", p.second_saturation);
    ordered("second_value", p.second_value);
    if (p.second_hue.empty() && !p.second_saturation.empty())
      issues.push_back({"second_saturation", "is set but second_hue is empty (no second colour box)"});
    if (p.second_hue.empty() && !p.second_value.empty())
      issues.push_back({"second_value", "is set but second_hue is empty (no second colour box)"});
    if (p.blur_kernel_px != 0 && p.blur_kernel_px % 2 == 0)
      issues.push_back({"blur_kernel_px", "must be 0 (none) or odd, got " + std::to_string(p.blur_kernel_px)});
    if (p.connectivity != 4 && p.connectivity != 8)
      issues.push_back({"connectivity", "must be 4 or 8, got " + std::to_string(p.connectivity)});
    if (p.max_area_px > 0 && p.max_area_px < p.min_area_px)
      issues.push_back({"max_area_px", "must be 0 (no limit) or at least min_area_px (" + format_value(p.min_area_px) +
                                           "), got " + format_value(p.max_area_px)});
  });
}

HsvSegment::HsvSegment(const Params& params) : params_(params) {
  mark_range(hue_bits_, params_.hue[0], params_.hue[1], 180, 1);
  mark_range(saturation_bits_, params_.saturation[0], params_.saturation[1], 256, 1);
  mark_range(value_bits_, params_.value[0], params_.value[1], 256, 1);
  if (!params_.second_hue.empty()) {
    const auto& s = params_.second_saturation.empty() ? params_.saturation : params_.second_saturation;
    const auto& v = params_.second_value.empty() ? params_.value : params_.second_value;
    mark_range(hue_bits_, params_.second_hue[0], params_.second_hue[1], 180, 2);
    mark_range(saturation_bits_, s[0], s[1], 256, 2);
    mark_range(value_bits_, v[0], v[1], 256, 2);
  }
  open_kernel_ = make_kernel(params_.open_kernel_px, params_.kernel_shape);
  close_kernel_ = make_kernel(params_.close_kernel_px, params_.kernel_shape);
}

Detections HsvSegment::detect(const cv::Mat& bgr, cv::Mat& mask) {
  VP_CHECK(!bgr.empty() && bgr.type() == CV_8UC3, "HSV segmentation needs a non-empty 8-bit BGR image");
  const cv::Mat* source = &bgr;
  if (params_.blur_kernel_px > 1) {
    cv::medianBlur(bgr, smoothed_, params_.blur_kernel_px);
    source = &smoothed_;
  }
  cv::cvtColor(*source, hsv_, cv::COLOR_BGR2HSV);  // 8-bit: H 0..179

  // One pass: a pixel is kept when its H, S and V all lie inside the same box.
  thresholded_.create(hsv_.size(), CV_8UC1);
  for (int y = 0; y < hsv_.rows; ++y) {
    const std::uint8_t* in = hsv_.ptr<std::uint8_t>(y);
    std::uint8_t* out = thresholded_.ptr<std::uint8_t>(y);
    for (int x = 0; x < hsv_.cols; ++x, in += 3)
      out[x] = (hue_bits_[in[0]] & saturation_bits_[in[1]] & value_bits_[in[2]]) ? 255 : 0;
  }

  const cv::Mat* segmented = &thresholded_;
  if (!open_kernel_.empty()) {
    cv::morphologyEx(*segmented, morph_, cv::MORPH_OPEN, open_kernel_);
    segmented = &morph_;
  }
  if (!close_kernel_.empty()) {
    cv::morphologyEx(*segmented, closed_, cv::MORPH_CLOSE, close_kernel_);
    segmented = &closed_;
  }

  const int count = cv::connectedComponentsWithStats(*segmented, labels_, stats_, centroids_, params_.connectivity, CV_32S);
  struct Region {
    int component;
    double area, fill, score;
  };
  std::vector<Region> regions;
  for (int c = 1; c < count; ++c) {  // 0 = background
    const double area = stats_.at<int>(c, cv::CC_STAT_AREA);
    const double box_area =
        static_cast<double>(stats_.at<int>(c, cv::CC_STAT_WIDTH)) * stats_.at<int>(c, cv::CC_STAT_HEIGHT);
    const double fill = area / box_area;
    if (area < params_.min_area_px || (params_.max_area_px > 0 && area > params_.max_area_px) ||
        fill < params_.min_fill_ratio)
      continue;
    regions.push_back({c, area, fill, params_.score == "fill_ratio" ? fill : area});
  }
  // Highest score first; ties by position (component order is raster order) so output is stable.
  std::stable_sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) { return a.score > b.score; });
  if (regions.size() > static_cast<size_t>(params_.max_regions)) regions.resize(static_cast<size_t>(params_.max_regions));

  Detections out;
  out.image_size = bgr.size();
  std::vector<std::uint8_t> kept(static_cast<size_t>(count), 0);
  for (const Region& r : regions) {
    kept[static_cast<size_t>(r.component)] = 255;
    Detection d;
    d.box = cv::Rect2d(stats_.at<int>(r.component, cv::CC_STAT_LEFT) - 0.5,
                       stats_.at<int>(r.component, cv::CC_STAT_TOP) - 0.5, stats_.at<int>(r.component, cv::CC_STAT_WIDTH),
                       stats_.at<int>(r.component, cv::CC_STAT_HEIGHT));
    d.score = r.score;
    d.label = params_.label;
    d.label_name = params_.label_name;
    out.items.push_back(std::move(d));
  }
  mask.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < labels_.rows; ++y) {
    const int* in = labels_.ptr<int>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < labels_.cols; ++x) m[x] = kept[static_cast<size_t>(in[x])];
  }
  return out;
}

void HsvSegment::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  ++frames_;
  if (image.mat.empty() || image.mat.depth() != CV_8U || (image.mat.channels() != 3 && image.mat.channels() != 4))
    VP_THROW("frame " << ctx.frame_index() << ": HSV segmentation needs a non-empty 8-bit BGR or BGRA image, got "
                      << image.mat.cols << "x" << image.mat.rows << " " << cv::typeToString(image.mat.type())
                      << (image.mat.channels() == 1 ? " (a grey image has no hue: read it with color: color)" : ""));
  cv::Mat bgr = image.mat;
  if (bgr.channels() == 4) cv::cvtColor(image.mat, bgr, cv::COLOR_BGRA2BGR);
  cv::Mat mask;  // a new buffer every frame: the packet is shared downstream
  Detections detections = detect(bgr, mask);
  detections.camera = image.camera;
  if (!detections.items.empty()) ++frames_with_region_;
  regions_ += detections.items.size();
  ctx.put(kDetections, std::move(detections));
  ctx.put(kMask, Image{std::move(mask), image.camera});
}

Metrics HsvSegment::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"frames_with_region_count", static_cast<double>(frames_with_region_)},
           {"regions_count", static_cast<double>(regions_)}}};
}

}  // namespace visionpipe::detect
