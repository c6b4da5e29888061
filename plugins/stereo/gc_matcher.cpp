#include "gc_matcher.hpp"

#include <visionpipe/error.hpp>
#include <visionpipe/types.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace visionpipe::stereo::gc {

GcMatcher::GcMatcher() = default;
GcMatcher::~GcMatcher() = default;

int GcMatcher::pair_cost(int a, int b) const {
  if (options_.smoothness == Smoothness::kPotts) return a != b;
  return std::min(std::abs(a - b), options_.smoothness_truncation);
}

void GcMatcher::compute_data_costs(const cv::Mat& left, const cv::Mat& right) {
  const int w = width_, h = height_, labels = options_.num_disparities;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  data_.resize(n * static_cast<std::size_t>(labels));
  cost_.prepare(left, right, options_.data_term,
                {options_.census_window, options_.rank_window, options_.zncc_window}, options_.gradient);
  const int truncation = 2 * options_.data_truncation;  // half grey levels
  // Birchfield–Tomasi is in half grey levels already; a differing census bit, a rank level or a
  // 1/32 of (1 - ZNCC) costs the term's weight in grey levels. Each is capped at data_truncation,
  // which is also the cost of a right pixel outside the image.
  const int per_unit = options_.data_term == DataTerm::kCensus ? 2 * options_.census_weight
                       : options_.data_term == DataTerm::kRank ? 2 * options_.rank_weight
                       : options_.data_term == DataTerm::kZncc ? 2 * options_.zncc_weight
                                                               : 1;
  cv::parallel_for_(cv::Range(0, labels), [&](const cv::Range& range) {
  for (int label = range.start; label < range.end; ++label) {
    const int d = options_.min_disparity + label;
    for (int y = 0; y < h; ++y) {
      std::int16_t* out = &data_[static_cast<std::size_t>(label) * n + static_cast<std::size_t>(y) * w];
      cost_.row_costs(y, d, truncation, out, 1);
      for (int x = 0; x < w; ++x) out[x] = static_cast<std::int16_t>(std::min(out[x] * per_unit, truncation));
    }
  }
  });
}

double image_edge_threshold(const cv::Mat& image, double scale) {
  VP_CHECK(!image.empty() && image.depth() == CV_8U, "gc: the edge threshold reads an 8-bit image");
  const int w = image.cols, h = image.rows, channels = image.channels();
  // Histogram of the 4-neighbour differences (largest channel), both directions: its median is a
  // robust measure of the image's local contrast, untouched by the few large steps at edges.
  std::array<std::int64_t, 256> histogram{};
  for (int y = 0; y < h; ++y) {
    const unsigned char* row = image.ptr<unsigned char>(y);
    const unsigned char* below = y + 1 < h ? image.ptr<unsigned char>(y + 1) : nullptr;
    for (int x = 0; x < w; ++x) {
      const unsigned char* here = row + x * channels;
      int right = -1, down = -1;
      for (int c = 0; c < channels; ++c) {
        if (x + 1 < w) right = std::max(right, std::abs(int(here[c]) - int(here[channels + c])));
        if (below) down = std::max(down, std::abs(int(here[c]) - int(below[x * channels + c])));
      }
      if (right >= 0) ++histogram[static_cast<std::size_t>(right)];
      if (down >= 0) ++histogram[static_cast<std::size_t>(down)];
    }
  }
  std::int64_t total = 0;
  for (const std::int64_t count : histogram) total += count;
  if (total == 0) return 1.0;
  // The median, interpolated inside its bin (differences are integers: a plain median would jump
  // by whole grey levels on low-contrast images).
  std::int64_t below_bin = 0;
  double median = 0;
  for (int v = 0; v < 256; ++v) {
    const std::int64_t count = histogram[static_cast<std::size_t>(v)];
    if (2 * (below_bin + count) >= total) {
      median = v - 0.5 + (0.5 * static_cast<double>(total) - static_cast<double>(below_bin)) / std::max<std::int64_t>(count, 1);
      break;
    }
    below_bin += count;
  }
  return std::max(1.0, scale * std::max(median, 0.0));
}

