// stereo.gc — global stereo matching by graph cuts: α-expansion (Boykov, Veksler, Zabih 2001) on a
// rectified pair.
//
// Purpose: the accurate, slow matcher. Minimises E = sum_p D_p(d_p) + sum_pq w_pq V(d_p, d_q) over
//          4-connected pixels (see gc_matcher.hpp for the exact terms): D the data term
//          (data_terms.hpp, shared with stereo.sgm): census_weight grey levels per differing bit
//          of census strings (census, census_window: the default, robust to exposure, gain and
//          response differences between the cameras); Birchfield–Tomasi on raw intensities (bt);
//          rank_weight per rank level of difference (rank, rank_window) or zncc_weight per 1/32 of
//          1 - ZNCC (zncc, zncc_window); optionally plus the gradient term (gradient_weight,
//          gradient_truncation, data_terms.hpp, in the term's unit before its weight; off by
//          default: with the Potts defaults its best setting won venus, map and teddy and lost
//          tsukuba and cones, pipelines/measurement/gc-gradient.yaml);
//          truncated at data_truncation.
//          V truncated linear (default: min(|d_p - d_q|, smoothness_truncation 2)) or Potts,
//          w_pq = lambda, times edge_factor where the left image's
//          neighbours differ by less than edge_threshold (smooth inside uniform regions, cheap
//          discontinuities at intensity edges).
//          Scale-free smoothness: lambda is given for a pair smoothness_width (450) pixels wide and
//          grows in proportion to the pair's width (the full image's, also when a ROI is matched),
//          because a region's smoothness cost grows with its perimeter and its data cost with its
//          area: without it the same lambda smooths half as much at twice the resolution (tsukuba
//          upsampled 2x: 3.95 % with lambda 14 as given, 2.85 % scaled, native 2.77 %).
//          edge_threshold -1 reads the threshold from the image instead (edge_scale times the
//          median difference between 4-neighbours, so it follows the image's contrast): it wins
//          tsukuba and sawtooth at native size (2.53, 0.88 %) but follows resampling the wrong way
//          (3.64 % at 2x), so the default is the fixed 8 grey levels.
//          Defaults: census, truncated linear with lambda 7 at 450 px (a jump costs 14, a 1-px
//          step 7), edge_threshold 8, edge_factor 3, max_cycles 2, search: support_points. The
//          truncated-linear smoothness replaced Potts with lambda 14 after the search band: Potts
//          pays a whole jump for each 1-px step of a slanted surface and flattens slants into
//          fronto-parallel pieces, the more so at higher resolution (the width-scaled lambda):
//          on the rendered stand-in for the later Middlebury generations (synthetic-hard-*.yaml)
//          it left 13 % of the textured pixels off by > 1 px; on the six shared pairs (native,
//          the band) truncated linear gives 2.21 / 0.26 / 1.24 / 0.34 / 3.49 / 8.07 % against
//          Potts' 2.11 / 0.48 / 1.06 / 0.18 / 4.10 / 9.45 % (README "The defaults now").
//          Before it, the smoothness round's defaults (census, Potts, lambda 14 at 450 px,
//          edge_threshold 8, edge_factor 3, max_cycles 2: a
//          third cycle moves no pair's figure by more than 0.02 points), chosen on the
//          six shared pairs at native size, plain and with the right view altered (radiometric.yaml),
//          and on tsukuba and map upsampled 2x (README, "Data term"): graph cuts keep the lead on
//          the 2001 pairs and every pair beats ELAS. They replace bt, lambda 10 at any size,
//          edge factor 2 (issue 5's, tuned on tsukuba alone; pipelines/measurement/gc-bt.yaml),
//          which wins tsukuba by 0.4 point, loses the other five pairs, collapses above 90 % when
//          the views' exposure differs and loses ground at twice the resolution. Expansion moves
//          over every disparity in increasing order, each an exact minimum cut (own Boykov–Kolmogorov
//          max-flow on the pixel grid by default; Boost.Graph's boykov_kolmogorov_max_flow with
//          max_flow: boost, same result, slower: tests/bench/gc_bench.cpp), until a cycle lowers
//          nothing or max_cycles cycles ran. Deterministic. Every pixel gets a disparity (occluded
//          pixels are filled by the smoothness term: there is no occlusion term); only pixels whose
//          every candidate lies outside the right image are Disparity::kInvalid, and with
//          disp12_max_diff >= 0 also those failing a left-right check (the other view is matched
//          too, twice the time).
//          Gray and BGR 8-bit images are matched as they are (D is the mean over channels; census,
//          rank and zncc convert to grey).
//          Search band (issue 20, ELAS's prior; default search: support_points): the stage first
//          matches ELAS's support points (stereo.support_points' library and defaults over this
//          range: a 5-px grid, census 5x5 summed over 5x5, textured, unique, left-right consistent,
//          not isolated) and triangulates them; each pixel inside a triangle may take only the
//          disparities within prior_radius (6) + the triangle's spread of its plane, a pixel
//          outside every triangle the whole range. The moves cut only the pixels whose band holds
//          alpha, so the time follows the band's width (gc_searched_labels), not the range: cones
//          450x375 with 64 disparities searches 18.3 labels a pixel. A prior input (and
//          prior_spread) from a stereo.support_points node replaces the stage's own points for
//          the view it is of (the left-right check's other view follows search). The band is a
//          hard constraint (a wrong prior is a wrong disparity), unlike stereo.sgm's penalty.
//          Chosen on the six shared pairs at native size, plain and altered, and tsukuba and map
//          at 2x (README "Search band"): it wins tsukuba (2.77 -> 2.11 %), venus, map and the 2x
//          pairs, loses sawtooth (0.91 -> 1.06), cones (3.97 -> 4.10) and teddy (8.68 -> 9.45),
//          and takes a quarter of the time at 64 disparities; search: full is the former matcher.
//          ROI and view: right work as in stereo.bm (the ROI's crop is matched on its own, so
//          results near the crop border differ from a full-image match).
//          Threads: the run's --threads (cv::setNumThreads): the own max-flow solves strips of
//          rows side by side and merges them, the moves' setup and the data costs run by rows
//          or labels; the cut is unique, so the map is identical at any thread count
//          (gc_matcher.hpp says why this and not moves on independent strips). max_flow: boost
//          runs its cuts on one thread.
//          Memory: 2 bytes per pixel per disparity plus 73 bytes per pixel (max_flow: own;
//          about 430 with boost) and the data term's 12 bytes per pixel and channel (bt), 16 per
//          pixel (census), 2 (rank) or 18 (zncc), kept between frames; with a band 4 more per
//          pixel, and the support points' images.
//          Cancellable: a stopping run (ctx.stop_requested()) ends the frame between two moves;
//          nothing is emitted for it.
// Output:  float pixels, x_right = x_left - d. The working-range parameters are validate-only, as
//          in stereo.bm (matcher_common.hpp).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.gc`.
// Errors:  process: images not 8-bit, left/right sizes or channel counts differ (names the
//          frame), a ROI with view: right, a prior or prior_spread of another size or camera, a
//          prior_spread without a prior.
//
//   - id: match
//     stage: stereo.gc
//     params: {num_disparities: 16, lambda: 10}
//     inputs: {left: rectify.left, right: rectify.right}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "gc_matcher.hpp"
#include "matcher_common.hpp"
#include "support_matcher.hpp"

