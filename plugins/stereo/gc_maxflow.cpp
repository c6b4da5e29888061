#include "gc_maxflow.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <utility>

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>
#include <boost/range/iterator_range.hpp>

#include <opencv2/core.hpp>

namespace visionpipe::stereo::gc {

void GridCutProblem::resize(int w, int h) {
  width = w;
  height = h;
  const std::size_t n = nodes();
  for (auto* v : {&source, &sink, &right_forward, &right_backward, &down_forward, &down_backward}) v->resize(n);
}

namespace {

// --- Boost.Graph -----------------------------------------------------------------------------------

class BoostGridMaxFlow final : public MaxFlowSolver {
 public:
  std::int64_t solve(const GridCutProblem& problem, std::vector<std::uint8_t>& sink_side) override {
    if (problem.width != width_ || problem.height != height_) build(problem.width, problem.height);
    const std::size_t n = problem.nodes();
    // Copy this move's capacities onto the edges (the graph itself is reused).
    for (std::size_t e = 0; e < edge_kind_.size(); ++e) {
      const std::size_t p = edge_pixel_[e];
      Capacity c = 0;
      switch (edge_kind_[e]) {
        case kZero: break;
        case kSource: c = problem.source[p]; break;
        case kSink: c = problem.sink[p]; break;
        case kRightForward: c = problem.right_forward[p]; break;
        case kRightBackward: c = problem.right_backward[p]; break;
        case kDownForward: c = problem.down_forward[p]; break;
        case kDownBackward: c = problem.down_backward[p]; break;
      }
      capacity_[e] = c;
      residual_[e] = c;
    }
    const auto edge_index = boost::get(boost::edge_index, graph_);
    const auto vertex_index = boost::get(boost::vertex_index, graph_);
    const std::int64_t flow = boost::boykov_kolmogorov_max_flow(
        graph_, boost::make_iterator_property_map(capacity_.begin(), edge_index),
        boost::make_iterator_property_map(residual_.begin(), edge_index),
        boost::make_iterator_property_map(reverse_.begin(), edge_index),
        boost::make_iterator_property_map(predecessor_.begin(), vertex_index),
        boost::make_iterator_property_map(color_.begin(), vertex_index),
        boost::make_iterator_property_map(distance_.begin(), vertex_index), vertex_index, n, n + 1);
    sink_side.resize(n);
    // White = the sink's search tree, which at termination is everything that reaches the sink
    // (gray = free nodes, left on the source side).
    for (std::size_t p = 0; p < n; ++p) sink_side[p] = color_[p] == boost::white_color;
    return flow;
  }

  std::size_t memory_bytes() const override {
    const std::size_t e = edge_kind_.size(), v = color_.size();
    return e * (sizeof(std::size_t) /*CSR target*/ + 2 * sizeof(std::int64_t) + sizeof(Edge) + 1 +
                sizeof(std::uint32_t)) +
           v * (sizeof(std::size_t) /*CSR row start*/ + sizeof(Edge) + sizeof(boost::default_color_type) +
                sizeof(long));
  }

 private:
  using Graph = boost::compressed_sparse_row_graph<boost::directedS>;
  using Edge = boost::graph_traits<Graph>::edge_descriptor;
  enum Kind : std::uint8_t { kZero, kSource, kSink, kRightForward, kRightBackward, kDownForward, kDownBackward };

