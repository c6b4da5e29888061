#include "matcher_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

namespace visionpipe::stereo {

MatcherInputs prepare_inputs(const Image& left, const Image& right, bool need_gray, std::uint64_t frame,
                             cv::Mat& scratch_left, cv::Mat& scratch_right) {
  for (const Image* img : {&left, &right}) {
    const char* side = img == &left ? "left" : "right";
    if (img->mat.empty()) VP_THROW("frame " << frame << ": the " << side << " image is empty");
    if (img->mat.depth() != CV_8U || (img->mat.channels() != 1 && img->mat.channels() != 3))
      VP_THROW("frame " << frame << ": the " << side << " image must be 8-bit gray or BGR (OpenCV's matchers "
                        << "take 8-bit input), got " << img->mat.channels() << " channel(s) of depth "
                        << cv::depthToString(img->mat.depth()) << "; convert it upstream (image.convert)");
  }
  if (left.mat.size() != right.mat.size())
    VP_THROW("frame " << frame << ": left image is " << left.mat.cols << "x" << left.mat.rows << " but right is "
                      << right.mat.cols << "x" << right.mat.rows << "; a rectified pair has one size");
  if (left.mat.channels() != right.mat.channels())
    VP_THROW("frame " << frame << ": left image has " << left.mat.channels() << " channel(s), right has "
                      << right.mat.channels() << "; decode both as gray or both as colour");
  MatcherInputs in{left.mat, right.mat};
  if (need_gray && left.mat.channels() == 3) {
    cv::cvtColor(left.mat, scratch_left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right.mat, scratch_right, cv::COLOR_BGR2GRAY);
    in.left = scratch_left;
    in.right = scratch_right;
  }
  return in;
}

void fixed_to_float(const cv::Mat& fixed, int min_disparity, cv::Mat& out) {
  CV_Assert(fixed.type() == CV_16SC1);
  out.create(fixed.size(), CV_32FC1);
  const int threshold = min_disparity * kDisparityScale;
  constexpr float kInverseScale = 1.0f / kDisparityScale;  // exact: a power of two
  for (int y = 0; y < fixed.rows; ++y) {
    const short* src = fixed.ptr<short>(y);
    float* dst = out.ptr<float>(y);
    int x = 0;
#if CV_SIMD128
    // One pass, 8 pixels at a time: this runs on every matched frame, and a scalar loop costs a
    // few per cent of a BM match on small images.
    const cv::v_int32x4 v_threshold = cv::v_setall_s32(threshold);
    const cv::v_float32x4 v_scale = cv::v_setall_f32(kInverseScale);
    const cv::v_float32x4 v_invalid = cv::v_setall_f32(Disparity::kInvalid);
    for (; x + 8 <= fixed.cols; x += 8) {
      cv::v_int32x4 low, high;
      cv::v_expand(cv::v_load(src + x), low, high);
      cv::v_store(dst + x, cv::v_select(cv::v_reinterpret_as_f32(low < v_threshold), v_invalid,
                                        cv::v_cvt_f32(low) * v_scale));
      cv::v_store(dst + x + 4, cv::v_select(cv::v_reinterpret_as_f32(high < v_threshold), v_invalid,
                                            cv::v_cvt_f32(high) * v_scale));
    }
#endif
    for (; x < fixed.cols; ++x)
      dst[x] = src[x] < threshold ? Disparity::kInvalid : static_cast<float>(src[x]) * kInverseScale;
  }
}

void float_to_fixed(const cv::Mat& values, int min_disparity, cv::Mat& out) {
  CV_Assert(values.type() == CV_32FC1);
  out.create(values.size(), CV_16SC1);
  const short invalid = static_cast<short>((min_disparity - 1) * kDisparityScale);
  for (int y = 0; y < values.rows; ++y) {
    const float* src = values.ptr<float>(y);
    short* dst = out.ptr<short>(y);
    for (int x = 0; x < values.cols; ++x)
      dst[x] = Disparity::is_valid(src[x]) ? cv::saturate_cast<short>(src[x] * kDisparityScale) : invalid;
  }
}

RoiPlan plan_roi(const cv::Rect& roi, cv::Size image_size, int min_disparity, int num_disparities, int context,
                 int min_size) {
  RoiPlan plan;
  plan.roi = roi & cv::Rect(0, 0, image_size.width, image_size.height);
  if (plan.roi.empty()) {
    plan.roi = {};
    return plan;
  }
  // x_right = x_left - d with d in [min, min + num - 1]: the right pixels a ROI column can match
  // lie up to max_d to its left (or -min_d to its right when min_d < 0). Both images are cropped
  // to the same window because OpenCV matches images of one size; the extra left columns of the
  // left crop are exactly the ones OpenCV cannot match anyway (x < max_d).
  const int max_d = min_disparity + num_disparities - 1;
  int x0 = plan.roi.x - std::max(max_d, 0) - context;
  int x1 = plan.roi.x + plan.roi.width + std::max(-min_disparity, 0) + context;
  int y0 = plan.roi.y - context;
  int y1 = plan.roi.y + plan.roi.height + context;
  auto grow = [](int& lo, int& hi, int limit, int want) {
    if (hi - lo >= want) return;
    const int missing = want - (hi - lo);
    lo -= missing / 2;
    hi += missing - missing / 2;
    if (lo < 0) { hi -= lo; lo = 0; }
    if (hi > limit) { lo -= hi - limit; hi = limit; }
  };
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image_size.width);
  y1 = std::min(y1, image_size.height);
  grow(x0, x1, image_size.width, min_size);
  grow(y0, y1, image_size.height, min_size);
  plan.crop = cv::Rect(cv::Point(std::max(x0, 0), std::max(y0, 0)),
                       cv::Point(std::min(x1, image_size.width), std::min(y1, image_size.height)));
  return plan;
}

