#include "detector.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/core/utility.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::hogcn {

double intersection_over_union(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double overlap = (a & b).area();
  const double joint = a.area() + b.area() - overlap;
  return joint > 0 ? overlap / joint : 0.0;
}

std::vector<ScoredWindow> non_maximum_suppression(std::vector<ScoredWindow> windows, double overlap,
                                                  size_t max_kept) {
  std::stable_sort(windows.begin(), windows.end(),
                   [](const ScoredWindow& a, const ScoredWindow& b) { return a.score > b.score; });
  std::vector<ScoredWindow> kept;
  for (const ScoredWindow& w : windows) {
    if (kept.size() >= max_kept) break;
    const bool suppressed = std::any_of(kept.begin(), kept.end(), [&](const ScoredWindow& k) {
      return intersection_over_union(k.box, w.box) > overlap;
    });
    if (!suppressed) kept.push_back(w);
  }
  return kept;
}

SlidingWindowDetector::SlidingWindowDetector(const LinearModel& model, const ColorNamesTable* table)
    : model_(model), extractor_(model.options, table) {
  const FeatureOptions& o = model.options;
  VP_CHECK(model.weights.size() == static_cast<size_t>(o.descriptor_length()),
           "the model has " << model.weights.size() << " weights, its features need " << o.descriptor_length());
  const int n = o.cells_per_side(), hog = o.hog_values_per_cell(), cn = o.cn_values_per_cell(), ch = hog + cn;
  cell_weights_.resize(static_cast<size_t>(n) * n * ch);
  for (int cell = 0; cell < n * n; ++cell) {
    for (int k = 0; k < hog; ++k) cell_weights_[static_cast<size_t>(cell) * ch + k] = model.weights[cell * hog + k];
    for (int k = 0; k < cn; ++k)
      cell_weights_[static_cast<size_t>(cell) * ch + hog + k] = model.weights[n * n * hog + cell * cn + k];
  }
}

std::vector<cv::Size> SlidingWindowDetector::level_sizes(const cv::Mat& image, const ScanOptions& options) const {
  const FeatureOptions& o = model_.options;
  VP_CHECK(!image.empty(), "the image is empty");
  VP_CHECK(image.cols >= options.min_object_px && image.rows >= options.min_object_px,
           "a " << image.cols << "x" << image.rows << " image is smaller than the smallest window (min_object_px "
                << options.min_object_px << " px)");
  VP_CHECK(options.scale_step > 1.0 && options.stride_cells >= 1, "scale_step must be > 1 and stride_cells >= 1");
  std::vector<cv::Size> sizes;
  const double base = static_cast<double>(o.window_px) / options.min_object_px;
  for (int level = 0;; ++level) {
    const double f = base / std::pow(options.scale_step, level);
    const cv::Size size(static_cast<int>(std::lround(image.cols * f)), static_cast<int>(std::lround(image.rows * f)));
    if (size.width < o.window_px || size.height < o.window_px) break;
    if (options.max_object_px > 0 && o.window_px / f > options.max_object_px * (1 + 1e-9)) break;
    sizes.push_back(size);
  }
  return sizes;
}

std::vector<ScoredWindow> SlidingWindowDetector::scan(const cv::Mat& image, const ScanOptions& options,
                                                      std::vector<CellGrid>* level_grids) {
  const FeatureOptions& o = model_.options;
  // The pyramid's level sizes first, so that the levels can be computed in parallel.
  const std::vector<cv::Size> sizes = level_sizes(image, options);
  std::vector<std::vector<ScoredWindow>> found(sizes.size());
  std::vector<std::uint64_t> scored(sizes.size(), 0);
  if (level_grids) level_grids->assign(sizes.size(), CellGrid{});
  // One task per level (OpenCV's thread pool, capped by the run's --threads); each has its own
  // scratch, and the results are joined in level order, so the output does not depend on timing.
  cv::parallel_for_(cv::Range(0, static_cast<int>(sizes.size())), [&](const cv::Range& range) {
    FeatureExtractor extractor(o, extractor_.table());
    cv::Mat level;
    CellGrid scratch;
    for (int k = range.start; k < range.end; ++k) {
      CellGrid& grid = level_grids ? (*level_grids)[static_cast<size_t>(k)] : scratch;
      resize_for_features(image, level, sizes[k]);
      extractor.compute_cells(level, grid);
      scored[k] = score_level(grid, k, sizes[k], image.size(), options, found[k]);
    }
  });
  std::vector<ScoredWindow> all;
  for (size_t k = 0; k < sizes.size(); ++k) {
    windows_scored_ += scored[k];
    all.insert(all.end(), found[k].begin(), found[k].end());
  }
  return all;
}