  void build(int w, int h) {
    width_ = w;
    height_ = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    const std::size_t s = n, t = n + 1;
    struct Arc {
      std::size_t from, to;
      Kind kind;
      std::size_t pixel;
    };
    std::vector<Arc> arcs;
    arcs.reserve(8 * n);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        // Targets in increasing order, so that a vertex's arcs are sorted by target.
        if (y > 0) arcs.push_back({p, p - w, kDownBackward, p - w});
        if (x > 0) arcs.push_back({p, p - 1, kRightBackward, p - 1});
        if (x + 1 < w) arcs.push_back({p, p + 1, kRightForward, p});
        if (y + 1 < h) arcs.push_back({p, p + w, kDownForward, p});
        arcs.push_back({p, s, kZero, p});
        arcs.push_back({p, t, kSink, p});
      }
    for (std::size_t p = 0; p < n; ++p) arcs.push_back({s, p, kSource, p});
    for (std::size_t p = 0; p < n; ++p) arcs.push_back({t, p, kZero, p});
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    pairs.reserve(arcs.size());
    for (const Arc& a : arcs) pairs.emplace_back(a.from, a.to);
    // GCC 12 reports a false -Warray-bounds inside Boost's CSR constructor (row-start vector).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
    graph_ = Graph(boost::edges_are_sorted, pairs.begin(), pairs.end(), n + 2);
#pragma GCC diagnostic pop
    const std::size_t m = arcs.size();
    edge_kind_.resize(m);
    edge_pixel_.resize(m);
    capacity_.assign(m, 0);
    residual_.assign(m, 0);
    reverse_.resize(m);
    std::vector<Edge> by_index(m);
    for (const Edge& e : boost::make_iterator_range(boost::edges(graph_))) by_index[e.idx] = e;  // CSR edge index
    // With edges_are_sorted the CSR graph keeps the input order: edge index i is arcs[i].
    std::vector<std::size_t> row_start(n + 3, 0);
    for (const Arc& a : arcs) ++row_start[a.from + 1];
    for (std::size_t v = 0; v + 1 < row_start.size(); ++v) row_start[v + 1] += row_start[v];
    for (std::size_t i = 0; i < m; ++i) {
      if (boost::target(by_index[i], graph_) != arcs[i].to)
        throw std::logic_error("gc: Boost CSR graph did not keep the sorted edge order");
      edge_kind_[i] = arcs[i].kind;
      edge_pixel_[i] = static_cast<std::uint32_t>(arcs[i].pixel);
      // The reverse arc: among the arcs leaving `to`, the one going to `from` (sorted by target).
      const auto first = arcs.begin() + static_cast<std::ptrdiff_t>(row_start[arcs[i].to]);
      const auto last = arcs.begin() + static_cast<std::ptrdiff_t>(row_start[arcs[i].to + 1]);
      const auto it = std::lower_bound(first, last, arcs[i].from,
                                       [](const Arc& a, std::size_t target) { return a.to < target; });
      reverse_[i] = by_index[static_cast<std::size_t>(it - arcs.begin())];
    }
    predecessor_.resize(n + 2);
    color_.resize(n + 2);
    distance_.resize(n + 2);
  }

  int width_ = -1, height_ = -1;
  Graph graph_;
  std::vector<Kind> edge_kind_;
  std::vector<std::uint32_t> edge_pixel_;
  std::vector<std::int64_t> capacity_, residual_;
  std::vector<Edge> reverse_;
  std::vector<Edge> predecessor_;
  std::vector<boost::default_color_type> color_;
  std::vector<long> distance_;
};

// --- own Boykov–Kolmogorov on the implicit grid ---------------------------------------------------------

// Direction k of a node's neighbour: 0 right, 1 left, 2 down, 3 up; k ^ 1 is the opposite one.
//
// In parallel: the grid is cut into horizontal strips (strip_count: from the height only), each
// strip's graph without the edges to the next strip is solved on its own (a region), then
// neighbouring regions are merged pairwise up a binary tree: the edges between them are put back,
// the nodes along the seam that belong to a search tree become active again, and the search goes
// on from both regions' residual graphs and trees (Liu & Sun, "Parallel graph-cuts by adaptive
// bottom-up merging", CVPR 2010, on a fixed tree of strips). A pair is merged as soon as both
// halves are done, by the thread that finished the second one, while other strips are still
// being solved; what runs at one time touches disjoint rows. The result is the maximum flow of
// the whole graph, and the sink side returned is what reaches the sink in its residual graph,
// which is the same for every maximum flow: the cut does not depend on the strips nor on the
// threads (tested against one strip and against Boost). Measured on tsukuba at 320x240 with 16
// disparities: the merges add about 10 % to the strips' work with 8 strips, 18 % with 16.
class GridMaxFlow final : public MaxFlowSolver {
 public:
  explicit GridMaxFlow(int min_strip_rows) : min_strip_rows_(std::max(min_strip_rows, 1)) {}