namespace visionpipe::stereo {

class GraphCutMatcher final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.gc";
  static constexpr std::string_view kSummary =
      "graph-cut stereo (alpha-expansion, census, Birchfield-Tomasi, rank or ZNCC data, image-adaptive Potts), dense float disparity";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size and channels"};
  static constexpr InputPort<Disparity> kPrior{
      "prior",
      "optional disparity prior of the matched view (stereo.support_points): each pixel searches only prior +- "
      "(prior_radius + prior_spread); invalid pixels search the full range. Replaces search: support_points",
      false};
  static constexpr InputPort<Disparity> kPriorSpread = kPriorSpreadPort;
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity of the left (or right) view, float px"};

  struct Params {
    int num_disparities = 16;
    int min_disparity = 0;
    std::string data_term = "census";
    int census_window = 5;
    int census_weight = 3;
    int rank_window = 7;
    int rank_weight = 2;
    int zncc_window = 5;
    int zncc_weight = 1;
    double gradient_weight = 0;
    int gradient_truncation = 16;
    int data_truncation = 20;
    int lambda = 7;
    int smoothness_width = 450;
    int edge_threshold = 8;
    double edge_scale = 1.5;
    int edge_factor = 3;
    std::string smoothness = "truncated_linear";
    int smoothness_truncation = 2;
    int max_cycles = 2;
    std::string search = "support_points";
    int prior_radius = 6;
    std::string max_flow = "own";
    int disp12_max_diff = -1;
    int roi_context = 16;
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).input(kRoiPort).input(kPrior).input(kPriorSpread).output(kDisparity)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("roi_frames_count", "count", MetricGoal::kNone, "frames matched inside a region of interest")
        .metric("cancelled_frames_count", "count", MetricGoal::kNone, "frames whose matching stopped on a stop request")
        .metric("lr_check_invalidated_count", "count", MetricGoal::kNone, "pixels the left-right check invalidated")
        .metric("gc_iterations", "count", MetricGoal::kNone, "expansion cycles of the last frame")
        .metric("gc_moves_count", "count", MetricGoal::kNone, "alpha-expansion moves over all frames")
        .metric("gc_moves_skipped_count", "count", MetricGoal::kNone, "moves skipped because they could not lower the energy")
        .metric("gc_energy_initial", "", MetricGoal::kNone, "energy of the last frame before the first move")
        .metric("gc_energy_final", "", MetricGoal::kNone, "energy of the last frame after the last move")
        .metric("gc_lambda", "grey levels", MetricGoal::kNone, "lambda of the last frame, scaled to the pair's width")
        .metric("gc_edge_threshold", "grey levels", MetricGoal::kNone, "edge threshold of the last frame (edge_threshold, or read from the image)")
        .metric("gc_searched_labels", "count", MetricGoal::kNone, "disparities a pixel could take in the last frame, on average (the band's width with a prior)")
        .metric("gc_memory_bytes", "bytes", MetricGoal::kNone, "memory of the graph-cut matcher's buffers");
  }
  explicit GraphCutMatcher(const Params& params);

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  static gc::GcOptions options_of(const Params& params);

 private:
  // A prior of the view matched, in the coordinates of the images given to match_one (unmirrored).
  struct Prior {
    cv::Mat values, spread;  // spread may be empty
  };
  // One view's map of the pair (left, right) into `values` (float, kInvalid where unmatchable);
  // `prior` (optional) narrows its search, else search: support_points matches one first.
  gc::GcResult match_one(const cv::Mat& left, const cv::Mat& right, bool right_view, ProcessContext& ctx,
                         cv::Mat& values, const Prior* prior);
  // match_one, then the left-right check when disp12_max_diff >= 0 (the result is the first match's;
  // the other view is searched as search says: an input prior is of one view only).
  gc::GcResult match_checked(const cv::Mat& left, const cv::Mat& right, bool right_view, ProcessContext& ctx,
                             cv::Mat& values, const Prior* prior);

  Params params_;
  gc::GcOptions options_;
  gc::GcMatcher matcher_;
  support::SupportMatcher support_;
  support::SupportOptions support_options_;
  std::vector<support::SupportPoint> points_;
  cv::Mat unused_left_, unused_right_, other_values_;
  cv::Mat own_prior_, own_spread_;            // search: support_points, this stage's own
  cv::Mat mirrored_prior_, mirrored_spread_;  // an input prior flipped for view: right
  MirrorScratch mirror_;
  std::uint64_t frames_ = 0, roi_frames_ = 0, cancelled_frames_ = 0, moves_ = 0, skipped_moves_ = 0,
                checked_out_ = 0;
  int last_cycles_ = 0;
  double last_initial_energy_ = 0, last_final_energy_ = 0, last_edge_threshold_ = 0, last_lambda_ = 0,
         last_searched_labels_ = 0;
};

}  // namespace visionpipe::stereo
