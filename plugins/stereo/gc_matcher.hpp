// The stereo energy stereo.gc minimises, and the α-expansion (Boykov, Veksler, Zabih, PAMI 2001)
// that minimises it. A library of its own so that tests and the benchmark call it directly.
//
// Energy of a labelling f (f_p = disparity of left pixel p minus min_disparity):
//   E(f) = sum_p D_p(f_p) + sum_{p,q 4-neighbours} w_pq * V(f_p, f_q)
//   D_p(d)  the data term (data_terms.hpp) of left pixel (x, y) against right pixel (x - d, y):
//           Birchfield–Tomasi (bt; grey levels, mean over colour channels), or census_weight grey
//           levels per differing bit of the census_window x census_window census strings
//           (census), rank_weight per rank level (rank), zncc_weight per 1/32 of 1 - ZNCC (zncc);
//           plus, with gradient_weight > 0, the gradient term of data_terms.hpp in the term's unit
//           (before the term's weight); each truncated at data_truncation; a right pixel outside
//           the image costs data_truncation.
//   V(a, b) Potts: [a != b]; truncated linear: min(|a - b|, smoothness_truncation).
//   w_pq    lambda * (|I_p - I_q| < T ? edge_factor : 1), I the left image (largest channel
//           difference): smoothing is stronger inside uniform regions than across edges. T is
//           edge_threshold, or with edge_threshold -1 image_edge_threshold(I, edge_scale).
// Costs are kept as integers in half grey levels (Birchfield–Tomasi's interpolation halves); the
// energies reported are in grey levels.
//
// Optimisation: start from the winner-take-all labelling of D, then cycles of expansion moves,
// α = 0, 1, ..., L - 1 in that order (deterministic); each move is an exact minimum cut, so the
// energy never increases. Stops after a cycle that lowered nothing, after max_cycles cycles, or
// when `cancelled` returns true (checked before every move; the labelling is then the best so far).
// A move is skipped when the labelling has not changed since the same α's previous move changed
// nothing (it would change nothing again), which makes the converging last cycle cheap.
// The energy after a move is the move's constant (sum_p min(keep_p, take_p)) plus the cut's value,
// exact, so no O(n) recount follows a move (the test checks it against energy()).
//
// Threads (cv::parallel_for_, so cv::setNumThreads and the run's --threads cap them): the data
// cost volume by labels; the weights, the start, each move's cut problem and the labels' update by
// rows; the own max-flow by strips of rows merged pairwise (gc_maxflow.hpp). Why not expansion
// moves on independent strips (each strip's sub-move an exact cut with the rest held fixed, even
// strips then odd ones): that is a different, weaker move whose labels depend on the strips,
// while a parallel exact max-flow gives the same cut as the serial one, since the cut returned
// (what reaches the sink) is the same for every maximum flow. So labels and energies are identical
// at any thread count and to the single-threaded solver's: the shared pairs' figures are unchanged
// (gc.hpp). Integer sums throughout, no order-dependent rounding.
//
// Band (optional prior, see match()): each pixel may take only the labels of its band; a move
// builds and cuts only the pixels that may take alpha (the others hold their labels, their edges
// become unary terms of their free neighbours), so a move costs in proportion to them. The
// start is the winner-take-all inside each band. Labels and energies are exact and the same at
// any thread count as without a band; a band holding every label gives the unbanded result (tested).
//
// Memory: 2 bytes per pixel per label (the data cost volume, int16) plus 73 bytes per pixel
// independent of the labels: labels 2, its data cost 2, weights 8, the cut problem 24, the cut 1, the own
// max-flow's arrays 36 (its strips share them; each strip keeps only its orphan list), plus 9
// bytes per row; the data term's prepared images: 12 bytes per pixel and channel (bt), 16 per
// pixel (census), 2 (rank) or 18 (zncc; 2 more for BGR input, the grey conversion). Boost's solver instead of the own one: about 430 bytes per
// pixel (its CSR graph with 8 arcs per pixel, residuals, reverse-edge map; one thread). All of it is
// reused between moves and between frames of one size; with a band 4 bytes more per pixel
// (measured: gc_memory_bytes, the benchmark's
// memory_bytes).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "data_terms.hpp"
#include "gc_maxflow.hpp"

