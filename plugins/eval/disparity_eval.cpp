#include "disparity_eval.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/disparity_colormap.hpp>
#include <visionpipe/common/file_naming.hpp>
#include <visionpipe/common/png_file.hpp>
#include <visionpipe/common/pfm.hpp>

namespace visionpipe::eval {
namespace {

constexpr double kThresholds[4] = {0.5, 1.0, 2.0, 4.0};
constexpr const char* kThresholdNames[4] = {"bad_0_5px_pct", "bad_1px_pct", "bad_2px_pct", "bad_4px_pct"};

bool is_pfm(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".pfm";
}

// NaN when nothing was scored: 0 % bad over no pixel would read as a perfect score.
double percent(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

}  // namespace

void DisparityCounts::add(const DisparityCounts& o) {
  evaluated += o.evaluated;
  valid += o.valid;
  for (int i = 0; i < 4; ++i) bad[i] += o.bad[i];
  abs_error_sum += o.abs_error_sum;
}

void DisparityCounts::report(const std::string& prefix, std::map<std::string, double>& out) const {
  for (int i = 0; i < 4; ++i) out[prefix + kThresholdNames[i]] = percent(bad[i], evaluated);
  out[prefix + "mean_abs_error_px"] =
      valid == 0 ? std::numeric_limits<double>::quiet_NaN() : abs_error_sum / static_cast<double>(valid);
  out[prefix + "density_pct"] = percent(valid, evaluated);
  out[prefix + "evaluated_count"] = static_cast<double>(evaluated);
}

DisparityCounts score_disparity(const cv::Mat& disparity, const cv::Mat& gt, const cv::Mat& mask) {
  CV_Assert(disparity.type() == CV_32FC1 && gt.type() == CV_32FC1 && disparity.size() == gt.size());
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == gt.size()));
  DisparityCounts c;
  for (int y = 0; y < gt.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt.ptr<float>(y);
    const unsigned char* m = mask.empty() ? nullptr : mask.ptr<unsigned char>(y);
    for (int x = 0; x < gt.cols; ++x) {
      if (m && m[x] != 255) continue;
      if (!std::isfinite(g[x])) continue;  // unknown ground truth
      ++c.evaluated;
      if (!Disparity::is_valid(d[x])) {
        for (auto& b : c.bad) ++b;
        continue;
      }
      ++c.valid;
      const double error = std::abs(static_cast<double>(d[x]) - static_cast<double>(g[x]));
      c.abs_error_sum += error;
      for (int i = 0; i < 4; ++i)
        if (error > kThresholds[i]) ++c.bad[i];
    }
  }
  return c;
}

cv::Mat resize_ground_truth(const cv::Mat& gt, cv::Size size) {
  CV_Assert(gt.type() == CV_32FC1 && !gt.empty());
  if (gt.size() == size) return gt.clone();
  cv::Mat out;
  // Nearest neighbour: no interpolated disparities across depth edges, unknown (non-finite) stays so.
  cv::resize(gt, out, size, 0, 0, cv::INTER_NEAREST);
  out *= static_cast<double>(size.width) / static_cast<double>(gt.cols);
  return out;
}

cv::Mat resize_mask(const cv::Mat& mask, cv::Size size) {
  if (mask.empty() || mask.size() == size) return mask;
  cv::Mat out;
  cv::resize(mask, out, size, 0, 0, cv::INTER_NEAREST);
  return out;
}