  std::int64_t solve(const GridCutProblem& problem, std::vector<std::uint8_t>& sink_side) override {
    if (problem.width != width_ || problem.height != height_) build(problem.width, problem.height);
    const int strips = static_cast<int>(regions_.size());
    for (int s = 0; s < strips; ++s) {
      Region& r = regions_[static_cast<std::size_t>(s)];
      r.first_row = s * height_ / strips;
      r.end_row = (s + 1) * height_ / strips;
      if (s > 0) set_seam(problem, r.first_row, false);
    }
    for (std::atomic<int>& done : halves_done_) done.store(0, std::memory_order_relaxed);
    // Longest strips of the previous cut first, so that no thread starts a long one last. Only
    // the order of independent solves changes with it: every strip's search and every merge
    // starts from the same state whatever the order, so the result does not depend on it.
    std::stable_sort(order_.begin(), order_.end(), [this](int a, int b) {
      return regions_[static_cast<std::size_t>(a)].seconds > regions_[static_cast<std::size_t>(b)].seconds;
    });
    cv::parallel_for_(cv::Range(0, strips), [&](const cv::Range& range) {
      for (int k = range.start; k < range.end; ++k) {
        const int s = order_[static_cast<std::size_t>(k)];
        const auto started = std::chrono::steady_clock::now();
        start(problem, regions_[static_cast<std::size_t>(s)]);
        grow_and_augment(regions_[static_cast<std::size_t>(s)]);
        regions_[static_cast<std::size_t>(s)].seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        // Up the merge tree: whoever finishes the second half of a pair merges it (the state
        // a merge starts from is both halves' final one, whichever thread came first).
        int upper = s;
        for (int span = 1; span < strips; span *= 2) {
          upper -= upper % (2 * span);
          const std::size_t pair = static_cast<std::size_t>(strips - strips / span + upper / (2 * span));
          if (halves_done_[pair].fetch_add(1, std::memory_order_acq_rel) == 0) break;
          merge(problem, regions_[static_cast<std::size_t>(upper)],
                regions_[static_cast<std::size_t>(upper + span)]);
        }
      }
    });
    const std::size_t n = problem.nodes();
    sink_side.resize(n);
    // The sink's tree is everything that reaches the sink; free nodes stay on the source side.
    for (std::size_t p = 0; p < n; ++p) sink_side[p] = parent_[p] != kFree && sink_tree_[p];
    return regions_[0].flow;
  }

  std::size_t memory_bytes() const override {
    std::size_t orphans = 0;
    for (const Region& r : regions_) orphans += r.orphans.capacity();
    return dirs_.size() * (4 * sizeof(Capacity) + sizeof(Capacity) + 4 /*parent, tree, dirs, queue flag*/ +
                           2 * sizeof(int) + sizeof(int) /*queue*/) +
           orphans * sizeof(int) + regions_.capacity() * sizeof(Region) +
           halves_done_.size() * sizeof(std::atomic<int>) + order_.capacity() * sizeof(int);
  }

 private:
  static constexpr std::int8_t kFree = -1, kTerminal = 4, kOrphan = 5;

  // Rows [first_row, end_row) with the search state of their own: the active nodes (a FIFO ring
  // over queue_'s slots of these rows: a node is in it at most once), the orphans, the clock of
  // the distance stamps, the flow found so far.
  struct Region {
    int first_row = 0, end_row = 0;
    std::size_t head = 0, size = 0;
    std::vector<int> orphans;
    int time = 0;
    std::int64_t flow = 0;
    double seconds = 0;  // the strip's own search in the last cut (not its merges)
  };

  // Strips of at least min_strip_rows_ rows, a power of two of them (the merges pair them up
  // evenly), at most 16.
  int strip_count(int h) const {
    int strips = 1;
    while (strips < 16 && 2 * strips * min_strip_rows_ <= h) strips *= 2;
    return strips;
  }

