// Sliding-window scan of a linear HOG-CN model over an image pyramid, and non-maximum suppression.
//
// Level k of the pyramid is the image scaled by f_k = window_px / min_object_px / scale_step^k, so
// a window of window_px pixels at level k covers window_px / f_k pixels of the image: the first
// level finds objects of min_object_px, each next one objects scale_step times larger, until the
// level is smaller than one window or the window would exceed max_object_px. Each level's cells
// are computed once (FeatureExtractor::compute_cells) and every window is scored from them:
// score = weights . descriptor + bias, read straight from the cell grid with the weights laid out
// per cell (no descriptor is assembled), stride_cells cells apart. The levels are computed in
// parallel on OpenCV's thread pool (cv::parallel_for_, which the run's --threads caps).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/types.hpp>

#include "features.hpp"
#include "model.hpp"

namespace visionpipe::hogcn {

struct ScanOptions {
  int stride_cells = 1;
  double scale_step = 1.2;
  double min_object_px = 64.0;
  double max_object_px = 0.0;  // 0 = up to the whole image
  double threshold = 0.0;      // windows scoring below are dropped
  double nms_overlap = 0.3;    // a window overlapping a stronger kept one by more IoU is dropped
  int max_detections = 100;
};

struct ScoredWindow {
  cv::Rect2d box;  // image pixels
  double score = 0.0;
  int level = -1, row = -1, col = -1;  // where the scan found it: pyramid level, top-left cell
};

double intersection_over_union(const cv::Rect2d& a, const cv::Rect2d& b);

// Greedy NMS: strongest first, a window is kept when its IoU with every kept one is <= overlap.
// Returns the kept windows, strongest first, at most max_kept.
std::vector<ScoredWindow> non_maximum_suppression(std::vector<ScoredWindow> windows, double overlap,
                                                  size_t max_kept);

class SlidingWindowDetector {
 public:
  // `model` and `table` must outlive the detector (table may be null for features: hog).
  SlidingWindowDetector(const LinearModel& model, const ColorNamesTable* table);

  // Every window scoring >= threshold, before NMS. Throws when the image is smaller than the
  // smallest window (min_object_px). With `level_grids`, the cells of every pyramid level are kept
  // there (index = ScoredWindow::level) for descriptors_of, instead of being dropped.
  std::vector<ScoredWindow> scan(const cv::Mat& image, const ScanOptions& options,
                                 std::vector<CellGrid>* level_grids = nullptr);
  // scan + NMS + max_detections.
  std::vector<ScoredWindow> detect(const cv::Mat& image, const ScanOptions& options,
                                   std::vector<CellGrid>* level_grids = nullptr);

  // The exact descriptors the scan scored for `windows` (found by scan/detect on this image with
  // these options), nothing resampled around a box. Hard-negative mining uses it, so that a mined
  // window is what the detector saw. The first form recomputes the windows' levels; the second
  // reads the grids the scan kept.
  std::vector<std::vector<float>> descriptors_of(const cv::Mat& image, const ScanOptions& options,
                                                 const std::vector<ScoredWindow>& windows);
  std::vector<std::vector<float>> descriptors_of(const std::vector<CellGrid>& level_grids,
                                                 const std::vector<ScoredWindow>& windows) const;

  // Score of a whole image resized to the window (whole_image mode).
  double score_whole_image(const cv::Mat& image);

  std::uint64_t windows_scored() const { return windows_scored_; }
  FeatureExtractor& extractor() { return extractor_; }

 private:
  // Sizes of the pyramid levels for an image (see the top of this file).
  std::vector<cv::Size> level_sizes(const cv::Mat& image, const ScanOptions& options) const;
  // Scores every window of one level's cells, appends those >= threshold; returns how many.
  std::uint64_t score_level(const CellGrid& grid, int level, cv::Size level_size, cv::Size image_size,
                            const ScanOptions& options, std::vector<ScoredWindow>& found) const;

  const LinearModel& model_;
  FeatureExtractor extractor_;       // for score_whole_image; scan() uses one per level task
  std::vector<float> cell_weights_;  // weights re-ordered per cell: n x n x values_per_cell
  std::uint64_t windows_scored_ = 0;
};

}  // namespace visionpipe::hogcn
