#include "features.hpp"

#include <algorithm>
#include <cmath>

#include <dlib/image_transforms/fhog.h>
#include <dlib/opencv/cv_image.h>
#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::hogcn {

FeatureSet parse_feature_set(std::string_view name) {
  if (name == "hog") return FeatureSet::kHog;
  if (name == "cn") return FeatureSet::kCn;
  if (name == "hog+cn") return FeatureSet::kHogCn;
  VP_THROW("unknown feature set '" << name << "' (expected hog, cn or hog+cn)");
}

std::string_view feature_set_name(FeatureSet set) {
  switch (set) {
    case FeatureSet::kHog: return "hog";
    case FeatureSet::kCn: return "cn";
    case FeatureSet::kHogCn: return "hog+cn";
  }
  return "?";
}

void resize_for_features(const cv::Mat& src, cv::Mat& dst, cv::Size size) {
  if (src.size() == size) {
    src.copyTo(dst);
    return;
  }
  const bool shrinking = static_cast<double>(size.area()) < static_cast<double>(src.cols) * src.rows;
  cv::resize(src, dst, size, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& options, const ColorNamesTable* table)
    : options_(options), table_(table) {
  VP_CHECK(options_.cell_px >= 2 && options_.window_px >= options_.cell_px && options_.window_px % options_.cell_px == 0,
           "window_px (" << options_.window_px << ") must be a multiple of cell_px (" << options_.cell_px
                         << ") and cell_px at least 2");
  VP_CHECK(table_ != nullptr || !uses_cn(options_.features),
           "features '" << feature_set_name(options_.features) << "' need a Colour Names table");
}

void FeatureExtractor::to_bgr(const cv::Mat& image, cv::Mat& bgr) const {
  VP_CHECK(!image.empty() && image.depth() == CV_8U &&
               (image.channels() == 1 || image.channels() == 3 || image.channels() == 4),
           "HOG-CN features need a non-empty 8-bit grey, BGR or BGRA image, got " << image.cols << "x" << image.rows
                                                                               << " " << cv::typeToString(image.type()));
  if (image.channels() == 3) {
    bgr = image;
  } else {
    cv::cvtColor(image, bgr, image.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
  }
}

void FeatureExtractor::compute_cells(const cv::Mat& image, CellGrid& grid) {
  to_bgr(image, bgr_);
  const int cell = options_.cell_px;
  const int rows = bgr_.rows / cell, cols = bgr_.cols / cell;
  VP_CHECK(rows >= 1 && cols >= 1, "an image of " << bgr_.cols << "x" << bgr_.rows << " px is smaller than one "
                                                  << cell << " px cell");
  cv::copyMakeBorder(bgr_(cv::Rect(0, 0, cols * cell, rows * cell)), padded_, cell, cell, cell, cell,
                     cv::BORDER_REPLICATE);
  compute_cells_with_margin(padded_, grid);
}

void FeatureExtractor::compute_cells_with_margin(const cv::Mat& image_with_margin, CellGrid& grid) {
  const int cell = options_.cell_px;
  cv::Mat local;
  const cv::Mat* bgr = &image_with_margin;
  if (image_with_margin.type() != CV_8UC3) {
    to_bgr(image_with_margin, local);
    bgr = &local;
  }
  grid.rows = bgr->rows / cell - 2;
  grid.cols = bgr->cols / cell - 2;
  VP_CHECK(grid.rows >= 1 && grid.cols >= 1 && bgr->rows % cell == 0 && bgr->cols % cell == 0,
           "an image with a margin must be a whole number of " << cell << " px cells, at least 3 per side; got "
                                                                << bgr->cols << "x" << bgr->rows);
  grid.channels = options_.values_per_cell();
  grid.values.assign(static_cast<size_t>(grid.rows) * grid.cols * grid.channels, 0.0f);

  if (uses_hog(options_.features)) {
    // dlib reads the cv::Mat in place (no copy); colour: per pixel, the channel of largest gradient.
    const dlib::cv_image<dlib::bgr_pixel> view(*bgr);
    dlib::array2d<dlib::matrix<float, 31, 1>> hog;
    dlib::extract_fhog_features(view, hog, cell);
    VP_CHECK(hog.nr() == grid.rows && hog.nc() == grid.cols,
             "dlib fhog gave " << hog.nc() << "x" << hog.nr() << " cells, expected " << grid.cols << "x" << grid.rows);
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) std::copy_n(&hog[r][c](0), kHogValuesPerCell, grid.cell(r, c));
  }

  if (uses_cn(options_.features)) {
    const int offset = options_.hog_values_per_cell();
    const float inverse_area = 1.0f / static_cast<float>(cell * cell);
    std::vector<float> sums(static_cast<size_t>(grid.cols) * kColorNameCount);
    for (int r = 0; r < grid.rows; ++r) {
      std::fill(sums.begin(), sums.end(), 0.0f);
      for (int y = (r + 1) * cell; y < (r + 2) * cell; ++y) {
        const cv::Vec3b* row = bgr->ptr<cv::Vec3b>(y) + cell;
        for (int c = 0; c < grid.cols; ++c) {
          float* sum = sums.data() + static_cast<size_t>(c) * kColorNameCount;
          for (int x = 0; x < cell; ++x, ++row) {
            const float* p = table_->probabilities((*row)[2], (*row)[1], (*row)[0]);
            for (int k = 0; k < kColorNameCount; ++k) sum[k] += p[k];
          }
        }
      }
      for (int c = 0; c < grid.cols; ++c) {
        float* out = grid.cell(r, c) + offset;
        const float* sum = sums.data() + static_cast<size_t>(c) * kColorNameCount;
        for (int k = 0; k < kColorNameCount; ++k) out[k] = sum[k] * inverse_area;
      }
    }
  }
}

void FeatureExtractor::window_descriptor(const CellGrid& grid, int r, int c, float* out) const {
  const int n = options_.cells_per_side();
  const int hog = options_.hog_values_per_cell(), cn = options_.cn_values_per_cell();
  VP_CHECK(grid.channels == hog + cn && r >= 0 && c >= 0 && r + n <= grid.rows && c + n <= grid.cols,
           "window at cell (" << r << ", " << c << ") does not fit a " << grid.cols << "x" << grid.rows
                              << " cell grid");
  float* hog_out = out;
  float* cn_out = out + static_cast<size_t>(n) * n * hog;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float* v = grid.cell(r + i, c + j);
      hog_out = std::copy_n(v, hog, hog_out);
      cn_out = std::copy_n(v + hog, cn, cn_out);
    }
  }
}

