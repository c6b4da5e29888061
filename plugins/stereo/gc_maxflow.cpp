#include "gc_maxflow.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/property_map/property_map.hpp>
#include <boost/range/iterator_range.hpp>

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
class GridMaxFlow final : public MaxFlowSolver {
 public:
  std::int64_t solve(const GridCutProblem& problem, std::vector<std::uint8_t>& sink_side) override {
    if (problem.width != width_ || problem.height != height_) build(problem.width, problem.height);
    const int n = static_cast<int>(problem.nodes());
    std::int64_t flow = 0;
    time_ = 0;
    queue_head_ = queue_size_ = 0;
    orphans_.clear();
    for (int p = 0; p < n; ++p) {
      Capacity* r = &residual_[4 * static_cast<std::size_t>(p)];
      const std::uint8_t d = dirs_[p];
      r[0] = d & 1 ? problem.right_forward[p] : 0;
      r[1] = d & 2 ? problem.right_backward[p - 1] : 0;
      r[2] = d & 4 ? problem.down_forward[p] : 0;
      r[3] = d & 8 ? problem.down_backward[p - width_] : 0;
      const Capacity s = problem.source[p], t = problem.sink[p];
      flow += std::min(s, t);  // s -> p -> t directly
      terminal_[p] = s - t;
      in_queue_[p] = 0;
      ts_[p] = 0;
      dist_[p] = 1;
      if (terminal_[p] != 0) {
        parent_[p] = kTerminal;
        sink_tree_[p] = terminal_[p] < 0;
        push_active(p);
      } else {
        parent_[p] = kFree;
        sink_tree_[p] = 0;
      }
    }
    int current = -1;
    while (true) {
      int i = current;
      if (i >= 0 && parent_[i] == kFree) i = -1;
      if (i < 0 && (i = pop_active()) < 0) break;
      // Grow i's tree by one layer; stop at the first edge into the other tree.
      int from = -1, dir = -1;
      if (!sink_tree_[i]) {
        for (int k = 0; k < 4; ++k) {
          if (residual_[4 * static_cast<std::size_t>(i) + k] <= 0) continue;
          const int j = i + offset_[k];
          if (parent_[j] == kFree) {
            sink_tree_[j] = 0;
            adopt(j, i, k ^ 1);
            push_active(j);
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
            push_active(j);
          } else if (!sink_tree_[j]) {
            from = j;
            dir = k ^ 1;
            break;
          } else if (ts_[j] <= ts_[i] && dist_[j] > dist_[i]) {
            adopt(j, i, k ^ 1);
          }
        }
      }
      ++time_;
      if (from < 0) {
        current = -1;
        continue;
      }
      current = i;  // i may have more edges into the other tree
      flow += augment(from, dir);
      adopt_orphans();
    }
    sink_side.resize(static_cast<std::size_t>(n));
    // The sink's tree is everything that reaches the sink; free nodes stay on the source side.
    for (int p = 0; p < n; ++p) sink_side[p] = parent_[p] != kFree && sink_tree_[p];
    return flow;
  }

  std::size_t memory_bytes() const override {
    return dirs_.size() * (4 * sizeof(Capacity) + sizeof(Capacity) + 4 /*parent, tree, dirs, queue flag*/ +
                           2 * sizeof(int) + sizeof(int) /*queue*/) +
           orphans_.capacity() * sizeof(int);
  }

