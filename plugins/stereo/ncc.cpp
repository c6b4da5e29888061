#include "ncc.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace visionpipe::stereo {

void NccMatcher::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities,
          "number of disparities searched; time grows linearly with it").unit("px").range(1, 1024);
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-1024, 1024);
  b.field("block_size", &Params::block_size, "side of the correlation window")
      .unit("px").range(3, 51).check(checks::odd());
  b.field("min_correlation", &Params::min_correlation,
          "pixels whose best ZNCC score is below this are invalid; -1 = keep every winner").range(-1, 1);
  b.field("min_stddev", &Params::min_stddev,
          "pixels whose window's grey-level standard deviation is below this are invalid (no texture); "
          "windows of one grey level always are")
      .range(0, 128);
  b.field("disp12_max_diff", &Params::disp12_max_diff,
          "left-right check: the other view's winner must lie within this of the pixel's; -1 = no check")
      .unit("px").range(-1, 1024);
  b.field("subpixel", &Params::subpixel,
          "refine each winner by a parabola through its neighbours' scores; false = integer disparities");
  b.field("roi_context", &Params::roi_context,
          "image context kept around a ROI, beyond the disparity range").unit("px").range(0, 1024);
  b.field("view", &Params::view,
          "left: the left view's map; right: the right view's, from the same scores")
      .choices({"left", "right"});
  declare_working_range(b, &Params::num_disparities, &Params::min_disparity);
}

NccMatcher::NccMatcher(const Params& params) : params_(params) {}

namespace {

constexpr float kNotSearched = -2.0f;  // below every ZNCC score (which lie in [-1, 1])

// Sum of the window whose top-left integral corner is (x, y), side `side`, of a CV_64F integral image.
inline double window_sum(const cv::Mat& integral, int x, int y, int side) {
  const double* top = integral.ptr<double>(y);
  const double* bottom = integral.ptr<double>(y + side);
  return bottom[x + side] - bottom[x] - top[x + side] + top[x];
}

// Adds (sign +1) or removes (sign -1) padded row `r`'s products L(xp) * R(xp - d) to every
// disparity's column sums.
void add_row_products(const cv::Mat& left, const cv::Mat& right, int r, int min_disparity, int num_disparities,
                      int sign, std::vector<std::int32_t>& column_sums) {
  const int width = left.cols;
  const std::uint8_t* l = left.ptr<std::uint8_t>(r);
  const std::uint8_t* rr = right.ptr<std::uint8_t>(r);
  for (int k = 0; k < num_disparities; ++k) {
    const int d = min_disparity + k;
    std::int32_t* sums = column_sums.data() + static_cast<std::size_t>(k) * width;
    const int x0 = std::max(0, d), x1 = std::min(width, width + d);  // 0 <= xp - d < width
    for (int xp = x0; xp < x1; ++xp) sums[xp] += sign * static_cast<std::int32_t>(l[xp]) * rr[xp - d];
  }
}

// Offset of the parabola's vertex through (-1, minus), (0, centre), (1, plus); 0 when flat.
inline float parabola_offset(float minus, float centre, float plus) {
  const float curvature = minus - 2.0f * centre + plus;
  if (!(curvature < 0.0f)) return 0.0f;
  return std::clamp((minus - plus) / (2.0f * curvature), -0.5f, 0.5f);
}

}  // namespace

