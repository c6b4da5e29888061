// Minimum s-t cuts of the graphs one α-expansion move of stereo.gc builds: one node per pixel of a
// W x H grid, a source and a sink edge per node, and an edge each way between 4-neighbours. The
// topology is the same for every move of a frame, only the capacities change, so a solver builds
// its graph once per image size and reuses it (and its memory) for every move.
//
// Two solvers of the same problem, for the benchmark (tests/bench/gc_bench.cpp) that decides which
// stereo.gc uses:
//   BoostGridMaxFlow  boost::boykov_kolmogorov_max_flow on a compressed_sparse_row_graph built
//                     once per size (capacities copied in per move);
//   GridMaxFlow       an own Boykov–Kolmogorov implementation (search trees grown from both
//                     terminals, orphan adoption, no tree reuse between moves) over the grid's
//                     implicit neighbour structure: no adjacency lists at all; parallel: strips
//                     of rows solved apart, then merged with their search trees kept.
// Both return the minimum cut value and, per node, whether it ends on the sink side. Minimum cuts
// are not unique; both solvers put a node on the sink side exactly when it reaches the sink in the
// final residual graph (the minimum cut with the smallest sink side), so they return the same cut.
// For α-expansion this means a pixel indifferent to the move keeps its label: no churn between
// equal-energy labellings, so a converged cycle changes nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace visionpipe::stereo::gc {

using Capacity = std::int32_t;

// Capacities of one cut problem. Index p = y * width + x. right_* / down_* are the edges from p to
// its right (p + 1) / lower (p + width) neighbour (forward) and back (backward); entries of the
// last column (right_*) / last row (down_*) are ignored. All capacities must be >= 0.
// rows_in_use (optional hint, empty = every row): 0 for a row none of whose nodes has a capacity
// (terminal, to a neighbour or from one) above 0; the own solver skips such rows when it sets up.
struct GridCutProblem {
  int width = 0, height = 0;
  std::vector<Capacity> source, sink;                 // source -> p, p -> sink
  std::vector<Capacity> right_forward, right_backward;
  std::vector<Capacity> down_forward, down_backward;
  std::vector<std::uint8_t> rows_in_use;
  void resize(int w, int h);                          // sets sizes; contents unspecified
  std::size_t nodes() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

class MaxFlowSolver {
 public:
  virtual ~MaxFlowSolver() = default;
  // Minimum cut value; sink_side[p] = 1 when node p reaches the sink in the final residual graph
  // (the side that costs problem.source[p] when cut).
  virtual std::int64_t solve(const GridCutProblem& problem, std::vector<std::uint8_t>& sink_side) = 0;
  // Bytes held between calls (graph and work arrays) for the last size solved.
  virtual std::size_t memory_bytes() const = 0;
};

// The own solver cuts the grid into a power of two of horizontal strips (at most 16) of at least
// min_strip_rows rows, solves them side by side on cv::parallel_for_ and merges them (see
// GridMaxFlow in the .cpp); the cut is the same whatever the strips and the threads.
inline constexpr int kDefaultMinStripRows = 24;
std::unique_ptr<MaxFlowSolver> make_boost_solver();
std::unique_ptr<MaxFlowSolver> make_grid_solver(int min_strip_rows = kDefaultMinStripRows);

}  // namespace visionpipe::stereo::gc