cv::Mat render_error_image(const cv::Mat& disparity, const cv::Mat& gt, const cv::Mat& mask, double threshold) {
  CV_Assert(disparity.type() == CV_32FC1 && gt.type() == CV_32FC1 && disparity.size() == gt.size());
  CV_Assert(mask.empty() || (mask.type() == CV_8UC1 && mask.size() == gt.size()));
  const cv::Vec3b kCorrect(0, 0, 0), kWrong(0, 0, 255), kMissing(0, 255, 255), kNotEvaluated(128, 128, 128);
  cv::Mat out(gt.size(), CV_8UC3);
  for (int y = 0; y < gt.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt.ptr<float>(y);
    const unsigned char* m = mask.empty() ? nullptr : mask.ptr<unsigned char>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < gt.cols; ++x) {
      if ((m && m[x] != 255) || !std::isfinite(g[x]))
        o[x] = kNotEvaluated;
      else if (!Disparity::is_valid(d[x]))
        o[x] = kMissing;
      else
        o[x] = std::abs(static_cast<double>(d[x]) - static_cast<double>(g[x])) > threshold ? kWrong : kCorrect;
    }
  }
  return out;
}

void DisparityEval::Params::declare(ParamBinder<Params>& b) {
  b.field("ground_truth", &Params::ground_truth,
          "ground-truth disparity of the left view: PGM/PNG holding disparity * scale, or PFM; "
          "empty = take it from the ground_truth input")
      .path();
  b.field("scale", &Params::scale, "ground-truth value / scale = disparity in px (1 for PFM)").range(1e-6, 1e6);
  b.field("masks", &Params::masks, "evaluation masks, 255 = evaluated (e.g. nonocc.png, all.png, disc.png)").path();
  b.field("mask_names", &Params::mask_names, "metric name prefix per mask; empty = the masks' file stems");
  b.field("resize_ground_truth", &Params::resize_ground_truth,
          "score a map of another size than the ground truth (a resized pair): GT and masks resampled "
          "(nearest) to the map's size, GT times map width / GT width");
  b.field("images", &Params::images,
          "PNGs written per frame: the colour-mapped ground truth, the error image, both, or none")
      .choices({"none", "ground_truth", "error", "both"});
  b.field("directory", &Params::directory, "folder of the images, relative to the run's --output folder")
      .output_path();
  b.field("ground_truth_filename", &Params::ground_truth_filename,
          "file name stem of the ground-truth image; {index} or {index:06} is the frame index")
      .check(common::stem_pattern_check());
  b.field("error_filename", &Params::error_filename,
          "file name stem of the error image; {index} or {index:06} is the frame index")
      .check(common::stem_pattern_check());
  b.field("colormap", &Params::colormap, "colour map of the ground-truth image (as io.disparity_writer's)")
      .choices(common::disparity_colormap_names());
  b.field("max_disparity", &Params::max_disparity,
          "top of the ground-truth image's colour scale; 0 = the scored map's searched range (as io.disparity_writer)")
      .unit("px").range(0, 1e5);
  b.field("error_threshold", &Params::error_threshold, "error image: a pixel off by more than this is red")
      .unit("px").range(1e-6, 1e5);
  b.field("error_mask", &Params::error_mask,
          "error image: name of the mask (mask_names or file stem) outside which pixels are grey; empty = none");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.mask_names.empty() && p.mask_names.size() != p.masks.size())
      issues.push_back({"mask_names", "has " + std::to_string(p.mask_names.size()) + " name(s) for " +
                                          std::to_string(p.masks.size()) + " mask(s); give one per mask or none"});
    if (is_pfm(p.ground_truth) && p.scale != 1.0)
      issues.push_back({"scale", "must be 1 for a PFM ground truth (it holds disparities in px), got " +
                                     format_value(p.scale)});
    if (!p.error_mask.empty()) {
      std::vector<std::string> names = p.mask_names;
      if (names.empty())
        for (const auto& m : p.masks) names.push_back(std::filesystem::path(m).stem().string());
      if (std::find(names.begin(), names.end(), p.error_mask) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        issues.push_back({"error_mask", "names no mask: '" + p.error_mask + "' (masks: " +
                                            (list.empty() ? std::string("none") : list) + ")"});
      }
    }
  });
}