std::vector<float> FeatureExtractor::crop_descriptor(const cv::Mat& image) {
  cv::Mat bgr;
  to_bgr(image, bgr);
  resize_for_features(bgr, resized_, {options_.window_px, options_.window_px});
  compute_cells(resized_, scratch_grid_);
  std::vector<float> out(static_cast<size_t>(options_.descriptor_length()));
  window_descriptor(scratch_grid_, 0, 0, out.data());
  return out;
}

std::vector<float> FeatureExtractor::box_descriptor(const cv::Mat& frame, const cv::Rect2d& box) {
  to_bgr(frame, bgr_);
  VP_CHECK(box.width > 0 && box.height > 0, "box " << box << " is empty");
  const double window = options_.window_px, cell = options_.cell_px;
  // One cell of the window, in frame pixels, on every side.
  const double margin_x = box.width * cell / window, margin_y = box.height * cell / window;
  const cv::Rect region(static_cast<int>(std::lround(box.x - margin_x)), static_cast<int>(std::lround(box.y - margin_y)),
                        std::max(1, static_cast<int>(std::lround(box.width + 2 * margin_x))),
                        std::max(1, static_cast<int>(std::lround(box.height + 2 * margin_y))));
  const cv::Rect inside = region & cv::Rect(0, 0, bgr_.cols, bgr_.rows);
  VP_CHECK(!inside.empty(), "box " << box << " lies outside the " << bgr_.cols << "x" << bgr_.rows << " image");
  cv::Mat region_pixels;
  cv::copyMakeBorder(bgr_(inside), region_pixels, inside.y - region.y, region.br().y - inside.br().y,
                     inside.x - region.x, region.br().x - inside.br().x, cv::BORDER_REPLICATE);
  const int side = options_.window_px + 2 * options_.cell_px;
  resize_for_features(region_pixels, resized_, {side, side});
  compute_cells_with_margin(resized_, scratch_grid_);
  std::vector<float> out(static_cast<size_t>(options_.descriptor_length()));
  window_descriptor(scratch_grid_, 0, 0, out.data());
  return out;
}

}  // namespace visionpipe::hogcn