Disparity run_matcher(cv::StereoMatcher& matcher, const MatcherInputs& in, const Roi* roi, int context,
                      int min_size, std::uint64_t frame, MatchScratch& scratch) {
  Disparity out;
  out.min_disparity = matcher.getMinDisparity();
  out.num_disparities = matcher.getNumDisparities();
  try {
    if (!roi) {
      matcher.compute(in.left, in.right, scratch.fixed);
      fixed_to_float(scratch.fixed, out.min_disparity, out.values);
      return out;
    }
    out.values.create(in.left.size(), CV_32FC1);
    out.values.setTo(Disparity::kInvalid);
    const RoiPlan plan = plan_roi(roi->rect, in.left.size(), out.min_disparity, out.num_disparities, context,
                                  min_size);
    if (plan.roi.empty()) return out;
    // Crops are views (no copy); OpenCV's matchers accept submatrices.
    matcher.compute(in.left(plan.crop), in.right(plan.crop), scratch.fixed);
    const cv::Rect inside(plan.roi.tl() - plan.crop.tl(), plan.roi.size());
    cv::Mat target = out.values(plan.roi);
    fixed_to_float(scratch.fixed(inside), out.min_disparity, target);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << frame << ": OpenCV refused to match " << in.left.cols << "x" << in.left.rows
                      << " images: " << e.err);
  }
  return out;
}

void check_roi_request(const Roi* roi, const std::string& view, const Image& left, std::uint64_t frame) {
  if (roi && view == "right")
    VP_THROW("frame " << frame << ": ROI matching is for the left view; disconnect 'roi' or use view: left");
  if (roi && !roi->camera.empty() && !left.camera.empty() && roi->camera != left.camera)
    VP_THROW("frame " << frame << ": the ROI is in camera '" << roi->camera << "' but the left image is camera '"
                      << left.camera << "'; the matcher's ROI is in left-image pixels");
}

Disparity match_view(cv::StereoMatcher& matcher, const std::string& view, const MatcherInputs& in,
                     const Image& left, const Image& right, const Roi* roi, int block_size, int roi_context,
                     std::uint64_t frame, MatchScratch& scratch) {
  check_roi_request(roi, view, left, frame);
  Disparity out;
  if (view == "right") {
    const MatcherInputs swapped{in.right, in.left};
    out = run_matcher(matcher, swapped, nullptr, 0, 0, frame, scratch);
    out.camera = right.camera;
  } else {
    const int context = block_size / 2 + roi_context;
    out = run_matcher(matcher, in, roi, context, block_size + 1, frame, scratch);
    out.camera = left.camera;
  }
  return out;
}

cv::Ptr<cv::StereoMatcher> matcher_for_view(const cv::Ptr<cv::StereoMatcher>& left, const std::string& view) {
  if (view == "right") return cv::ximgproc::createRightMatcher(left);
  return left;
}

void check_speckle_range(int speckle_window_size, int speckle_range, std::vector<ParamIssue>& issues) {
  if (speckle_window_size > 0 && speckle_range == 0)
    issues.push_back({"speckle_range", "is 0 while speckle_window_size is " + std::to_string(speckle_window_size) +
                                           ": speckle filtering would only join equal disparities; set a range "
                                           "(e.g. 1-2 px) or speckle_window_size: 0"});
}

