#include "linear_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <iomanip>

#include <opencv2/imgproc.hpp>
#include <visionpipe/common/png_file.hpp>
#include <yaml-cpp/yaml.h>

namespace visionpipe::depth {

namespace fs = std::filesystem;

namespace {
constexpr const char* kModelKey = "depth_linear_model";

std::string at_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  std::string text;  // built with += : the one-expression concatenation trips GCC 12's false -Wrestrict
  if (mark.line >= 0) {
    text += ':';
    text += std::to_string(mark.line + 1);
  }
  return text;
}

double model_number(const YAML::Node& model, const fs::path& file, const char* key) {
  const YAML::Node value = model[key];
  if (!value)
    VP_THROW(file.string() << at_line(model) << ": " << kModelKey << " has no '" << key
                           << "' (a model file depth.fit_linear writes has a and b_m)");
  try {
    return value.as<double>();
  } catch (const YAML::Exception&) {
    VP_THROW(file.string() << at_line(value) << ": " << kModelKey << "." << key << " must be a number, got '"
                           << value.Scalar() << "'");
  }
}
}  // namespace

LinearFit fit_linear_depth(const std::vector<float>& measured, const std::vector<float>& truth) {
  VP_CHECK(measured.size() == truth.size(), "pairs of different lengths");
  const std::size_t n = measured.size();
  if (n < 2) VP_THROW("cannot fit true = a * measured + b: " << n << " valid (measured, true) pair(s), 2 or more needed");
  // Centred sums, in double, for a well-conditioned slope.
  double mean_m = 0, mean_t = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mean_m += measured[k];
    mean_t += truth[k];
  }
  mean_m /= static_cast<double>(n);
  mean_t /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  LinearFit fit;
  fit.measured_min_m = fit.measured_max_m = measured[0];
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = measured[k] - mean_m, dy = truth[k] - mean_t;
    sxx += dx * dx;
    sxy += dx * dy;
    fit.measured_min_m = std::min<double>(fit.measured_min_m, measured[k]);
    fit.measured_max_m = std::max<double>(fit.measured_max_m, measured[k]);
  }
  if (!(sxx > 1e-12 * static_cast<double>(n)))
    VP_THROW("cannot fit true = a * measured + b: every measured depth is " << mean_m
                                                                            << " m, so there is no slope to fit");
  fit.model.a = sxy / sxx;
  fit.model.b_m = mean_t - fit.model.a * mean_m;
  double squares = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = truth[k] - fit.model.apply(measured[k]);
    squares += r * r;
    fit.max_residual_m = std::max(fit.max_residual_m, std::abs(r));
  }
  fit.pairs = n;
  fit.rms_residual_m = std::sqrt(squares / static_cast<double>(n));
  return fit;
}

std::string linear_fit_yaml(const LinearFit& fit) {
  std::ostringstream out;
  out << "# true = a * measured + b (metres), least squares over (measured, true) depth pairs; written by "
         "depth.fit_linear\n"
      << kModelKey << ":\n"
      << "  a: " << format_number(fit.model.a) << "\n"
      << "  b_m: " << format_number(fit.model.b_m) << "\n"
      << "  pairs: " << fit.pairs << "\n"
      << "  rms_residual_m: " << format_number(fit.rms_residual_m) << "\n"
      << "  max_residual_m: " << format_number(fit.max_residual_m) << "\n"
      << "  measured_min_m: " << format_number(fit.measured_min_m) << "\n"
      << "  measured_max_m: " << format_number(fit.measured_max_m) << "\n";
  return out.str();
}

LinearDepthModel load_linear_depth_model(const fs::path& file) {
  if (!fs::is_regular_file(file))
    VP_THROW("depth model file '" << file.string() << "' does not exist (depth.fit_linear writes one)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    VP_THROW(file.string() << ":" << e.mark.line + 1 << ": not a YAML file: " << e.msg);
  }
  const YAML::Node model = root.IsMap() ? root[kModelKey] : YAML::Node();
  if (!model || !model.IsMap())
    VP_THROW(file.string() << ": no '" << kModelKey << "' mapping (a model file depth.fit_linear writes has one)");
  LinearDepthModel m;
  m.a = model_number(model, file, "a");
  m.b_m = model_number(model, file, "b_m");
  if (!std::isfinite(m.a) || m.a <= 0 || !std::isfinite(m.b_m))
    VP_THROW(file.string() << at_line(model[ "a"]) << ": " << kModelKey
                           << ": a must be a positive finite number and b_m finite, got a = " << m.a << ", b_m = " << m.b_m);
  return m;
}

// --- depth.fit_linear ----------------------------------------------------------------------------