namespace visionpipe::stereo::gc {

enum class Smoothness { kPotts, kTruncatedLinear };
enum class Solver { kOwn, kBoost };

// The defaults are stereo.gc's (tuned once on tsukuba, see gc.hpp).
struct GcOptions {
  int min_disparity = 0;
  int num_disparities = 16;
  DataTerm data_term = DataTerm::kCensus;
  int census_window = 5;      // odd, 3..7 (census only)
  int census_weight = 3;      // grey levels per differing census bit, 1..255 (census only)
  int rank_window = 7;        // odd, 3..15 (rank only)
  int rank_weight = 2;        // grey levels per rank level, 1..255 (rank only)
  int zncc_window = 5;        // odd, 3..15 (zncc only)
  int zncc_weight = 1;        // grey levels per 1/32 of (1 - ZNCC), 1..255 (zncc only)
  GradientTerm gradient;      // added to the term before its weight and the truncation; weight 0 = off
  int data_truncation = 20;   // grey levels
  int lambda = 7;             // grey levels per unit of V
  int edge_threshold = 8;     // grey levels; -1: from the image (image_edge_threshold)
  double edge_scale = 1.5;    // edge_threshold -1 only: multiples of the median neighbour difference
  int edge_factor = 3;        // multiplies lambda inside uniform regions
  Smoothness smoothness = Smoothness::kTruncatedLinear;
  int smoothness_truncation = 2;  // labels (truncated linear only)
  int max_cycles = 2;
  Solver solver = Solver::kOwn;
  int prior_radius = 6;           // px: with a prior, labels within this (+ spread) of it are searched
};

struct GcResult {
  cv::Mat labels;                       // CV_16SC1, f_p in [0, num_disparities)
  double initial_energy = 0;            // of the winner-take-all start
  std::vector<double> energy_per_move;  // after every expansion move, in order
  std::vector<double> energy_per_cycle; // after every completed cycle
  int cycles = 0;                       // cycles run (the last may be partial when cancelled)
  int moves = 0;
  int moves_changing = 0;               // moves that lowered the energy
  int moves_skipped = 0;                // moves not run: the labelling had not changed since the
                                        // same alpha's last move, which changed nothing
  bool cancelled = false;
  double edge_threshold = 0;            // the threshold w_pq used (grey levels)
  double searched_labels = 0;           // labels a pixel may take, on average (num_disparities
                                        // without a prior)
  double final_energy() const { return energy_per_move.empty() ? initial_energy : energy_per_move.back(); }
};

// The edge threshold read from the image: `scale` times the median absolute difference between
// 4-neighbours of `image` (largest channel; interpolated inside its grey level), at least 1.
// Scaling the image's contrast scales it alike, and so does resampling it, in first order.
double image_edge_threshold(const cv::Mat& image, double scale);

// Matches a rectified 8-bit pair (gray or BGR, same size and type; checked with VP_CHECK, so a
// bad pair is a visionpipe::Error). Scratch memory is kept between calls.
class GcMatcher {
 public:
  GcMatcher();
  ~GcMatcher();
  GcMatcher(const GcMatcher&) = delete;
  GcMatcher& operator=(const GcMatcher&) = delete;

  // `prior` (optional, CV_32FC1 of the pair's size, VP_CHECK): a pixel with a valid prior value
  // mu may take only the labels of disparities within prior_radius + s of mu (`spread`: optional,
  // CV_32FC1 of that size, s in px, 0 without it), clamped to the range; pixels without a valid
  // prior may take every label. The band is a hard constraint: each move's cut leaves out the
  // pixels whose band does not hold alpha (their edges become unary terms of their neighbours), so
  // the moves cost in proportion to the pixels that may take alpha.
  GcResult match(const cv::Mat& left, const cv::Mat& right, const GcOptions& options,
                 const std::function<bool()>& cancelled = {}, const cv::Mat* prior = nullptr,
                 const cv::Mat* spread = nullptr);

  // E(labels) for the pair last matched (in grey levels): the same energy the moves minimise.
  double energy(const cv::Mat& labels) const;
  // Bytes held between calls for the last size matched.
  std::size_t memory_bytes() const;

 private:
  void compute_data_costs(const cv::Mat& left, const cv::Mat& right);
  void compute_weights(const cv::Mat& left);
  void compute_band(const cv::Mat* prior, const cv::Mat* spread);
  std::int64_t energy_internal(const std::vector<std::int16_t>& labels) const;
  int pair_cost(int a, int b) const;

  GcOptions options_;
  int width_ = 0, height_ = 0;
  double edge_threshold_ = 0;                  // the one compute_weights used
  MatchingCost cost_;
  std::vector<std::int16_t> data_;             // [label][pixel], half grey levels
  std::vector<std::int32_t> weight_right_, weight_down_;  // w_pq, half grey levels
  std::vector<std::int16_t> labels_;
  std::vector<std::int16_t> current_cost_;     // D_p(labels_[p])
  std::vector<std::int16_t> band_low_, band_high_;  // per pixel: the labels it may take (empty: all)
  std::vector<std::int64_t> row_energy_;       // per move and row: sum_p min(keep_p, take_p) (with
                                               // a band: sum_free sink_p)
  std::vector<std::uint8_t> row_changed_;      // per move and row: a pixel took alpha
  GridCutProblem problem_;
  std::vector<std::uint8_t> sink_side_;
  std::vector<int> no_change_at_;              // per label: move index of its last no-change move
  std::unique_ptr<MaxFlowSolver> own_, boost_;
};

}  // namespace visionpipe::stereo::gc