NccMatcher::Counts NccMatcher::match(const cv::Mat& left, const cv::Mat& right, cv::Mat& values) {
  CV_Assert(left.type() == CV_8UC1 && right.type() == CV_8UC1 && left.size() == right.size());
  const int half = params_.block_size / 2, side = params_.block_size;
  const int width = left.cols, height = left.rows;
  const int dmin = params_.min_disparity, ndisp = params_.num_disparities;
  // Crops of a larger image take their border from the pixels around them, as a full match would.
  cv::copyMakeBorder(left, padded_left_, half, half, half, half, cv::BORDER_REFLECT_101);
  cv::copyMakeBorder(right, padded_right_, half, half, half, half, cv::BORDER_REFLECT_101);
  cv::integral(padded_left_, sum_left_, square_sum_left_, CV_64F, CV_64F);
  cv::integral(padded_right_, sum_right_, square_sum_right_, CV_64F, CV_64F);
  values.create(left.size(), CV_32FC1);

  const double n = static_cast<double>(side) * side;
  const double min_variance = n * n * params_.min_stddev * params_.min_stddev;  // of n*sum(v^2) - (sum v)^2
  const bool right_view = params_.view == "right";
  const int stripes = std::min(kStripes, height);
  stripes_.resize(static_cast<std::size_t>(stripes));
  const int padded_width = padded_left_.cols;

  cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
    for (int s = range.start; s < range.end; ++s) {
      StripeScratch& st = stripes_[static_cast<std::size_t>(s)];
      st.counts = {};
      st.column_sums.assign(static_cast<std::size_t>(ndisp) * padded_width, 0);
      st.scores.resize(static_cast<std::size_t>(width) * ndisp);
      st.left_best.resize(static_cast<std::size_t>(width));
      st.right_best.resize(static_cast<std::size_t>(width));
      for (auto* v : {&st.left_sum, &st.right_sum, &st.left_variance, &st.right_variance})
        v->resize(static_cast<std::size_t>(width));
      std::vector<double>& left_sum = st.left_sum;
      std::vector<double>& right_sum = st.right_sum;
      std::vector<double>& left_variance = st.left_variance;
      std::vector<double>& right_variance = st.right_variance;
      const int y0 = s * height / stripes, y1 = (s + 1) * height / stripes;
      for (int r = y0; r < y0 + side; ++r)
        add_row_products(padded_left_, padded_right_, r, dmin, ndisp, 1, st.column_sums);
      for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < width; ++x) {
          const double sl = window_sum(sum_left_, x, y, side), sr = window_sum(sum_right_, x, y, side);
          left_sum[x] = sl;
          right_sum[x] = sr;
          left_variance[x] = n * window_sum(square_sum_left_, x, y, side) - sl * sl;
          right_variance[x] = n * window_sum(square_sum_right_, x, y, side) - sr * sr;
        }
        // Scores of the row: the window sums of the products slide along x.
        for (int k = 0; k < ndisp; ++k) {
          const int d = dmin + k;
          const std::int32_t* sums = st.column_sums.data() + static_cast<std::size_t>(k) * padded_width;
          std::int64_t product = 0;
          for (int xp = 0; xp < side; ++xp) product += sums[xp];
          for (int x = 0; x < width; ++x) {
            if (x > 0) product += sums[x + side - 1] - sums[x - 1];
            const int xr = x - d;
            float& score = st.scores[static_cast<std::size_t>(x) * ndisp + k];
            score = kNotSearched;
            if (xr < 0 || xr >= width) continue;
            const double denominator = left_variance[x] * right_variance[xr];
            if (!(denominator > 0)) continue;
            const double covariance = n * static_cast<double>(product) - left_sum[x] * right_sum[xr];
            score = static_cast<float>(covariance / std::sqrt(denominator));
          }
        }
        // Winners of both views (ties: the smaller disparity).
        for (int x = 0; x < width; ++x) {
          const float* row = &st.scores[static_cast<std::size_t>(x) * ndisp];
          int best = -1;
          for (int k = 0; k < ndisp; ++k)
            if (row[k] > kNotSearched && (best < 0 || row[k] > row[best])) best = k;
          st.left_best[x] = best;
          int right_best = -1;
          float right_score = kNotSearched;
          for (int k = 0; k < ndisp; ++k) {
            const int xl = x + dmin + k;
            if (xl < 0 || xl >= width) continue;
            const float v = st.scores[static_cast<std::size_t>(xl) * ndisp + k];
            if (v > kNotSearched && (right_best < 0 || v > right_score)) {
              right_best = k;
              right_score = v;
            }
          }
          st.right_best[x] = right_best;
        }
        float* out = values.ptr<float>(y);
        for (int x = 0; x < width; ++x) {
          out[x] = Disparity::kInvalid;
          const int k = right_view ? st.right_best[x] : st.left_best[x];
          const double variance = right_view ? right_variance[x] : left_variance[x];
          if (!(variance > 0) || variance < min_variance) {
            ++st.counts.low_texture;
            continue;
          }
          if (k < 0) continue;  // no candidate inside the other image
          // The score of this view's pixel x at disparity index j (kNotSearched outside).
          const auto score_at = [&](int j) {
            const int xl = right_view ? x + dmin + j : x;
            if (j < 0 || j >= ndisp || xl < 0 || xl >= width) return kNotSearched;
            return st.scores[static_cast<std::size_t>(xl) * ndisp + j];
          };
          const float best = score_at(k);
          if (best < params_.min_correlation) {
            ++st.counts.low_correlation;
            continue;
          }
          const int d = dmin + k;
          if (params_.disp12_max_diff >= 0) {
            const int partner_x = right_view ? x + d : x - d;  // inside the image: k was searched
            const int partner = right_view ? st.left_best[partner_x] : st.right_best[partner_x];
            if (partner < 0 || std::abs(partner - k) > params_.disp12_max_diff) {
              ++st.counts.lr_check;
              continue;
            }
          }
          float offset = 0.0f;
          if (params_.subpixel) {
            const float minus = score_at(k - 1), plus = score_at(k + 1);
            if (minus > kNotSearched && plus > kNotSearched) offset = parabola_offset(minus, best, plus);
          }
          out[x] = static_cast<float>(d) + offset;
        }
        if (y + 1 < y1) {
          add_row_products(padded_left_, padded_right_, y, dmin, ndisp, -1, st.column_sums);
          add_row_products(padded_left_, padded_right_, y + side, dmin, ndisp, 1, st.column_sums);
        }
      }
    }
  }, stripes);

  Counts total;
  for (const StripeScratch& st : stripes_) {
    total.low_texture += st.counts.low_texture;
    total.low_correlation += st.counts.low_correlation;
    total.lr_check += st.counts.lr_check;
  }
  return total;
}