Metrics OpenCvMatcherState::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames);
  m.values["roi_frames_count"] = static_cast<double>(roi_frames);
  return m;
}

Disparity match_opencv_frame(cv::StereoMatcher& matcher, const OpenCvMatchSettings& settings, const Image& left,
                             const Image& right, const Roi* roi, std::uint64_t frame, OpenCvMatcherState& state) {
  const MatcherInputs in = prepare_inputs(left, right, settings.need_gray, frame, state.gray_left, state.gray_right);
  if (settings.min_side > 0 && (in.left.cols <= settings.min_side || in.left.rows <= settings.min_side))
    VP_THROW("frame " << frame << ": images are " << in.left.cols << "x" << in.left.rows
                      << "; the matcher needs both sides larger than block_size = " << settings.min_side);
  Disparity out = match_view(matcher, settings.view, in, left, right, roi, settings.block_size, settings.roi_context,
                             frame, state.match);
  ++state.frames;
  if (roi) ++state.roi_frames;
  return out;
}

double focal_length_px(double image_width_px, double horizontal_fov_deg) {
  return 0.5 * image_width_px / std::tan(0.5 * horizontal_fov_deg * std::numbers::pi / 180.0);
}

double expected_disparity_px(double baseline_m, double distance_m, double horizontal_fov_deg, double image_width_px) {
  return focal_length_px(image_width_px, horizontal_fov_deg) * baseline_m / distance_m;
}

int scaled_to_width(int penalty, int width, int smoothness_width) {
  if (smoothness_width <= 0) return penalty;
  return static_cast<int>(std::lround(static_cast<double>(penalty) * width / smoothness_width));
}

int num_disparities_to_reach(double disparity_px, int min_disparity) {
  // Searched: min .. min + num - 1; reach ceil(d).
  const double needed = std::ceil(disparity_px) - min_disparity + 1;
  const int n = static_cast<int>(std::max(needed, 1.0));
  return (n + 15) / 16 * 16;
}

std::string missing_geometry_problem(const WorkingRange& r) {
  if (r.working_distance_m <= 0) return {};
  std::vector<std::string> missing;
  if (r.baseline_m <= 0) missing.push_back("baseline_m");
  if (r.horizontal_fov_deg <= 0) missing.push_back("horizontal_fov_deg");
  if (r.image_width_px <= 0) missing.push_back("image_width_px");
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    return "is set but " + list + (missing.size() == 1 ? " is" : " are") +
           " not: the search range cannot be checked against the working distance";
  }
  return {};
}

std::string search_range_problem(const WorkingRange& r, int min_disparity, int num_disparities) {
  if (r.working_distance_m <= 0) return {};
  if (std::string missing = missing_geometry_problem(r); !missing.empty()) return "working_distance_m " + missing;
  const double f = focal_length_px(r.image_width_px, r.horizontal_fov_deg);
  const double expected = f * r.baseline_m / r.working_distance_m;
  const int top = min_disparity + num_disparities - 1;
  if (expected <= top) return {};
  std::ostringstream os;
  os.precision(3);
  os << std::fixed;
  os << "searches disparities " << min_disparity << ".." << top << " px, but a point at the working distance "
     << r.working_distance_m << " m has " << expected << " px (f = (" << r.image_width_px << " / 2) / tan("
     << r.horizontal_fov_deg << " / 2) = " << f << " px, baseline " << r.baseline_m
     << " m); nothing nearer than ";
  if (top > 0)
    os << f * r.baseline_m / top << " m";
  else
    os << "infinity";
  os << " is matched: set num_disparities: " << num_disparities_to_reach(expected, min_disparity)
     << " (or raise min_disparity)";
  return os.str();
}

void check_prior_inputs(const Disparity* prior, const Disparity* spread, cv::Size images, const std::string& camera,
                        const std::string& view, std::uint64_t frame) {
  if (spread && !prior) VP_THROW("frame " << frame << ": a prior_spread came without a prior");
  for (const Disparity* map : {prior, spread}) {
    if (!map) continue;
    const char* what = map == prior ? "prior" : "prior_spread";
    if (map->values.size() != images || map->values.type() != CV_32FC1)
      VP_THROW("frame " << frame << ": the " << what << " is " << map->values.cols << "x" << map->values.rows
                        << " but the images are " << images.width << "x" << images.height);
    if (!map->camera.empty() && !camera.empty() && map->camera != camera)
      VP_THROW("frame " << frame << ": the " << what << " is of camera '" << map->camera << "' but this map is of camera '"
                        << camera << "' (view: " << view << ")");
  }
}

}  // namespace visionpipe::stereo