  void build(int w, int h) {
    width_ = w;
    height_ = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    offset_[0] = 1;
    offset_[1] = -1;
    offset_[2] = w;
    offset_[3] = -w;
    dirs_.resize(n);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        dirs_[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(
            (x + 1 < w ? 1 : 0) | (x > 0 ? 2 : 0) | (y + 1 < h ? 4 : 0) | (y > 0 ? 8 : 0));
    residual_.assign(4 * n, 0);
    terminal_.assign(n, 0);
    parent_.assign(n, kFree);
    sink_tree_.assign(n, 0);
    in_queue_.assign(n, 0);
    ts_.assign(n, 0);
    dist_.assign(n, 0);
    queue_.assign(n, 0);
    row_clean_.assign(static_cast<std::size_t>(h), 0);  // set up by the first start
    regions_.assign(static_cast<std::size_t>(strip_count(h)), Region{});
    halves_done_ = std::vector<std::atomic<int>>(regions_.size());
    order_.resize(regions_.size());
    for (std::size_t s = 0; s < order_.size(); ++s) order_[s] = static_cast<int>(s);
  }

  // The vertical edges between rows `row` - 1 and `row`: absent (the strips are solved apart) or
  // present with this problem's capacities (the regions above and below are being merged).
  void set_seam(const GridCutProblem& problem, int row, bool present) {
    const std::size_t above = static_cast<std::size_t>(row - 1) * width_;
    for (int x = 0; x < width_; ++x) {
      const std::size_t p = above + x, q = p + width_;
      if (present) {
        dirs_[p] |= 4;
        dirs_[q] |= 8;
      } else {
        dirs_[p] &= ~4;
        dirs_[q] &= ~8;
      }
      residual_[4 * p + 2] = present ? problem.down_forward[p] : 0;
      residual_[4 * q + 3] = present ? problem.down_backward[p] : 0;
    }
  }

  // A strip's nodes: residual capacities from the problem, every node with a terminal residual
  // a root of its terminal's tree and active. A row the problem does not use (no capacity of its
  // nodes above 0) is skipped when it is clean: reset by an earlier start while unused, and
  // untouched since, since no flow reaches a node without residual capacities.
  void start(const GridCutProblem& problem, Region& r) {
    r.head = r.size = 0;
    r.orphans.clear();
    r.time = 0;
    r.flow = 0;
    const bool hinted = !problem.rows_in_use.empty();
    for (int y = r.first_row; y < r.end_row; ++y) {
      const bool used = !hinted || problem.rows_in_use[static_cast<std::size_t>(y)];
      if (!used && row_clean_[static_cast<std::size_t>(y)]) continue;
      row_clean_[static_cast<std::size_t>(y)] = !used;
      start_row(problem, r, y);
    }
  }

  void start_row(const GridCutProblem& problem, Region& r, int y) {
    const int first = y * width_, end = first + width_;
    for (int p = first; p < end; ++p) {
      Capacity* res = &residual_[4 * static_cast<std::size_t>(p)];
      const std::uint8_t d = dirs_[p];
      res[0] = d & 1 ? problem.right_forward[p] : 0;
      res[1] = d & 2 ? problem.right_backward[p - 1] : 0;
      res[2] = d & 4 ? problem.down_forward[p] : 0;
      res[3] = d & 8 ? problem.down_backward[p - width_] : 0;
      const Capacity s = problem.source[p], t = problem.sink[p];
      r.flow += std::min(s, t);  // s -> p -> t directly
      terminal_[p] = s - t;
      in_queue_[p] = 0;
      ts_[p] = 0;
      dist_[p] = 1;
      if (terminal_[p] != 0) {
        parent_[p] = kTerminal;
        sink_tree_[p] = terminal_[p] < 0;
        push_active(r, p);
      } else {
        parent_[p] = kFree;
        sink_tree_[p] = 0;
      }
    }
  }

  // `upper` takes in `lower` (the rows right below it, both searched to the end): the seam's
  // edges come back, the tree nodes on either side of it are active again, the search goes on.
  void merge(const GridCutProblem& problem, Region& upper, Region& lower) {
    const int seam = lower.first_row;
    set_seam(problem, seam, true);
    upper.end_row = lower.end_row;
    upper.head = upper.size = 0;  // both rings are empty
    upper.time = std::max(upper.time, lower.time);  // older than every stamp to come
    upper.flow += lower.flow;
    const int first = (seam - 1) * width_, end = (seam + 1) * width_;
    for (int p = first; p < end; ++p)
      if (parent_[p] != kFree) push_active(upper, p);
    grow_and_augment(upper);
  }

  // Boykov–Kolmogorov's loop on a region until no active node is left.
  void grow_and_augment(Region& r) {
    int current = -1;
    while (true) {
      int i = current;
      if (i >= 0 && parent_[i] == kFree) i = -1;
      if (i < 0 && (i = pop_active(r)) < 0) break;
      // Grow i's tree by one layer; stop at the first edge into the other tree.
      int from = -1, dir = -1;
      if (!sink_tree_[i]) {
        for (int k = 0; k < 4; ++k) {
          if (residual_[4 * static_cast<std::size_t>(i) + k] <= 0) continue;
          const int j = i + offset_[k];
          if (parent_[j] == kFree) {
            sink_tree_[j] = 0;
            adopt(j, i, k ^ 1);
            push_active(r, j);
          } else if (sink_tree_[j]) {
            from = i;
            dir = k;
            break;
          } else if (ts_[j] <= ts_[i] && dist_[j] > dist_[i]) {
            adopt(j, i, k ^ 1);
          }
        }
      } else {
        for (int k = 0; k < 4; ++k) {
          if (!(dirs_[i] & (1 << k))) continue;
          const int j = i + offset_[k];
          if (residual_[4 * static_cast<std::size_t>(j) + (k ^ 1)] <= 0) continue;
          if (parent_[j] == kFree) {
            sink_tree_[j] = 1;
            adopt(j, i, k ^ 1);
            push_active(r, j);
          } else if (!sink_tree_[j]) {
            from = j;
            dir = k ^ 1;
            break;
          } else if (ts_[j] <= ts_[i] && dist_[j] > dist_[i]) {
            adopt(j, i, k ^ 1);
          }
        }
      }
      ++r.time;
      if (from < 0) {
        current = -1;
        continue;
      }
      current = i;  // i may have more edges into the other tree
      r.flow += augment(r, from, dir);
      adopt_orphans(r);
    }
  }

  // j joins the tree through neighbour i (j's direction to i: dir_to_parent).
  void adopt(int j, int i, int dir_to_parent) {
    parent_[j] = static_cast<std::int8_t>(dir_to_parent);
    ts_[j] = ts_[i];
    dist_[j] = dist_[i] + 1;
  }

  void push_active(Region& r, int p) {
    if (in_queue_[p]) return;
    in_queue_[p] = 1;
    const std::size_t first = static_cast<std::size_t>(r.first_row) * width_;
    const std::size_t capacity = static_cast<std::size_t>(r.end_row - r.first_row) * width_;
    std::size_t slot = r.head + r.size;
    if (slot >= capacity) slot -= capacity;
    queue_[first + slot] = p;
    ++r.size;
  }
  int pop_active(Region& r) {
    const std::size_t first = static_cast<std::size_t>(r.first_row) * width_;
    const std::size_t capacity = static_cast<std::size_t>(r.end_row - r.first_row) * width_;
    while (r.size > 0) {
      const int p = queue_[first + r.head];
      if (++r.head == capacity) r.head = 0;
      --r.size;
      in_queue_[p] = 0;
      if (parent_[p] != kFree) return p;
    }
    return -1;
  }

  void make_orphan(Region& r, int p) {
    parent_[p] = kOrphan;
    r.orphans.push_back(p);
  }

  // Pushes the bottleneck along source -> ... -> from -> (from + offset[dir]) -> ... -> sink.
  Capacity augment(Region& r, int from, int dir) {
    const int to = from + offset_[dir];
    Capacity bottleneck = residual_[4 * static_cast<std::size_t>(from) + dir];
    int u = from;
    while (parent_[u] != kTerminal) {
      const int k = parent_[u], v = u + offset_[k];
      bottleneck = std::min(bottleneck, residual_[4 * static_cast<std::size_t>(v) + (k ^ 1)]);
      u = v;
    }
    bottleneck = std::min(bottleneck, terminal_[u]);
    u = to;
    while (parent_[u] != kTerminal) {
      const int k = parent_[u];
      bottleneck = std::min(bottleneck, residual_[4 * static_cast<std::size_t>(u) + k]);
      u += offset_[k];
    }
    bottleneck = std::min(bottleneck, -terminal_[u]);

    residual_[4 * static_cast<std::size_t>(from) + dir] -= bottleneck;
    residual_[4 * static_cast<std::size_t>(to) + (dir ^ 1)] += bottleneck;
    u = from;
    while (parent_[u] != kTerminal) {
      const int k = parent_[u], v = u + offset_[k];
      Capacity& forward = residual_[4 * static_cast<std::size_t>(v) + (k ^ 1)];
      forward -= bottleneck;
      residual_[4 * static_cast<std::size_t>(u) + k] += bottleneck;
      if (forward == 0) make_orphan(r, u);
      u = v;
    }
    terminal_[u] -= bottleneck;
    if (terminal_[u] == 0) make_orphan(r, u);
    u = to;
    while (parent_[u] != kTerminal) {
      const int k = parent_[u], v = u + offset_[k];
      Capacity& forward = residual_[4 * static_cast<std::size_t>(u) + k];
      forward -= bottleneck;
      residual_[4 * static_cast<std::size_t>(v) + (k ^ 1)] += bottleneck;
      if (forward == 0) make_orphan(r, u);
      u = v;
    }
    terminal_[u] += bottleneck;
    if (terminal_[u] == 0) make_orphan(r, u);
    return bottleneck;
  }

  // Residual capacity of the tree edge between a node and a neighbour in its tree, in the
  // direction the tree uses (parent -> child for the source tree, child -> parent for the sink's).
  Capacity tree_residual(int child, int k, bool sink) const {
    const int parent = child + offset_[k];
    return sink ? residual_[4 * static_cast<std::size_t>(child) + k]
                : residual_[4 * static_cast<std::size_t>(parent) + (k ^ 1)];
  }

  void adopt_orphans(Region& r) {
    constexpr int kInfinite = std::numeric_limits<int>::max();
    const int time = r.time;
    for (std::size_t o = 0; o < r.orphans.size(); ++o) {
      const int u = r.orphans[o];
      const bool sink = sink_tree_[u];
      int best_k = -1, best_d = kInfinite;
      for (int k = 0; k < 4; ++k) {
        if (!(dirs_[u] & (1 << k))) continue;
        const int v = u + offset_[k];
        if (parent_[v] == kFree || sink_tree_[v] != sink || tree_residual(u, k, sink) <= 0) continue;
        // Does v still reach its terminal? Walk up, using the distances stamped in this round.
        int d = 0, w = v;
        while (true) {
          if (ts_[w] == time) {
            d += dist_[w];
            break;
          }
          const int pw = parent_[w];
          ++d;
          if (pw == kTerminal) {
            ts_[w] = time;
            dist_[w] = 1;
            break;
          }
          if (pw == kOrphan) {
            d = kInfinite;
            break;
          }
          w += offset_[pw];
        }
        if (d == kInfinite) continue;
        if (d < best_d) {
          best_d = d;
          best_k = k;
        }
        for (w = v; ts_[w] != time; w += offset_[parent_[w]]) {
          ts_[w] = time;
          dist_[w] = d--;
        }
      }
      if (best_k >= 0) {
        parent_[u] = static_cast<std::int8_t>(best_k);
        ts_[u] = time;
        dist_[u] = best_d + 1;
        continue;
      }
      // No parent: u becomes free; its tree neighbours that could feed it become active, and its
      // children become orphans.
      for (int k = 0; k < 4; ++k) {
        if (!(dirs_[u] & (1 << k))) continue;
        const int v = u + offset_[k];
        if (parent_[v] == kFree || sink_tree_[v] != sink) continue;
        if (tree_residual(u, k, sink) > 0) push_active(r, v);
        const int pv = parent_[v];
        if (pv != kTerminal && pv != kOrphan && v + offset_[pv] == u) make_orphan(r, v);
      }
      parent_[u] = kFree;
    }
    r.orphans.clear();
  }

  int min_strip_rows_;
  int width_ = -1, height_ = -1;
  int offset_[4] = {0, 0, 0, 0};
  std::vector<std::uint8_t> dirs_;        // bit k set: neighbour k exists (and is not across a seam)
  std::vector<Capacity> residual_;        // 4 per node: residual of p -> neighbour k
  std::vector<Capacity> terminal_;        // > 0: residual source -> p; < 0: residual p -> sink
  std::vector<std::int8_t> parent_;       // direction to the parent, kTerminal, kFree or kOrphan
  std::vector<std::uint8_t> sink_tree_;   // 1: in the sink's tree
  std::vector<std::uint8_t> in_queue_;
  std::vector<int> ts_, dist_;            // when the distance to the terminal was last checked
  std::vector<int> queue_;                // the regions' rings, each over its own rows' slots
  std::vector<std::uint8_t> row_clean_;   // per row: no capacity, no flow, no tree (skippable)
  std::vector<Region> regions_;           // one per strip; after merging, regions_[0] is the grid
  std::vector<std::atomic<int>> halves_done_;  // per merge (a heap: level by level), halves ready
  std::vector<int> order_;                     // the strips, longest search of the last cut first
};

}  // namespace

std::unique_ptr<MaxFlowSolver> make_boost_solver() { return std::make_unique<BoostGridMaxFlow>(); }
std::unique_ptr<MaxFlowSolver> make_grid_solver(int min_strip_rows) {
  return std::make_unique<GridMaxFlow>(min_strip_rows);
}

}  // namespace visionpipe::stereo::gc