void NccMatcher::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const auto roi = ctx.get(kRoiPort);
  const std::uint64_t frame = ctx.frame_index();
  const MatcherInputs in = prepare_inputs(left, right, /*need_gray=*/true, frame, gray_left_, gray_right_);
  check_roi_request(roi.get(), params_.view, left, frame);
  if (in.left.cols < params_.block_size || in.left.rows < params_.block_size)
    VP_THROW("frame " << frame << ": the images are " << in.left.cols << "x" << in.left.rows
                      << ", smaller than the correlation window (block_size = " << params_.block_size << ")");

  Disparity out;
  out.min_disparity = params_.min_disparity;
  out.num_disparities = params_.num_disparities;
  out.camera = params_.view == "right" ? right.camera : left.camera;
  Counts counts;
  if (!roi) {
    counts = match(in.left, in.right, out.values);
  } else {
    ++roi_frames_;
    out.values.create(in.left.size(), CV_32FC1);
    out.values.setTo(Disparity::kInvalid);
    const RoiPlan plan = plan_roi(roi->rect, in.left.size(), params_.min_disparity, params_.num_disparities,
                                  params_.roi_context, params_.block_size);
    if (!plan.roi.empty()) {
      cv::Mat crop_values;
      counts = match(in.left(plan.crop), in.right(plan.crop), crop_values);
      crop_values(cv::Rect(plan.roi.tl() - plan.crop.tl(), plan.roi.size())).copyTo(out.values(plan.roi));
    }
  }
  ++frames_;
  low_texture_ += counts.low_texture;
  low_correlation_ += counts.low_correlation;
  lr_check_ += counts.lr_check;
  ctx.put(kDisparity, std::move(out));
}

Metrics NccMatcher::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["roi_frames_count"] = static_cast<double>(roi_frames_);
  m.values["low_texture_invalidated_count"] = static_cast<double>(low_texture_);
  m.values["low_correlation_invalidated_count"] = static_cast<double>(low_correlation_);
  m.values["lr_check_invalidated_count"] = static_cast<double>(lr_check_);
  return m;
}

}  // namespace visionpipe::stereo
