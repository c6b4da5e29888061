// eval.disparity — scores disparity maps against ground truth, Middlebury style.
//
// Purpose: bad-pixel percentages at 0.5 / 1 / 2 / 4 px, mean absolute error and density, over all
//          pixels with known ground truth and over each evaluation mask. Conventions (Middlebury
//          v2, and the shared data's README): a pixel is bad when |d - gt| > threshold; a pixel
//          without a disparity (Disparity::kInvalid) counts as bad; unknown ground truth is
//          excluded (PGM/PNG: 0; PFM: non-finite values, common/pfm.hpp). The mean absolute error
//          is over the pixels that have a disparity (density says how many those are). In the
//          scored map only Disparity::kInvalid (any non-finite value, Disparity::is_valid) means
//          "no disparity": 0 is a valid disparity of a float map (a point at infinity, or the near
//          end of a range that starts at 0) and is scored like any other value.
//          Ground truth, one of:
//            - the file `ground_truth`: an integer image (PGM/PNG, 8 or 16 bit, one channel)
//              holding disparity * scale (Middlebury 2001: scale 16 for tsukuba, 8 for venus,
//              sawtooth, map; 2003: 4), or a PFM of float disparities (scale must then be 1).
//              One file serves every frame (a sequence of the same scene);
//            - the optional input `ground_truth`, a disparity packet per frame (e.g. sim.scene's
//              exact disparity0); Disparity::kInvalid there = unknown. Setting both is refused at
//              the first frame that has both; having neither is refused at the first frame.
//          Masks: PNG/PGM, 255 = evaluated (anything else not), read with IMREAD_GRAYSCALE so
//          palette PNGs give their grey values; a mask with values other than 0/128/255 is
//          refused (a palette read as indices would be), and so is an all-zero mask. A mask has
//          the ground truth's size.
//          resize_ground_truth: when the map is smaller or larger than the ground truth (a pair
//          scaled with image.resize), the ground truth is resampled to the map's size with nearest
//          neighbour (no new values at depth edges) and multiplied by map width / GT width (a
//          disparity is a horizontal pixel distance); masks are resampled with nearest neighbour,
//          so they keep exactly their 0/128/255 values. Off, a size mismatch is an error.
//          Images (optional, `images`), per frame, into `directory` (relative to the run's
//          --output folder): <ground_truth_filename>.png, the ground truth (at the map's size)
//          colour-mapped exactly as io.disparity_writer maps the scored map (same colour map, same
//          range: [min_disparity, min_disparity + num_disparities] of the map, or [0,
//          max_disparity] when set; unknown = black), so the two PNGs compare side by side; and
//          <error_filename>.png: black = within error_threshold, red = off by more, yellow = no
//          disparity where the ground truth is known (bad too), grey = not evaluated (unknown
//          ground truth, or outside the mask named by error_mask).
//          Final metrics() pool the pixels of all frames. No value without pixels: when nothing
//          was scored (no frame, e.g. a run stopped before its first; or no pixel with known
//          ground truth) the percentages and the mean error are NaN: null in metrics.json and in
//          the JSON of `compare` and `sweep`, "nan" in compare's table and CSV, "-" and an empty
//          cell in sweep's; never 0 % bad. Every figure is still reported, for each mask too.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.disparity`.
// Metrics (per frame and final): bad_0_5px_pct bad_1px_pct bad_2px_pct bad_4px_pct
//          mean_abs_error_px density_pct evaluated_count over known GT, and the same with the
//          prefix "<mask name>_" per mask, e.g. nonocc_bad_1px_pct. Final only: frames_count,
//          images_written_count.
// Errors:  validate: names count != masks count, PFM with scale != 1, error_mask naming no mask,
//          bad file name patterns. open: GT or mask unreadable / not one channel / size mismatch,
//          bad mask values (all name the file). process: no ground truth, or two; map size differs
//          from the GT without resize_ground_truth; a mask of another size than a ground-truth
//          packet; an image that cannot be written (names the frame, the sizes, the file).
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

// Scores `disparity` against `gt` (float px, non-finite = unknown) within `mask` (CV_8U,
// 255 = evaluated; empty = every pixel). Exposed for tests.
DisparityCounts score_disparity(const cv::Mat& disparity, const cv::Mat& gt, const cv::Mat& mask);