 private:
  static constexpr std::int8_t kFree = -1, kTerminal = 4, kOrphan = 5;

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
  }

  // j joins the tree through neighbour i (j's direction to i: dir_to_parent).
  void adopt(int j, int i, int dir_to_parent) {
    parent_[j] = static_cast<std::int8_t>(dir_to_parent);
    ts_[j] = ts_[i];
    dist_[j] = dist_[i] + 1;
  }

  // The active nodes: a FIFO ring; a node is in it at most once.
  void push_active(int p) {
    if (in_queue_[p]) return;
    in_queue_[p] = 1;
    std::size_t slot = queue_head_ + queue_size_;
    if (slot >= queue_.size()) slot -= queue_.size();
    queue_[slot] = p;
    ++queue_size_;
  }
  int pop_active() {
    while (queue_size_ > 0) {
      const int p = queue_[queue_head_];
      if (++queue_head_ == queue_.size()) queue_head_ = 0;
      --queue_size_;
      in_queue_[p] = 0;
      if (parent_[p] != kFree) return p;
    }
    return -1;
  }

  void make_orphan(int p) {
    parent_[p] = kOrphan;
    orphans_.push_back(p);
  }

  // Pushes the bottleneck along source -> ... -> from -> (from + offset[dir]) -> ... -> sink.
  Capacity augment(int from, int dir) {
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
      if (forward == 0) make_orphan(u);
      u = v;
    }
    terminal_[u] -= bottleneck;
    if (terminal_[u] == 0) make_orphan(u);
    u = to;
    while (parent_[u] != kTerminal) {
      const int k = parent_[u], v = u + offset_[k];
      Capacity& forward = residual_[4 * static_cast<std::size_t>(u) + k];
      forward -= bottleneck;
      residual_[4 * static_cast<std::size_t>(v) + (k ^ 1)] += bottleneck;
      if (forward == 0) make_orphan(u);
      u = v;
    }
    terminal_[u] += bottleneck;
    if (terminal_[u] == 0) make_orphan(u);
    return bottleneck;
  }

  // Residual capacity of the tree edge between a node and a neighbour in its tree, in the
  // direction the tree uses (parent -> child for the source tree, child -> parent for the sink's).
  Capacity tree_residual(int child, int k, bool sink) const {
    const int parent = child + offset_[k];
    return sink ? residual_[4 * static_cast<std::size_t>(child) + k]
                : residual_[4 * static_cast<std::size_t>(parent) + (k ^ 1)];
  }

  void adopt_orphans() {
    constexpr int kInfinite = std::numeric_limits<int>::max();
    for (std::size_t o = 0; o < orphans_.size(); ++o) {
      const int u = orphans_[o];
      const bool sink = sink_tree_[u];
      int best_k = -1, best_d = kInfinite;
      for (int k = 0; k < 4; ++k) {
        if (!(dirs_[u] & (1 << k))) continue;
        const int v = u + offset_[k];
        if (parent_[v] == kFree || sink_tree_[v] != sink || tree_residual(u, k, sink) <= 0) continue;
        // Does v still reach its terminal? Walk up, using the distances stamped in this round.
        int d = 0, w = v;
        while (true) {
          if (ts_[w] == time_) {
            d += dist_[w];
            break;
          }
          const int pw = parent_[w];
          ++d;
          if (pw == kTerminal) {
            ts_[w] = time_;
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
        for (w = v; ts_[w] != time_; w += offset_[parent_[w]]) {
          ts_[w] = time_;
          dist_[w] = d--;
        }
      }
      if (best_k >= 0) {
        parent_[u] = static_cast<std::int8_t>(best_k);
        ts_[u] = time_;
        dist_[u] = best_d + 1;
        continue;
      }
      // No parent: u becomes free; its tree neighbours that could feed it become active, and its
      // children become orphans.
      for (int k = 0; k < 4; ++k) {
        if (!(dirs_[u] & (1 << k))) continue;
        const int v = u + offset_[k];
        if (parent_[v] == kFree || sink_tree_[v] != sink) continue;
        if (tree_residual(u, k, sink) > 0) push_active(v);
        const int pv = parent_[v];
        if (pv != kTerminal && pv != kOrphan && v + offset_[pv] == u) make_orphan(v);
      }
      parent_[u] = kFree;
    }
    orphans_.clear();
  }

  int width_ = -1, height_ = -1;
  int offset_[4] = {0, 0, 0, 0};
  std::vector<std::uint8_t> dirs_;        // bit k set: neighbour k exists
  std::vector<Capacity> residual_;        // 4 per node: residual of p -> neighbour k
  std::vector<Capacity> terminal_;        // > 0: residual source -> p; < 0: residual p -> sink
  std::vector<std::int8_t> parent_;       // direction to the parent, kTerminal, kFree or kOrphan
  std::vector<std::uint8_t> sink_tree_;   // 1: in the sink's tree
  std::vector<std::uint8_t> in_queue_;
  std::vector<int> ts_, dist_;            // when the distance to the terminal was last checked
  std::vector<int> queue_;
  std::size_t queue_head_ = 0, queue_size_ = 0;
  std::vector<int> orphans_;
  int time_ = 0;
};

}  // namespace

std::unique_ptr<MaxFlowSolver> make_boost_solver() { return std::make_unique<BoostGridMaxFlow>(); }
std::unique_ptr<MaxFlowSolver> make_grid_solver() { return std::make_unique<GridMaxFlow>(); }

}  // namespace visionpipe::stereo::gc