cv::Mat linear_fit_plot(const std::vector<float>& measured, const std::vector<float>& truth, const LinearFit& fit) {
  constexpr int kWidth = 720, kTop = 420, kBottom = 180, kBorder = 50;
  cv::Mat image(kTop + kBottom, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const double hi = std::max(fit.measured_max_m, fit.model.apply(fit.measured_max_m)) * 1.05;
  const double residual_span = std::max(3.0 * fit.rms_residual_m, 1e-4);
  const double plot_w = kWidth - 2 * kBorder;
  const auto to_top = [&](double m, double t) {
    return cv::Point(static_cast<int>(std::lround(kBorder + m / hi * plot_w)),
                     static_cast<int>(std::lround(kTop - kBorder + (0 - t / hi) * (kTop - 2 * kBorder))));
  };
  const auto to_bottom = [&](double m, double r) {
    const double clamped = std::clamp(r, -residual_span, residual_span);
    return cv::Point(static_cast<int>(std::lround(kBorder + m / hi * plot_w)),
                     static_cast<int>(std::lround(kTop + kBottom / 2 - clamped / residual_span * (kBottom / 2 - 20))));
  };
  const cv::Scalar grid(225, 225, 225), text(60, 60, 60), dots(150, 150, 150), line(40, 40, 220), identity(160, 160, 160);
  const auto label = [](double v, int precision) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(precision) << v;
    return os.str();
  };
  const double step = hi > 4 ? 1.0 : hi > 2 ? 0.5 : hi > 0.8 ? 0.2 : 0.1;
  for (double v = 0; v <= hi; v += step) {
    cv::line(image, to_top(v, 0), to_top(v, hi), grid, 1);
    cv::line(image, to_top(0, v), to_top(hi, v), grid, 1);
    cv::putText(image, label(v, 1), to_top(v, 0) + cv::Point(-8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, text);
    cv::putText(image, label(v, 1), to_top(0, v) + cv::Point(-34, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, text);
  }
  cv::line(image, to_bottom(0, 0), to_bottom(hi, 0), grid, 1);
  const size_t every = std::max<size_t>(1, measured.size() / 4000);
  for (size_t k = 0; k < measured.size(); k += every) {
    cv::circle(image, to_top(measured[k], truth[k]), 1, dots, cv::FILLED);
    cv::circle(image, to_bottom(measured[k], truth[k] - fit.model.apply(measured[k])), 1, dots, cv::FILLED);
  }
  cv::line(image, to_top(0, 0), to_top(hi, hi), identity, 1, cv::LINE_AA);
  cv::line(image, to_top(0, fit.model.apply(0)), to_top(hi, fit.model.apply(hi)), line, 2, cv::LINE_AA);
  cv::putText(image, "true = a * measured + b: a = " + label(fit.model.a, 6) + ", b = " + label(1000 * fit.model.b_m, 3) +
                         " mm; " + std::to_string(fit.pairs) + " pairs",
              {kBorder, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(30, 30, 30));
  cv::putText(image, "x: measured depth (m), y: true depth (m); red: the fit, grey line: no correction", {kBorder, 38},
              cv::FONT_HERSHEY_SIMPLEX, 0.4, text);
  cv::putText(image, "residual true - fit, +-" + label(1000 * residual_span, 1) + " mm (3 x rms " +
                         label(1000 * fit.rms_residual_m, 2) + " mm; beyond: at the edge)",
              {kBorder, kTop + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, text);
  return image;
}

void FitLinear::Params::declare(ParamBinder<Params>& b) {
  b.field("path", &Params::path, "model file written at the end (YAML: depth_linear_model a, b_m, residuals)")
      .output_path()
      .required();
  b.field("plot", &Params::plot, "PNG of the pairs, the fitted line and the residuals, written at the end; empty = none")
      .output_path();
  b.field("stride", &Params::stride, "every stride-th pixel of each row and column is a pair").range(1, 64).unit("px");
  b.field("max_depth_m", &Params::max_depth_m, "pairs with a true or measured depth beyond are skipped")
      .range(0.001, 1000).unit("m");
}

void FitLinear::open(const OpenContext& ctx) {
  refuse_run_report_path(params_.path, ctx.output_dir());
  open_context_ = &ctx;
  measured_.clear();
  truth_.clear();
  frames_ = 0;
  fitted_ = failed_ = false;
}

void FitLinear::process(ProcessContext& ctx) {
  // A failed or stopped run has incomplete pairs: close() then writes no model from them.
  if (ctx.stop_requested()) failed_ = true;
  try {
    read_pairs(ctx);
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void FitLinear::read_pairs(ProcessContext& ctx) {
  const Image& measured = ctx.require(kMeasured);
  const Image& truth = ctx.require(kTruth);
  const std::uint64_t frame = ctx.frame_index();
  for (const auto& [image, port] : {std::pair{&measured, "measured"}, std::pair{&truth, "truth"}})
    if (image->mat.type() != CV_32FC1)
      VP_THROW("frame " << frame << ": input '" << port << "' must be CV_32FC1 depth in metres, got OpenCV type "
                        << image->mat.type());
  if (measured.mat.size() != truth.mat.size())
    VP_THROW("frame " << frame << ": measured depth is " << measured.mat.cols << "x" << measured.mat.rows
                      << " but the true depth " << truth.mat.cols << "x" << truth.mat.rows);
  ++frames_;
  const int stride = params_.stride;
  const float limit = static_cast<float>(params_.max_depth_m);
  for (int y = 0; y < measured.mat.rows; y += stride) {
    const float* m = measured.mat.ptr<float>(y);
    const float* t = truth.mat.ptr<float>(y);
    for (int x = 0; x < measured.mat.cols; x += stride) {
      if (!(m[x] > 0) || !(t[x] > 0) || m[x] > limit || t[x] > limit) continue;
      measured_.push_back(m[x]);
      truth_.push_back(t[x]);
    }
  }
}

void FitLinear::close() {
  if (frames_ == 0 || failed_ || (open_context_ && open_context_->stop_requested())) return;  // no model from a failed run
  fit_ = fit_linear_depth(measured_, truth_);
  write_file_atomically(params_.path, linear_fit_yaml(fit_));
  if (!params_.plot.empty()) common::write_png_atomically(params_.plot, linear_fit_plot(measured_, truth_, fit_));
  fitted_ = true;
}

Metrics FitLinear::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["pairs_count"] = static_cast<double>(measured_.size());
  if (fitted_) {
    m.values["a"] = fit_.model.a;
    m.values["b_mm"] = 1000.0 * fit_.model.b_m;
    m.values["rms_residual_mm"] = 1000.0 * fit_.rms_residual_m;
    m.values["max_residual_mm"] = 1000.0 * fit_.max_residual_m;
  }
  return m;
}

// --- depth.correct_linear ------------------------------------------------------------------------

void CorrectLinear::Params::declare(ParamBinder<Params>& b) {
  b.field("a", &Params::a, "slope a of true = a * measured + b").range(0.01, 100);
  b.field("b_m", &Params::b_m, "offset b of true = a * measured + b").range(-100, 100).unit("m");
  b.field("model", &Params::model, "model file depth.fit_linear wrote (replaces a and b); empty = use a and b")
      .path()
      .may_not_exist();
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.model.empty() && (p.a != 1.0 || p.b_m != 0.0))
      issues.push_back({"model", "give a model file or a and b_m, not both (a = " + std::to_string(p.a) +
                                     ", b_m = " + std::to_string(p.b_m) + ")"});
  });
}

void CorrectLinear::open(const OpenContext&) {
  model_ = params_.model.empty() ? LinearDepthModel{params_.a, params_.b_m} : load_linear_depth_model(params_.model);
  frames_ = pixels_ = points_ = 0;
}

void CorrectLinear::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  const auto depth = ctx.get(kDepthIn);
  const auto points = ctx.get(kPointsIn);
  ++frames_;
  if (depth) {
    if (depth->mat.type() != CV_32FC1)
      VP_THROW("frame " << frame << ": input 'depth' must be CV_32FC1 depth in metres, got OpenCV type " << depth->mat.type());
    Image out;
    out.camera = depth->camera;
    out.source = depth->source;
    out.mat = cv::Mat(depth->mat.size(), CV_32FC1, cv::Scalar(0));
    for (int y = 0; y < depth->mat.rows; ++y) {
      const float* src = depth->mat.ptr<float>(y);
      float* dst = out.mat.ptr<float>(y);
      for (int x = 0; x < depth->mat.cols; ++x) {
        if (!(src[x] > 0)) continue;
        dst[x] = static_cast<float>(model_.apply(src[x]));
        ++pixels_;
      }
    }
    ctx.put(kDepthOut, std::move(out));
  }
  if (points) {
    Points3D out = *points;
    for (std::size_t k = 0; k < out.points.size(); ++k) {
      cv::Point3d& p = out.points[k];
      if (!(p.z > 0))
        VP_THROW("frame " << frame << ": point " << k << " has z = " << p.z << " m in frame '" << out.frame
                          << "'; depth.correct_linear takes points in a camera's optical frame (z > 0 forward)");
      const double scale = model_.apply(p.z) / p.z;
      p *= scale;
      if (k < out.covariance.size()) out.covariance[k] *= scale * scale;
    }
    points_ += out.points.size();
    ctx.put(kPointsOut, std::move(out));
  }
}

Metrics CorrectLinear::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["pixels_count"] = static_cast<double>(pixels_);
  m.values["points_count"] = static_cast<double>(points_);
  m.values["a"] = model_.a;
  m.values["b_mm"] = 1000.0 * model_.b_m;
  return m;
}

}  // namespace visionpipe::depth
