#include "disparity_eval.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "../stereo/pfm.hpp"

namespace visionpipe::eval {
namespace {

constexpr double kThresholds[4] = {0.5, 1.0, 2.0, 4.0};
constexpr const char* kThresholdNames[4] = {"bad_0_5px_pct", "bad_1px_pct", "bad_2px_pct", "bad_4px_pct"};

bool is_pfm(const std::string& file) {
  std::string ext = std::filesystem::path(file).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".pfm";
}

double percent(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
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
  out[prefix + "mean_abs_error_px"] = valid == 0 ? 0.0 : abs_error_sum / static_cast<double>(valid);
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

void DisparityEval::Params::declare(ParamBinder<Params>& b) {
  b.field("ground_truth", &Params::ground_truth,
          "ground-truth disparity of the left view: PGM/PNG holding disparity * scale, or PFM")
      .path().required();
  b.field("scale", &Params::scale, "ground-truth value / scale = disparity in px (1 for PFM)").range(1e-6, 1e6);
  b.field("masks", &Params::masks, "evaluation masks, 255 = evaluated (e.g. nonocc.png, all.png, disc.png)").path();
  b.field("mask_names", &Params::mask_names, "metric name prefix per mask; empty = the masks' file stems");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.mask_names.empty() && p.mask_names.size() != p.masks.size())
      issues.push_back({"mask_names", "has " + std::to_string(p.mask_names.size()) + " name(s) for " +
                                          std::to_string(p.masks.size()) + " mask(s); give one per mask or none"});
    if (is_pfm(p.ground_truth) && p.scale != 1.0)
      issues.push_back({"scale", "must be 1 for a PFM ground truth (it holds disparities in px), got " +
                                     format_value(p.scale)});
  });
}

cv::Mat DisparityEval::load_ground_truth(const std::string& file, double scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    VP_THROW("ground truth '" << file << "' does not exist or is not a file");
  cv::Mat gt;
  if (is_pfm(file)) {
    gt = stereo::pfm::read(file);
    for (int y = 0; y < gt.rows; ++y) {
      float* g = gt.ptr<float>(y);
      for (int x = 0; x < gt.cols; ++x)
        if (!std::isfinite(g[x]) || g[x] == 0.f) g[x] = std::numeric_limits<float>::quiet_NaN();
    }
    return gt;
  }
  const cv::Mat raw = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (raw.empty()) VP_THROW("ground truth '" << file << "' is not an image OpenCV can read (PGM, PNG or PFM expected)");
  if (raw.channels() != 1)
    VP_THROW("ground truth '" << file << "' has " << raw.channels() << " channels; a disparity image has one");
  if (raw.depth() != CV_8U && raw.depth() != CV_16U)
    VP_THROW("ground truth '" << file << "' has depth " << cv::depthToString(raw.depth())
                              << "; an integer disparity image is 8 or 16 bit (use PFM for floats)");
  raw.convertTo(gt, CV_32F, 1.0 / scale);
  // 0 = unknown: mark before scaling could blur it (0 / scale is still 0, but keep it explicit).
  gt.setTo(std::numeric_limits<float>::quiet_NaN(), raw == 0);
  return gt;
}

cv::Mat DisparityEval::load_mask(const std::string& file, cv::Size expected_size, const std::string& gt_file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) VP_THROW("mask '" << file << "' does not exist or is not a file");
  cv::Mat mask = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (mask.empty()) VP_THROW("mask '" << file << "' is not an image OpenCV can read");
  if (mask.size() != expected_size)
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

void DisparityEval::open(const OpenContext&) {
  gt_ = load_ground_truth(params_.ground_truth, params_.scale);
  names_ = {""};
  masks_ = {cv::Mat()};
  for (size_t i = 0; i < params_.masks.size(); ++i) {
    masks_.push_back(load_mask(params_.masks[i], gt_.size(), params_.ground_truth));
    names_.push_back((params_.mask_names.empty() ? std::filesystem::path(params_.masks[i]).stem().string()
                                                 : params_.mask_names[i]) + "_");
  }
  totals_.assign(names_.size(), DisparityCounts{});
  frames_ = 0;
}

void DisparityEval::process(ProcessContext& ctx) {
  const Disparity& disparity = ctx.require(kDisparity);
  if (disparity.values.type() != CV_32FC1)
    VP_THROW("frame " << ctx.frame_index() << ": the disparity map is not CV_32FC1");
  if (disparity.values.size() != gt_.size())
    VP_THROW("frame " << ctx.frame_index() << ": the disparity map is " << disparity.values.cols << "x"
                      << disparity.values.rows << " but the ground truth '" << params_.ground_truth << "' is "
                      << gt_.cols << "x" << gt_.rows);
  Metrics frame_metrics;
  for (size_t i = 0; i < masks_.size(); ++i) {
    const DisparityCounts c = score_disparity(disparity.values, gt_, masks_[i]);
    c.report(names_[i], frame_metrics.values);
    totals_[i].add(c);
  }
  ++frames_;
  ctx.put(kMetrics, std::move(frame_metrics));
}

Metrics DisparityEval::metrics() const {
  Metrics m;
  for (size_t i = 0; i < totals_.size(); ++i) totals_[i].report(names_[i], m.values);
  m.values["frames_count"] = static_cast<double>(frames_);
  return m;
}

}  // namespace visionpipe::eval