std::uint64_t SlidingWindowDetector::score_level(const CellGrid& grid, int level, cv::Size level_size,
                                                 cv::Size image_size,
                                                 const ScanOptions& options, std::vector<ScoredWindow>& found) const {
  const FeatureOptions& o = model_.options;
  const int n = o.cells_per_side(), ch = o.values_per_cell();
  const auto row_length = static_cast<Eigen::Index>(n) * ch;
  // Actual factors of this level (rounded sizes), per axis.
  const double fx = static_cast<double>(level_size.width) / image_size.width;
  const double fy = static_cast<double>(level_size.height) / image_size.height;
  std::uint64_t scored = 0;
  for (int r = 0; r + n <= grid.rows; r += options.stride_cells) {
    for (int c = 0; c + n <= grid.cols; c += options.stride_cells) {
      double s = model_.bias;
      for (int i = 0; i < n; ++i) {
        const float* w = cell_weights_.data() + i * row_length;
        const float* v = grid.cell(r + i, c);  // the n cells of this row are contiguous
        s += Eigen::Map<const Eigen::VectorXf>(w, row_length).dot(Eigen::Map<const Eigen::VectorXf>(v, row_length));
      }
      ++scored;
      if (s >= options.threshold)
        found.push_back({cv::Rect2d(c * o.cell_px / fx, r * o.cell_px / fy, o.window_px / fx, o.window_px / fy), s,
                         level, r, c});
    }
  }
  return scored;
}

std::vector<ScoredWindow> SlidingWindowDetector::detect(const cv::Mat& image, const ScanOptions& options,
                                                        std::vector<CellGrid>* level_grids) {
  return non_maximum_suppression(scan(image, options, level_grids), options.nms_overlap,
                                 static_cast<size_t>(std::max(0, options.max_detections)));
}

std::vector<std::vector<float>> SlidingWindowDetector::descriptors_of(const cv::Mat& image, const ScanOptions& options,
                                                                     const std::vector<ScoredWindow>& windows) {
  // Only the levels some window is on are computed; the others stay empty grids.
  const std::vector<cv::Size> sizes = level_sizes(image, options);
  std::vector<CellGrid> grids(sizes.size());
  cv::Mat level;
  for (const ScoredWindow& w : windows) {
    if (w.level < 0 || w.level >= static_cast<int>(sizes.size())) continue;  // reported below
    CellGrid& grid = grids[static_cast<size_t>(w.level)];
    if (!grid.values.empty()) continue;
    resize_for_features(image, level, sizes[static_cast<size_t>(w.level)]);
    extractor_.compute_cells(level, grid);
  }
  return descriptors_of(grids, windows);
}

std::vector<std::vector<float>> SlidingWindowDetector::descriptors_of(const std::vector<CellGrid>& level_grids,
                                                                     const std::vector<ScoredWindow>& windows) const {
  const int n = model_.options.cells_per_side();
  std::vector<std::vector<float>> out(windows.size());
  for (size_t i = 0; i < windows.size(); ++i) {
    const ScoredWindow& w = windows[i];
    const bool found = w.level >= 0 && w.level < static_cast<int>(level_grids.size()) && w.row >= 0 && w.col >= 0 &&
                       w.row + n <= level_grids[static_cast<size_t>(w.level)].rows &&
                       w.col + n <= level_grids[static_cast<size_t>(w.level)].cols;
    VP_CHECK(found, "window " << w.box << " was not found by a scan of this image (level " << w.level << ")");
    out[i].resize(static_cast<size_t>(model_.options.descriptor_length()));
    extractor_.window_descriptor(level_grids[static_cast<size_t>(w.level)], w.row, w.col, out[i].data());
  }
  return out;
}

double SlidingWindowDetector::score_whole_image(const cv::Mat& image) {
  const std::vector<float> d = extractor_.crop_descriptor(image);
  ++windows_scored_;
  return model_.score(d.data());
}

}  // namespace visionpipe::hogcn
