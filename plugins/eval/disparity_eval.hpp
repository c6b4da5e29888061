// eval.disparity — scores disparity maps against ground truth, Middlebury style.
//
// Purpose: bad-pixel percentages at 0.5 / 1 / 2 / 4 px, mean absolute error and density, over all
//          pixels with known ground truth and over each evaluation mask. Conventions (Middlebury
//          v2, and the shared data's README): a pixel is bad when |d - gt| > threshold; a pixel
//          without a disparity (Disparity::kInvalid) counts as bad; ground truth 0 means unknown
//          and is excluded (for PFM ground truth, non-finite values too). The mean absolute error
//          is over the pixels that have a disparity (density says how many those are).
//          Ground truth: an integer image (PGM/PNG, 8 or 16 bit, one channel) holding
//          disparity * scale (Middlebury 2001: scale 16 for tsukuba, 8 for venus, sawtooth, map;
//          2003: 4), or a PFM of float disparities (scale must then be 1).
//          Masks: PNG/PGM, 255 = evaluated (anything else not), read with IMREAD_GRAYSCALE so
//          palette PNGs give their grey values; a mask with values other than 0/128/255 is
//          refused (a palette read as indices would be), and so is an all-zero mask.
//          One ground truth serves every frame (a sequence of the same scene). Final metrics()
//          pool the pixels of all frames.
// Ports:   in  disparity (disparity)     the map to score (left view)
//          out metrics (metrics)         this frame's figures
// Params:  ground_truth  path         GT disparity (PGM/PNG with `scale`, or PFM)      required
//          scale         double > 0   GT value / scale = disparity in px               default 1
//          masks         path_list    evaluation masks (255 = evaluated)               default []
//          mask_names    string_list  metric prefixes, one per mask; [] = file stems   default []
// Metrics (per frame and final): bad_0_5px_pct bad_1px_pct bad_2px_pct bad_4px_pct
//          mean_abs_error_px density_pct evaluated_count over known GT, and the same with the
//          prefix "<mask name>_" per mask, e.g. nonocc_bad_1px_pct. Final only: frames_count.
// Errors:  open: GT or mask unreadable / not one channel / size mismatch, bad mask values, PFM
//          with scale != 1, names count != masks count (all name the file). process: disparity
//          size differs from GT (names the frame and both sizes).
//
//   - id: score
//     stage: eval.disparity
//     params: {ground_truth: truedisp.row3.col3.pgm, scale: 16, masks: [nonocc.png, all.png, disc.png]}
//     inputs: {disparity: match.disparity}
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

// Counts over one set of pixels; summed over frames for the final figures.
struct DisparityCounts {
  std::uint64_t evaluated = 0;  // pixels in the set with known GT
  std::uint64_t valid = 0;      // of those, pixels with a disparity
  std::uint64_t bad[4] = {0, 0, 0, 0};  // > 0.5, > 1, > 2, > 4 px (invalid included)
  double abs_error_sum = 0;     // over valid pixels
  void add(const DisparityCounts& o);
  // Writes "<prefix>bad_1px_pct" ... into `out`.
  void report(const std::string& prefix, std::map<std::string, double>& out) const;
};

// Scores `disparity` against `gt` (float px, non-finite or 0 = unknown) within `mask` (CV_8U,
// 255 = evaluated; empty = every pixel). Exposed for tests.
DisparityCounts score_disparity(const cv::Mat& disparity, const cv::Mat& gt, const cv::Mat& mask);

class DisparityEval final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.disparity";
  static constexpr std::string_view kSummary =
      "bad-pixel %, mean abs error and density against Middlebury-format ground truth";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "disparity of the left view"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "this frame's figures"};

  struct Params {
    std::string ground_truth;
    double scale = 1.0;
    std::vector<std::string> masks;
    std::vector<std::string> mask_names;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kDisparity).output(kMetrics); }
  explicit DisparityEval(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // Ground truth in float px (unknown = NaN), from an integer image with a scale or a PFM.
  static cv::Mat load_ground_truth(const std::string& file, double scale);
  // A checked evaluation mask (see the top of this file).
  static cv::Mat load_mask(const std::string& file, cv::Size expected_size, const std::string& gt_file);

 private:
  Params params_;
  cv::Mat gt_;                          // float px, NaN = unknown
  std::vector<std::string> names_;      // metric prefixes, "" for the unmasked set first
  std::vector<cv::Mat> masks_;          // empty Mat for the unmasked set first
  std::vector<DisparityCounts> totals_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::eval