void GcMatcher::compute_weights(const cv::Mat& left) {
  const int w = width_, h = height_, channels = left.channels();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  weight_right_.assign(n, 0);
  weight_down_.assign(n, 0);
  const int base = 2 * options_.lambda, strong = base * options_.edge_factor;
  auto difference = [&](const unsigned char* a, const unsigned char* b) {
    int largest = 0;
    for (int c = 0; c < channels; ++c) largest = std::max(largest, std::abs(int(a[c]) - int(b[c])));
    return largest;
  };
  edge_threshold_ = options_.edge_threshold >= 0 ? options_.edge_threshold
                                                 : image_edge_threshold(left, options_.edge_scale);
  const double threshold = edge_threshold_;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const unsigned char* row = left.ptr<unsigned char>(y);
      const unsigned char* below = y + 1 < h ? left.ptr<unsigned char>(y + 1) : nullptr;
      for (int x = 0; x < w; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        const unsigned char* here = row + x * channels;
        if (x + 1 < w)
          weight_right_[p] = difference(here, here + channels) < threshold ? strong : base;
        if (below) weight_down_[p] = difference(here, below + x * channels) < threshold ? strong : base;
      }
    }
  });
}

std::int64_t GcMatcher::energy_internal(const std::vector<std::int16_t>& labels) const {
  const int w = width_, h = height_;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::int64_t e = 0;
  for (std::size_t p = 0; p < n; ++p) e += data_[static_cast<std::size_t>(labels[p]) * n + p];
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = static_cast<std::size_t>(y) * w + x;
      if (x + 1 < w) e += std::int64_t(weight_right_[p]) * pair_cost(labels[p], labels[p + 1]);
      if (y + 1 < h) e += std::int64_t(weight_down_[p]) * pair_cost(labels[p], labels[p + w]);
    }
  return e;
}

double GcMatcher::energy(const cv::Mat& labels) const {
  VP_CHECK(labels.type() == CV_16SC1 && labels.cols == width_ && labels.rows == height_,
           "gc: labels must be CV_16SC1 of the size last matched");
  std::vector<std::int16_t> flat(labels.begin<std::int16_t>(), labels.end<std::int16_t>());
  for (const std::int16_t l : flat)
    VP_CHECK(l >= 0 && l < options_.num_disparities, "gc: label " << l << " out of range [0, " << options_.num_disparities << ")");
  return static_cast<double>(energy_internal(flat)) / 2.0;
}

std::size_t GcMatcher::memory_bytes() const {
  std::size_t bytes = data_.capacity() * sizeof(std::int16_t) + cost_.memory_bytes() +
                      (weight_right_.capacity() + weight_down_.capacity()) * 4 +
                      row_energy_.capacity() * sizeof(std::int64_t) + row_changed_.capacity() +
                      (labels_.capacity() + current_cost_.capacity() + band_low_.capacity() + band_high_.capacity()) * 2 +
                      sink_side_.capacity() +
                      (problem_.source.capacity() * 6) * sizeof(Capacity);
  if (own_) bytes += own_->memory_bytes();
  if (boost_) bytes += boost_->memory_bytes();
  return bytes;
}

void GcMatcher::compute_band(const cv::Mat* prior, const cv::Mat* spread) {
  band_low_.clear();
  band_high_.clear();
  if (!prior) return;
  const int w = width_, h = height_, last = options_.num_disparities - 1;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  band_low_.resize(n);
  band_high_.resize(n);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* mu = prior->ptr<float>(y);
      const float* reach = spread ? spread->ptr<float>(y) : nullptr;
      for (int x = 0; x < w; ++x) {
        const std::size_t p = static_cast<std::size_t>(y) * w + x;
        if (!Disparity::is_valid(mu[x])) {
          band_low_[p] = 0;
          band_high_[p] = static_cast<std::int16_t>(last);
          continue;
        }
        const double half = options_.prior_radius + (reach && std::isfinite(reach[x]) ? std::max(0.0f, reach[x]) : 0.0f);
        const double centre = static_cast<double>(mu[x]) - options_.min_disparity;
        // Clamped before the conversion, so that any finite prior and spread are safe.
        const int low = static_cast<int>(std::ceil(std::clamp(centre - half, -1.0, last + 1.0)));
        const int high = static_cast<int>(std::floor(std::clamp(centre + half, -1.0, last + 1.0)));
        // A band wholly outside the range keeps the nearest label.
        band_low_[p] = static_cast<std::int16_t>(std::clamp(std::min(low, last), 0, last));
        band_high_[p] = static_cast<std::int16_t>(std::clamp(std::max(high, 0), 0, last));
      }
    }
  });
}

