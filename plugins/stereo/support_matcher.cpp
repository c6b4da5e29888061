#include "support_matcher.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>
#include <visionpipe/types.hpp>

namespace visionpipe::stereo::support {

namespace {

// The label with the smallest cost among the valid ones when it is unique (every valid label more
// than 1 away costs more than best * 100 / (100 - ratio)); -1 otherwise.
template <class CostOf, class Valid>
int unique_best(int labels, const CostOf& cost_of, const Valid& valid, int ratio) {
  int best = -1, best_cost = INT_MAX;
  for (int label = 0; label < labels; ++label)
    if (valid(label) && cost_of(label) < best_cost) {
      best = label;
      best_cost = cost_of(label);
    }
  if (best < 0) return -1;
  for (int label = 0; label < labels; ++label)
    if (valid(label) && std::abs(label - best) > 1 &&
        static_cast<std::int64_t>(best_cost) * 100 >= static_cast<std::int64_t>(cost_of(label)) * (100 - ratio))
      return -1;
  return best;
}

}  // namespace

SupportCounts SupportMatcher::match(const cv::Mat& left, const cv::Mat& right, const SupportOptions& o,
                                    std::vector<SupportPoint>& points) {
  VP_CHECK(o.num_disparities >= 1 && o.num_disparities <= 4096,
           "support points: num_disparities must be in [1, 4096], got " << o.num_disparities);
  VP_CHECK(o.grid_step >= 1 && o.match_window >= 3 && o.match_window % 2 == 1 && o.uniqueness_ratio >= 0 &&
               o.uniqueness_ratio < 100 && o.max_lr_difference >= 0 && o.neighbourhood >= 1 &&
               o.neighbour_difference >= 0 && o.min_neighbours >= 0 && o.min_texture >= 0,
           "support points: an option is out of range (see SupportOptions)");
  VP_CHECK(!left.empty() && left.size() == right.size() && left.type() == right.type() &&
               left.depth() == CV_8U && (left.channels() == 1 || left.channels() == 3),
           "support points: the pair must be 8-bit gray or BGR of one size and type");
  const int w = left.cols, h = left.rows, labels = o.num_disparities, half = o.match_window / 2;
  if (left.channels() == 3) {
    cv::cvtColor(left, gray_, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, gray_right_, cv::COLOR_BGR2GRAY);
  } else {
    left.copyTo(gray_);
    right.copyTo(gray_right_);
  }
  census_transform(gray_, o.census_window, census_left_);  // checks the census window
  census_transform(gray_right_, o.census_window, census_right_);
  cv::Mat grey_float;
  gray_.convertTo(grey_float, CV_32F);
  const cv::Size box(o.match_window, o.match_window);
  cv::boxFilter(grey_float, mean_, CV_32F, box, cv::Point(-1, -1), true, cv::BORDER_REPLICATE);
  cv::boxFilter(grey_float.mul(grey_float), mean_of_squares_, CV_32F, box, cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);

  // Candidate rows and columns: the box inside the image.
  std::vector<int> rows, columns;
  for (int y = half; y + half < h; y += o.grid_step) rows.push_back(y);
  for (int x = half; x + half < w; x += o.grid_step) columns.push_back(x);
  const int grid_rows = static_cast<int>(rows.size()), grid_columns = static_cast<int>(columns.size());

  // Per grid cell: the disparity of its point after the texture, uniqueness and left-right tests
  // (NaN where it failed or there is none), and what removed it.
  constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> cell(static_cast<std::size_t>(grid_rows) * grid_columns, kNone);
  std::vector<SupportCounts> row_counts(static_cast<std::size_t>(grid_rows));
  cv::parallel_for_(cv::Range(0, grid_rows), [&](const cv::Range& range) {
    // column[label][x]: census costs summed over the box's rows; boxed[label][x]: and over its columns.
    std::vector<int> column(static_cast<std::size_t>(labels) * w), boxed(static_cast<std::size_t>(labels) * w);
    for (int gy = range.start; gy < range.end; ++gy) {
      const int y = rows[gy];
      SupportCounts& counts = row_counts[gy];
      std::fill(column.begin(), column.end(), 0);
      for (int label = 0; label < labels; ++label) {
        int* sums = &column[static_cast<std::size_t>(label) * w];
        const int d = o.min_disparity + label;
        // Hamming distances of (x, yy) against (x - d, yy) where both lie inside (the others are
        // never read: only boxes inside both images are tried).
        const int first = std::max(0, d), last = std::min(w, w + d);
        for (int yy = y - half; yy <= y + half; ++yy) {
          const std::uint64_t* l = &census_left_[static_cast<std::size_t>(yy) * w];
          const std::uint64_t* r = &census_right_[static_cast<std::size_t>(yy) * w];
          add_census_hamming_row(l, r, d, first, last, sums);
        }
        int* out = &boxed[static_cast<std::size_t>(label) * w];
        int running = 0;
        for (int x = 0; x < std::min(o.match_window - 1, w); ++x) running += sums[x];
        for (int x = half; x + half < w; ++x) {
          running += sums[x + half];
          out[x] = running;
          running -= sums[x - half];
        }
      }
      const auto boxed_at = [&](int label, int x) { return boxed[static_cast<std::size_t>(label) * w + x]; };
      const auto inside = [&](int x) { return x >= half && x + half < w; };
      for (int gx = 0; gx < grid_columns; ++gx) {
        const int x = columns[gx];
        ++counts.candidates;
        const float mean = mean_.at<float>(y, x);
        const double variance = std::max(0.0, double(mean_of_squares_.at<float>(y, x)) - double(mean) * mean);
        if (std::sqrt(variance) < o.min_texture) {
          ++counts.textureless;
          continue;
        }
        const int best = unique_best(
            labels, [&](int label) { return boxed_at(label, x); },
            [&](int label) { return inside(x - o.min_disparity - label); }, o.uniqueness_ratio);
        if (best < 0) {
          ++counts.ambiguous;
          continue;
        }
        // Back from the right pixel it matched: the right box at xr against left boxes at xr + d.
        const int xr = x - o.min_disparity - best;
        const int back = unique_best(
            labels, [&](int label) { return boxed_at(label, xr + o.min_disparity + label); },
            [&](int label) { return inside(xr + o.min_disparity + label); }, o.uniqueness_ratio);
        if (back < 0 || std::abs(back - best) > o.max_lr_difference) {
          ++counts.inconsistent;
          continue;
        }
        cell[static_cast<std::size_t>(gy) * grid_columns + gx] = static_cast<float>(o.min_disparity + best);
      }
    }
  });
  SupportCounts counts;
  for (const SupportCounts& c : row_counts) counts += c;

  // Isolated points: too few neighbours of a similar disparity.
  points.clear();
  for (int gy = 0; gy < grid_rows; ++gy)
    for (int gx = 0; gx < grid_columns; ++gx) {
      const float d = cell[static_cast<std::size_t>(gy) * grid_columns + gx];
      if (std::isnan(d)) continue;
      int neighbours = 0;
      for (int ny = std::max(gy - o.neighbourhood, 0); ny <= std::min(gy + o.neighbourhood, grid_rows - 1); ++ny)
        for (int nx = std::max(gx - o.neighbourhood, 0); nx <= std::min(gx + o.neighbourhood, grid_columns - 1);
             ++nx) {
          const float other = cell[static_cast<std::size_t>(ny) * grid_columns + nx];
          if ((ny != gy || nx != gx) && !std::isnan(other) && std::abs(other - d) <= o.neighbour_difference)
            ++neighbours;
        }
      if (neighbours < o.min_neighbours) {
        ++counts.isolated;
        continue;
      }
      points.push_back({columns[gx], rows[gy], d});
    }
  counts.kept = static_cast<std::int64_t>(points.size());

  if (o.border != BorderPoints::kNone && !points.empty()) {
    std::vector<cv::Point> border = {{0, 0}, {w - 1, 0}, {0, h - 1}, {w - 1, h - 1}};
    if (o.border == BorderPoints::kEdges) {
      for (int x = o.grid_step; x < w - 1; x += o.grid_step) border.insert(border.end(), {{x, 0}, {x, h - 1}});
      for (int y = o.grid_step; y < h - 1; y += o.grid_step) border.insert(border.end(), {{0, y}, {w - 1, y}});
    }
    std::vector<SupportPoint> added;
    for (const cv::Point& b : border) {
      const SupportPoint* nearest = &points.front();
      long best_distance = LONG_MAX;
      for (const SupportPoint& p : points) {
        const long dx = p.x - b.x, dy = p.y - b.y, distance = dx * dx + dy * dy;
        if (distance < best_distance) {
          best_distance = distance;
          nearest = &p;
        }
      }
      added.push_back({b.x, b.y, nearest->disparity});
    }
    points.insert(points.end(), added.begin(), added.end());
  }
  return counts;
}

void triangulated_prior(const std::vector<SupportPoint>& points, cv::Size size, cv::Mat& prior, cv::Mat* spread) {
  prior.create(size, CV_32FC1);
  prior.setTo(Disparity::kInvalid);
  if (spread) {
    spread->create(size, CV_32FC1);
    spread->setTo(0);
  }
  if (points.size() < 3) return;
  // The disparity of each vertex, looked up by its (integer) position.
  cv::Mat vertex(size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  cv::Subdiv2D subdivision(cv::Rect(0, 0, size.width, size.height));
  for (const SupportPoint& p : points) {
    VP_CHECK(p.x >= 0 && p.y >= 0 && p.x < size.width && p.y < size.height,
             "support point (" << p.x << ", " << p.y << ") lies outside the " << size.width << "x" << size.height
                               << " image");
    if (!std::isnan(vertex.at<float>(p.y, p.x))) continue;  // a duplicate position
    vertex.at<float>(p.y, p.x) = p.disparity;
    subdivision.insert(cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y)));
  }
  std::vector<cv::Vec6f> triangles;
  subdivision.getTriangleList(triangles);
  for (const cv::Vec6f& t : triangles) {
    double xs[3], ys[3], ds[3];
    bool real = true;  // the triangulation's outer vertices lie outside the image
    for (int k = 0; k < 3 && real; ++k) {
      const int x = cvRound(t[2 * k]), y = cvRound(t[2 * k + 1]);
      real = x >= 0 && y >= 0 && x < size.width && y < size.height && !std::isnan(vertex.at<float>(y, x));
      if (real) {
        xs[k] = x;
        ys[k] = y;
        ds[k] = vertex.at<float>(y, x);
      }
    }
    if (!real) continue;
    const double det = (xs[1] - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (ys[1] - ys[0]);
    if (std::abs(det) < 1e-9) continue;
    // d = ds[0] + a (x - xs[0]) + b (y - ys[0]).
    const double a = ((ds[1] - ds[0]) * (ys[2] - ys[0]) - (ds[2] - ds[0]) * (ys[1] - ys[0])) / det;
    const double b = ((xs[1] - xs[0]) * (ds[2] - ds[0]) - (xs[2] - xs[0]) * (ds[1] - ds[0])) / det;
    const int x0 = std::max(0, static_cast<int>(std::floor(*std::min_element(xs, xs + 3))));
    const int x1 = std::min(size.width - 1, static_cast<int>(std::ceil(*std::max_element(xs, xs + 3))));
    const int y0 = std::max(0, static_cast<int>(std::floor(*std::min_element(ys, ys + 3))));
    const int y1 = std::min(size.height - 1, static_cast<int>(std::ceil(*std::max_element(ys, ys + 3))));
    constexpr double kEdge = -1e-9;  // pixels on an edge belong to both triangles (one plane value)
    const double low = *std::min_element(ds, ds + 3), high = *std::max_element(ds, ds + 3);
    for (int y = y0; y <= y1; ++y) {
      float* row = prior.ptr<float>(y);
      float* spread_row = spread ? spread->ptr<float>(y) : nullptr;
      for (int x = x0; x <= x1; ++x) {
        const double u = ((x - xs[0]) * (ys[2] - ys[0]) - (xs[2] - xs[0]) * (y - ys[0])) / det;
        const double v = ((xs[1] - xs[0]) * (y - ys[0]) - (x - xs[0]) * (ys[1] - ys[0])) / det;
        if (u < kEdge || v < kEdge || 1.0 - u - v < kEdge) continue;
        const double value = ds[0] + a * (x - xs[0]) + b * (y - ys[0]);
        row[x] = static_cast<float>(value);
        if (spread_row) spread_row[x] = static_cast<float>(std::max(value - low, high - value));
      }
    }
  }
}

void support_map(const std::vector<SupportPoint>& points, cv::Size size, cv::Mat& map) {
  map.create(size, CV_32FC1);
  map.setTo(Disparity::kInvalid);
  for (const SupportPoint& p : points)
    if (p.x >= 0 && p.y >= 0 && p.x < size.width && p.y < size.height) map.at<float>(p.y, p.x) = p.disparity;
}

}  // namespace visionpipe::stereo::support