// Ground truth (float px, non-finite = unknown) resampled to `size`: nearest neighbour, values times
// size.width / gt.cols. Exposed for tests.
cv::Mat resize_ground_truth(const cv::Mat& gt, cv::Size size);
// A mask resampled to `size` with nearest neighbour (its values are kept exactly).
cv::Mat resize_mask(const cv::Mat& mask, cv::Size size);

// The error image (8-bit BGR, see the top of this file): `mask` empty = every known pixel counts.
cv::Mat render_error_image(const cv::Mat& disparity, const cv::Mat& gt, const cv::Mat& mask, double threshold);

class DisparityEval final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.disparity";
  static constexpr std::string_view kSummary =
      "bad-pixel %, mean abs error and density against Middlebury-format ground truth; GT and error images";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "disparity of the left view"};
  static constexpr InputPort<Disparity> kGroundTruth{
      "ground_truth", "optional ground-truth disparity of this frame (e.g. sim.scene disparity0), instead of the file",
      false};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "this frame's figures"};

  struct Params {
    std::string ground_truth;
    double scale = 1.0;
    std::vector<std::string> masks;
    std::vector<std::string> mask_names;
    bool resize_ground_truth = false;
    std::string images = "none";
    std::string directory = ".";
    std::string ground_truth_filename = "ground_truth_{index:06}";
    std::string error_filename = "error_{index:06}";
    std::string colormap = "turbo";
    double max_disparity = 0.0;
    double error_threshold = 1.0;
    std::string error_mask;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDisparity).input(kGroundTruth).output(kMetrics)
        .metric("bad_0_5px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 0.5 px or invalid")
        .metric("bad_1px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 1 px or invalid")
        .metric("bad_2px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 2 px or invalid")
        .metric("bad_4px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 4 px or invalid")
        .metric("mean_abs_error_px", "px", MetricGoal::kLower, "mean absolute error of the valid pixels")
        .metric("density_pct", "pct", MetricGoal::kHigher, "evaluated pixels with a valid disparity")
        .metric("evaluated_count", "count", MetricGoal::kNone, "pixels with known ground truth")
        .metric("{mask:text}_bad_0_5px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 0.5 px or invalid, inside one mask")
        .metric("{mask:text}_bad_1px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 1 px or invalid, inside one mask")
        .metric("{mask:text}_bad_2px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 2 px or invalid, inside one mask")
        .metric("{mask:text}_bad_4px_pct", "pct", MetricGoal::kLower, "evaluated pixels off by more than 4 px or invalid, inside one mask")
        .metric("{mask:text}_mean_abs_error_px", "px", MetricGoal::kLower, "mean absolute error of the valid pixels, inside one mask")
        .metric("{mask:text}_density_pct", "pct", MetricGoal::kHigher, "evaluated pixels with a valid disparity, inside one mask")
        .metric("{mask:text}_evaluated_count", "count", MetricGoal::kNone, "pixels with known ground truth, inside one mask")
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("images_written_count", "count", MetricGoal::kNone, "error images written");
  }
  explicit DisparityEval(const Params& params);

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // Ground truth in float px (unknown = Disparity::kInvalid), from an integer image with a scale
  // (0 = unknown) or a PFM (non-finite = unknown).
  static cv::Mat load_ground_truth(const std::string& file, double scale);
  // A checked evaluation mask (see the top of this file); an empty expected_size skips the size check.
  static cv::Mat load_mask(const std::string& file, cv::Size expected_size, const std::string& gt_file);

 private:
  // Ground truth and masks at one size.
  struct Truth {
    cv::Mat gt;                   // float px, non-finite = unknown
    std::vector<cv::Mat> masks;   // empty Mat for the unmasked set first
  };
  Truth truth_at(const cv::Mat& gt, cv::Size size, std::uint64_t frame, const std::string& gt_name) const;
  void write_images(const Disparity& disparity, const Truth& truth, std::uint64_t frame);

  Params params_;
  cv::Mat file_gt_;                     // from the ground_truth file; empty when the input supplies it
  Truth file_truth_;                    // file_gt_ (and masks) at the size last scored
  std::vector<std::string> names_;      // metric prefixes, "" for the unmasked set first
  std::vector<cv::Mat> masks_;          // native size; empty Mat for the unmasked set first
  int error_mask_index_ = 0;            // index into masks_ of the error image's mask (0 = none)
  std::vector<DisparityCounts> totals_;
  std::uint64_t frames_ = 0;
  std::uint64_t images_written_ = 0;
};

}  // namespace visionpipe::eval