cv::Mat DisparityEval::load_ground_truth(const std::string& file, double scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    VP_THROW("ground truth '" << file << "' does not exist or is not a file");
  // "No value" by format: a PFM's non-finite values (the codec reads them as Disparity::kInvalid;
  // a 0 there is a disparity, a point at infinity); an integer image's 0, Middlebury's rule for its
  // PNG/PGM ground truth (disparity * scale, 0 = unknown).
  if (is_pfm(file)) return common::read_pfm(file);
  cv::Mat gt;
  const cv::Mat raw = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (raw.empty()) VP_THROW("ground truth '" << file << "' is not an image OpenCV can read (PGM, PNG or PFM expected)");
  if (raw.channels() != 1)
    VP_THROW("ground truth '" << file << "' has " << raw.channels() << " channels; a disparity image has one");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U)
    VP_THROW("ground truth '" << file << "' has depth " << cv::depthToString(raw.depth())
                              << "; an integer disparity image is 8 or 16 bit (use PFM for floats)");
  raw.convertTo(gt, CV_32F, 1.0 / scale);
  gt.setTo(Disparity::kInvalid, raw == 0);
  return gt;
}

cv::Mat DisparityEval::load_mask(const std::string& file, cv::Size expected_size, const std::string& gt_file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) VP_THROW("mask '" << file << "' does not exist or is not a file");
  cv::Mat mask = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (mask.empty()) VP_THROW("mask '" << file << "' is not an image OpenCV can read");
  if (!expected_size.empty() && mask.size() != expected_size)
    VP_THROW("mask '" << file << "' is " << mask.cols << "x" << mask.rows << " but the ground truth '" << gt_file
                      << "' is " << expected_size.width << "x" << expected_size.height);
  int evaluated = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const unsigned char* m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] != 0 && m[x] != 128 && m[x] != 255)
        VP_THROW("mask '" << file << "' has value " << static_cast<int>(m[x]) << " at (" << x << ", " << y
                          << "); expected 0, 128 or 255 (255 = evaluated). A palette PNG read as indices, or a "
                          << "resampled mask, looks like this");
      evaluated += m[x] == 255;
    }
  }
  if (evaluated == 0) VP_THROW("mask '" << file << "' has no pixel of value 255: it would evaluate nothing");
  return mask;
}

DisparityEval::DisparityEval(const Params& params) : params_(params), names_{""} {
  // The metric names come from the parameters alone, so that a run that scored no frame (stopped
  // before its first, or before open) still reports every figure, without a value.
  for (size_t i = 0; i < params_.masks.size(); ++i) {
    const std::string name =
        params_.mask_names.empty() ? std::filesystem::path(params_.masks[i]).stem().string() : params_.mask_names[i];
    if (!params_.error_mask.empty() && name == params_.error_mask) error_mask_index_ = static_cast<int>(i + 1);
    names_.push_back(name + "_");
  }
  totals_.assign(names_.size(), DisparityCounts{});
}

void DisparityEval::open(const OpenContext&) {
  file_gt_ = params_.ground_truth.empty() ? cv::Mat() : load_ground_truth(params_.ground_truth, params_.scale);
  masks_ = {cv::Mat()};
  for (const std::string& mask : params_.masks)
    masks_.push_back(load_mask(mask, file_gt_.size(), params_.ground_truth));
  if (params_.images != "none") {
    std::error_code ec;
    std::filesystem::create_directories(params_.directory, ec);
    if (ec) VP_THROW("cannot create folder '" << params_.directory << "': " << ec.message());
  }
  file_truth_ = Truth{};
  totals_.assign(names_.size(), DisparityCounts{});
  frames_ = 0;
  images_written_ = 0;
}

