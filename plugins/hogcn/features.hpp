// HOG + Colour Names window features of the HOG-CN detector (the RGB-D + IMU cooperative
// localisation paper, section 3.1).
//
// HOG: Felzenszwalb's 31 values per cell — 18 contrast-sensitive orientations, 9 contrast-
//      insensitive ones, 4 texture (block-energy) terms — computed by dlib's extract_fhog_features
//      (dlib/image_transforms/fhog.h), not re-implemented here. dlib drops the outer ring of cells of
//      the image it is given (their block normalisation would need a neighbour), so every image is
//      given to it with a one-cell margin: real context where the image has it (the rest of the
//      frame around a truth box), replicated border pixels where it has not (a crop, the edge of a
//      frame). A window of window_px x window_px pixels then has (window_px/cell_px)^2 cells.
// CN:  per cell, the mean of the 11 Colour Names probabilities (ColorNamesTable, 32x32x32 RGB bins)
//      of its pixels: an 11-bin histogram summing to 1.
// Window descriptor (Eq. 1, W_i = [HOG_i, CNs_i]): the HOG values of the window's cells (row-major,
//      31 per cell), then their CN histograms (row-major, 11 per cell): 31 n^2 | 11 n^2 | 42 n^2
//      values for features hog | cn | hog+cn, n = window_px / cell_px.
//
// Whole images are computed once (CellGrid: cell (r, c) covers pixels [r*cell, (r+1)*cell)) and
// windows read from the grid, so a sliding-window scan never recomputes a cell.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "color_names_table.hpp"

namespace visionpipe::hogcn {

inline constexpr int kHogValuesPerCell = 31;

enum class FeatureSet { kHog, kCn, kHogCn };

// "hog" | "cn" | "hog+cn"; throws visionpipe::Error on anything else.
FeatureSet parse_feature_set(std::string_view name);
std::string_view feature_set_name(FeatureSet set);
inline bool uses_hog(FeatureSet s) { return s != FeatureSet::kCn; }
inline bool uses_cn(FeatureSet s) { return s != FeatureSet::kHog; }

struct FeatureOptions {
  FeatureSet features = FeatureSet::kHogCn;
  int window_px = 64;  // the paper normalises every sample to 64 x 64
  int cell_px = 8;

  int cells_per_side() const { return window_px / cell_px; }
  int hog_values_per_cell() const { return uses_hog(features) ? kHogValuesPerCell : 0; }
  int cn_values_per_cell() const { return uses_cn(features) ? kColorNameCount : 0; }
  int values_per_cell() const { return hog_values_per_cell() + cn_values_per_cell(); }
  int descriptor_length() const { return cells_per_side() * cells_per_side() * values_per_cell(); }
};

// Per-cell features of a whole image: `channels` floats per cell, HOG values first then CN.
struct CellGrid {
  int rows = 0, cols = 0, channels = 0;
  std::vector<float> values;  // rows x cols x channels, row-major
  const float* cell(int r, int c) const { return values.data() + (static_cast<size_t>(r) * cols + c) * channels; }
  float* cell(int r, int c) { return values.data() + (static_cast<size_t>(r) * cols + c) * channels; }
};

class FeatureExtractor {
 public:
  // `table` must outlive the extractor; it may be null only for features: hog.
  FeatureExtractor(const FeatureOptions& options, const ColorNamesTable* table);

  const FeatureOptions& options() const { return options_; }
  const ColorNamesTable* table() const { return table_; }

  // Cells of a whole 8-bit BGR (or grey) image: floor(cols / cell) x floor(rows / cell) cells, a
  // partial last row/column of pixels dropped; the one-cell margin is replicated border.
  void compute_cells(const cv::Mat& image, CellGrid& grid);

  // Cells of an image that already carries a one-cell margin on every side (its size a multiple of
  // the cell size plus two cells): the margin feeds the HOG normalisation and is not a cell itself.
  void compute_cells_with_margin(const cv::Mat& image_with_margin, CellGrid& grid);

  // Descriptor (layout above) of the window whose top-left cell is (r, c); `out` holds
  // descriptor_length() floats.
  void window_descriptor(const CellGrid& grid, int r, int c, float* out) const;

  // The descriptor of a whole image resized to the window (a labelled crop, or whole_image mode).
  std::vector<float> crop_descriptor(const cv::Mat& image);

  // The descriptor of a box of a frame, resized to the window, with the frame around it as the
  // one-cell margin (replicated where the margin leaves the frame).
  std::vector<float> box_descriptor(const cv::Mat& frame, const cv::Rect2d& box);

 private:
  void to_bgr(const cv::Mat& image, cv::Mat& bgr) const;
  FeatureOptions options_;
  const ColorNamesTable* table_;
  cv::Mat bgr_, padded_, resized_;  // scratch, reused
  CellGrid scratch_grid_;
};

// Resize with the interpolation that suits the direction: INTER_AREA to shrink (no aliasing),
// INTER_LINEAR to enlarge.
void resize_for_features(const cv::Mat& src, cv::Mat& dst, cv::Size size);

}  // namespace visionpipe::hogcn