GcResult GcMatcher::match(const cv::Mat& left, const cv::Mat& right, const GcOptions& options,
                          const std::function<bool()>& cancelled, const cv::Mat* prior,
                          const cv::Mat* spread) {
  VP_CHECK(!left.empty() && left.size() == right.size() && left.type() == right.type() &&
               (left.type() == CV_8UC1 || left.type() == CV_8UC3),
           "gc: the pair must be two non-empty 8-bit gray or BGR images of one size and type");
  VP_CHECK(options.num_disparities >= 1 && options.num_disparities <= 32767,
           "gc: num_disparities must be in [1, 32767], got " << options.num_disparities);
  VP_CHECK(options.data_truncation >= 1 && options.data_truncation <= 255 && options.lambda >= 0 &&
               options.edge_factor >= 1 && options.smoothness_truncation >= 1 && options.max_cycles >= 1 &&
               options.edge_threshold >= -1 && options.edge_scale > 0 && options.census_weight >= 1 && options.census_weight <= 255 &&
               options.rank_weight >= 1 && options.rank_weight <= 255 && options.zncc_weight >= 1 &&
               options.zncc_weight <= 255,
           "gc: an option is out of range (see GcOptions)");
  // w_pq * V must stay far from int32 overflow in the cut capacities: 2 * lambda * factor * V * 4.
  VP_CHECK(static_cast<std::int64_t>(options.lambda) * options.edge_factor *
                   (options.smoothness == Smoothness::kPotts ? 1 : options.smoothness_truncation) <=
               (1 << 24),
           "gc: lambda * edge_factor * smoothness_truncation must be <= 2^24");
  VP_CHECK(options.prior_radius >= 0, "gc: prior_radius must be >= 0, got " << options.prior_radius);
  for (const cv::Mat* map : {prior, spread})
    VP_CHECK(!map || (map->type() == CV_32FC1 && map->size() == left.size()),
             "gc: a prior and its spread must be CV_32FC1 of the pair's size");
  VP_CHECK(!spread || prior, "gc: a spread needs a prior");
  options_ = options;
  width_ = left.cols;
  height_ = left.rows;
  const int w = width_, h = height_, labels = options_.num_disparities;
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  compute_data_costs(left, right);
  compute_weights(left);
  compute_band(prior, spread);
  const bool banded = !band_low_.empty();
  // May p take alpha? Every pixel may without a prior.
  const auto may_take = [&](std::size_t p, int alpha) {
    return !banded || (band_low_[p] <= alpha && alpha <= band_high_[p]);
  };

  // Winner-take-all start within each pixel's band (first minimum: deterministic).
  labels_.assign(n, 0);
  if (banded)
    for (std::size_t p = 0; p < n; ++p) labels_[p] = band_low_[p];
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    const std::size_t first = static_cast<std::size_t>(rows.start) * w, end = static_cast<std::size_t>(rows.end) * w;
    for (int label = 1; label < labels; ++label) {
      const std::int16_t* cost = &data_[static_cast<std::size_t>(label) * n];
      for (std::size_t p = first; p < end; ++p)
        if (cost[p] < data_[static_cast<std::size_t>(labels_[p]) * n + p] && may_take(p, label))
          labels_[p] = static_cast<std::int16_t>(label);
    }
  });
  // D_p(f_p), kept beside the labels: the moves read it for every pixel, and reading it from the
  // volume jumps between label planes (a cache miss per pixel).
  current_cost_.resize(n);
  for (std::size_t p = 0; p < n; ++p) current_cost_[p] = data_[static_cast<std::size_t>(labels_[p]) * n + p];
  // How many pixels may take each label: a label none may take is never moved to.
  std::vector<std::int64_t> takers(static_cast<std::size_t>(labels), static_cast<std::int64_t>(n));
  if (banded) {
    std::vector<std::int64_t> starts(static_cast<std::size_t>(labels) + 1, 0);
    for (std::size_t p = 0; p < n; ++p) {
      ++starts[static_cast<std::size_t>(band_low_[p])];
      --starts[static_cast<std::size_t>(band_high_[p]) + 1];
    }
    std::int64_t running = 0;
    for (int label = 0; label < labels; ++label)
      takers[static_cast<std::size_t>(label)] = running += starts[static_cast<std::size_t>(label)];
  }

  MaxFlowSolver* solver = nullptr;
  if (options_.solver == Solver::kOwn) {
    if (!own_) own_ = make_grid_solver();
    solver = own_.get();
  } else {
    if (!boost_) boost_ = make_boost_solver();
    solver = boost_.get();
  }
  problem_.resize(w, h);
  if (banded) {  // held pixels' capacities are 0 throughout; each move restores what it set
    for (std::vector<Capacity>* c : {&problem_.source, &problem_.sink, &problem_.right_forward, &problem_.right_backward,
                                     &problem_.down_forward, &problem_.down_backward})
      std::fill(c->begin(), c->end(), 0);
    problem_.rows_in_use.assign(static_cast<std::size_t>(h), 1);
  } else {
    problem_.rows_in_use.clear();  // every row
  }
  row_energy_.resize(static_cast<std::size_t>(h));
  row_changed_.resize(static_cast<std::size_t>(h));

  GcResult result;
  result.edge_threshold = edge_threshold_;
  std::int64_t searched = 0;
  for (const std::int64_t count : takers) searched += count;
  result.searched_labels = static_cast<double>(searched) / static_cast<double>(n);
  std::int64_t energy = energy_internal(labels_);
  result.initial_energy = static_cast<double>(energy) / 2.0;
  // A move that changed nothing changes nothing again while the labelling stays the same: it is
  // skipped (exact; saves most of the last, converging cycle).
  no_change_at_.assign(static_cast<std::size_t>(labels), -1);
  int last_change = -1, move_index = 0;
  for (int cycle = 0; cycle < options_.max_cycles && !result.cancelled; ++cycle) {
    bool lowered = false;
    for (int alpha = 0; alpha < labels; ++alpha) {
      if (cancelled && cancelled()) {
        result.cancelled = true;
        break;
      }
      if (no_change_at_[alpha] > last_change || takers[static_cast<std::size_t>(alpha)] == 0) {
        ++result.moves_skipped;
        continue;
      }
      // The move's binary energy: x_p = 0 keeps f_p, x_p = 1 takes alpha. A pair term with
      // E(0,0) = A, E(0,1) = B, E(1,0) = C, E(1,1) = 0 becomes A on "p keeps", then the edges
      // p -> q = B - A and q -> p = C; a negative B - A moves to the unary terms (Kolmogorov &
      // Zabih 2004, in the symmetric form of Boykov & Kolmogorov's maxflow library). B + C >= A
      // because V is a metric, so both edges end >= 0. The symmetric form matters: two neighbours
      // with one label get w each way and no unary terms, instead of a source -> p -> q -> sink
      // path of capacity w that the max-flow would have to saturate (about 10 % less time on
      // tsukuba than the asymmetric form, same labels).
      // Rows side by side: a row gathers the unary share of its own edges (right, down) and of
      // the edge from the row above, which it recomputes instead of waiting for it.
      const std::int16_t* alpha_cost = &data_[static_cast<std::size_t>(alpha) * n];
      // V inlined: one copy of the loop per kind of smoothness.
      const auto build_move = [&](auto smoothness_cost) {
        cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
          for (int y = rows.start; y < rows.end; ++y) {
            std::int64_t unary_floor = 0;
            int from_left = 0;  // the left neighbour's edge's share of this pixel's "keeps"
            for (int x = 0; x < w; ++x) {
              const std::size_t p = static_cast<std::size_t>(y) * w + x;
              const int fp = labels_[p];
              int keep = current_cost_[p] + from_left;
              from_left = 0;
              // p's edge to q: A on p's keep, B - A and C the capacities, a negative B - A moved
              // onto both pixels' keeps; returns q's share.
              auto edge = [&](std::size_t q, int weight, Capacity& forward, Capacity& backward) {
                const int fq = labels_[q];
                const int a = weight * smoothness_cost(fp, fq);
                const int b_minus_a = weight * smoothness_cost(fp, alpha) - a;
                const int c = weight * smoothness_cost(alpha, fq);
                keep += a + std::min(b_minus_a, 0);
                forward = std::max(b_minus_a, 0);
                backward = c + std::min(b_minus_a, 0);
                return -std::min(b_minus_a, 0);
              };
              if (x + 1 < w)
                from_left = edge(p + 1, weight_right_[p], problem_.right_forward[p], problem_.right_backward[p]);
              if (y + 1 < h) edge(p + w, weight_down_[p], problem_.down_forward[p], problem_.down_backward[p]);
              if (y > 0) {  // the edge from the pixel above, o: its negative B - A lands on p's keep
                const std::size_t o = p - w;
                const int weight = weight_down_[o], fo = labels_[o];
                keep -= std::min(weight * smoothness_cost(fo, alpha) - weight * smoothness_cost(fo, fp), 0);
              }
              const int take = alpha_cost[p];
              problem_.source[p] = std::max(take - keep, 0);  // paid when p takes alpha
              problem_.sink[p] = std::max(keep - take, 0);    // paid when p keeps its label
              unary_floor += std::min(take, keep);
            }
            row_energy_[static_cast<std::size_t>(y)] = unary_floor;
          }
        });
      };
      // With a prior, only the pixels that may take alpha are in the cut: a held pixel keeps
      // x_p = 0, its capacities stay 0 (the solver never reaches it), and its edge to a free
      // neighbour q is a unary term of q (V(f_p, f_q) if q keeps, V(f_p, alpha) if it takes). Each
      // free pixel gathers the shares of its four edges itself, and a held one costs a look at
      // its band; the energy after the move is E(before) - sum_free sink_p + the cut, since the
      // all-keep labelling (the one before) costs sum_free keep_p + the held constants. Rows side
      // by side; row_energy_ holds each row's sum of sink_p. Returns the sum.
      const auto build_banded_move = [&](auto smoothness_cost) {
        cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
          for (int y = rows.start; y < rows.end; ++y) {
            std::int64_t sinks = 0;
            std::uint8_t in_use = 0;
            for (int x = 0; x < w; ++x) {
              const std::size_t p = static_cast<std::size_t>(y) * w + x;
              if (!may_take(p, alpha)) continue;
              in_use = 1;
              const int fp = labels_[p];
              int keep = current_cost_[p], take = alpha_cost[p];
              // p's own edges (to the right and below): capacities when both ends are free.
              auto own_edge = [&](std::size_t q, int weight, Capacity& forward, Capacity& backward) {
                const int fq = labels_[q];
                const int a = weight * smoothness_cost(fp, fq);
                if (may_take(q, alpha)) {
                  const int b_minus_a = weight * smoothness_cost(fp, alpha) - a;
                  keep += a + std::min(b_minus_a, 0);
                  forward = std::max(b_minus_a, 0);
                  backward = weight * smoothness_cost(alpha, fq) + std::min(b_minus_a, 0);
                } else {
                  keep += a;
                  take += weight * smoothness_cost(alpha, fq);
                }
              };
              // The edges from the left and above, o -> p: a free o leaves p the negative part
              // of its B - A, a held o is a unary term of p.
              auto incoming_edge = [&](std::size_t o, int weight) {
                const int fo = labels_[o];
                if (may_take(o, alpha)) {
                  keep -= std::min(weight * smoothness_cost(fo, alpha) - weight * smoothness_cost(fo, fp), 0);
                } else {
                  keep += weight * smoothness_cost(fo, fp);
                  take += weight * smoothness_cost(fo, alpha);
                }
              };
              if (x + 1 < w) own_edge(p + 1, weight_right_[p], problem_.right_forward[p], problem_.right_backward[p]);
              if (y + 1 < h) own_edge(p + w, weight_down_[p], problem_.down_forward[p], problem_.down_backward[p]);
              if (x > 0) incoming_edge(p - 1, weight_right_[p - 1]);
              if (y > 0) incoming_edge(p - w, weight_down_[p - w]);
              problem_.source[p] = std::max(take - keep, 0);
              problem_.sink[p] = std::max(keep - take, 0);
              sinks += problem_.sink[p];
            }
            row_energy_[static_cast<std::size_t>(y)] = sinks;
            problem_.rows_in_use[static_cast<std::size_t>(y)] = in_use;  // the solver skips the others
          }
        });
        std::int64_t sinks = 0;
        for (int y = 0; y < h; ++y) sinks += row_energy_[static_cast<std::size_t>(y)];
        return sinks;
      };
      std::int64_t after = 0;
      if (banded) {
        std::int64_t sinks = 0;
        if (options_.smoothness == Smoothness::kPotts)
          sinks = build_banded_move([](int a, int b) { return static_cast<int>(a != b); });
        else
          sinks = build_banded_move([truncation = options_.smoothness_truncation](int a, int b) {
            return std::min(std::abs(a - b), truncation);
          });
        after = energy - sinks + solver->solve(problem_, sink_side_);
      } else {
        if (options_.smoothness == Smoothness::kPotts)
          build_move([](int a, int b) { return static_cast<int>(a != b); });
        else
          build_move([truncation = options_.smoothness_truncation](int a, int b) {
            return std::min(std::abs(a - b), truncation);
          });
        // E(after) = sum_p min(keep_p, take_p) + the minimum cut: exact, no recount of the energy.
        after = solver->solve(problem_, sink_side_);
        for (int y = 0; y < h; ++y) after += row_energy_[static_cast<std::size_t>(y)];
      }
      // The pixels that may take alpha take their side of the cut; with a band, their capacities
      // go back to 0 (held pixels' stay 0 throughout).
      cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
          std::uint8_t row_changed = 0;
          for (std::size_t p = static_cast<std::size_t>(y) * w, end = p + w; p < end; ++p) {
            if (!may_take(p, alpha)) continue;
            if (sink_side_[p] && labels_[p] != alpha) {
              labels_[p] = static_cast<std::int16_t>(alpha);
              current_cost_[p] = alpha_cost[p];
              row_changed = 1;
            }
            if (banded) {
              problem_.source[p] = problem_.sink[p] = 0;
              problem_.right_forward[p] = problem_.right_backward[p] = 0;
              problem_.down_forward[p] = problem_.down_backward[p] = 0;
            }
          }
          row_changed_[static_cast<std::size_t>(y)] = row_changed;
        }
      });
      const bool changed = std::find(row_changed_.begin(), row_changed_.end(), 1) != row_changed_.end();
      if (changed)
        last_change = move_index;
      else
        no_change_at_[alpha] = move_index;
      ++move_index;
      if (after < energy) {
        lowered = true;
        ++result.moves_changing;
      }
      energy = after;
      ++result.moves;
      result.energy_per_move.push_back(static_cast<double>(energy) / 2.0);
    }
    ++result.cycles;
    if (!result.cancelled) result.energy_per_cycle.push_back(static_cast<double>(energy) / 2.0);
    if (!lowered) break;
  }
  result.labels = cv::Mat(h, w, CV_16SC1);
  std::copy(labels_.begin(), labels_.end(), result.labels.begin<std::int16_t>());
  return result;
}

}  // namespace visionpipe::stereo::gc