DisparityEval::Truth DisparityEval::truth_at(const cv::Mat& gt, cv::Size size, std::uint64_t frame,
                                             const std::string& gt_name) const {
  if (gt.size() != size && !params_.resize_ground_truth)
    VP_THROW("frame " << frame << ": the disparity map is " << size.width << "x" << size.height << " but the ground truth "
                      << gt_name << " is " << gt.cols << "x" << gt.rows
                      << "; set resize_ground_truth: true to score a map of a resized pair");
  Truth t;
  t.gt = gt.size() == size ? gt : resize_ground_truth(gt, size);
  for (size_t i = 0; i < masks_.size(); ++i) {
    if (!masks_[i].empty() && masks_[i].size() != gt.size())
      VP_THROW("frame " << frame << ": mask '" << params_.masks[i - 1] << "' is " << masks_[i].cols << "x"
                        << masks_[i].rows << " but the ground truth " << gt_name << " is " << gt.cols << "x"
                        << gt.rows);
    t.masks.push_back(resize_mask(masks_[i], size));
  }
  return t;
}

void DisparityEval::write_images(const Disparity& disparity, const Truth& truth, std::uint64_t frame) {
  auto write_png = [&](const std::string& pattern, const cv::Mat& bgr) {
    const std::filesystem::path file =
        std::filesystem::path(params_.directory) / (common::expand_stem(pattern, frame) + ".png");
    try {
      common::write_png_atomically(file, bgr);
    } catch (const Error& e) {
      VP_THROW("frame " << frame << ": " << e.what());
    }
    ++images_written_;
  };
  if (params_.images == "ground_truth" || params_.images == "both") {
    // The ground truth as a map of the scored map's range, so the writer's range rule applies;
    // unknown pixels are not finite, so black.
    Disparity as_map = disparity;
    as_map.values = truth.gt;
    write_png(params_.ground_truth_filename,
              common::colorize_disparity(as_map, params_.max_disparity, params_.colormap));
  }
  if (params_.images == "error" || params_.images == "both")
    write_png(params_.error_filename, render_error_image(disparity.values, truth.gt,
                                                         truth.masks[static_cast<size_t>(error_mask_index_)],
                                                         params_.error_threshold));
}

void DisparityEval::process(ProcessContext& ctx) {
  const Disparity& disparity = ctx.require(kDisparity);
  const auto gt_packet = ctx.get(kGroundTruth);
  const std::uint64_t frame = ctx.frame_index();
  if (disparity.values.type() != CV_32FC1) VP_THROW("frame " << frame << ": the disparity map is not CV_32FC1");
  const cv::Size size = disparity.values.size();
  Truth packet_truth;
  const Truth* truth = nullptr;
  if (gt_packet) {
    if (!file_gt_.empty())
      VP_THROW("frame " << frame << ": ground truth from both the file '" << params_.ground_truth
                        << "' and the ground_truth input; use one (ground_truth: \"\" to take the input's)");
    if (gt_packet->values.type() != CV_32FC1 || gt_packet->values.empty())
      VP_THROW("frame " << frame << ": the ground_truth input is not a CV_32FC1 disparity map");
    packet_truth = truth_at(gt_packet->values, size, frame, "input");  // non-finite = unknown
    truth = &packet_truth;
  } else {
    if (file_gt_.empty())
      VP_THROW("frame " << frame << ": no ground truth: set the ground_truth file or connect the ground_truth "
                        << "input (e.g. sim.scene's disparity0)");
    if (file_truth_.gt.size() != size) file_truth_ = truth_at(file_gt_, size, frame, "'" + params_.ground_truth + "'");
    truth = &file_truth_;
  }
  Metrics frame_metrics;
  for (size_t i = 0; i < truth->masks.size(); ++i) {
    const DisparityCounts c = score_disparity(disparity.values, truth->gt, truth->masks[i]);
    c.report(names_[i], frame_metrics.values);
    totals_[i].add(c);
  }
  if (params_.images != "none") write_images(disparity, *truth, frame);
  ++frames_;
  ctx.put(kMetrics, std::move(frame_metrics));
}

Metrics DisparityEval::metrics() const {
  Metrics m;
  for (size_t i = 0; i < totals_.size(); ++i) totals_[i].report(names_[i], m.values);
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["images_written_count"] = static_cast<double>(images_written_);
  return m;
}

}  // namespace visionpipe::eval
