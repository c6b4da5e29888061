#include "at_detections.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/box_border.hpp>
#include <visionpipe/common/camera_intrinsics.hpp>
#include <visionpipe/common/undistort_points.hpp>

namespace visionpipe::depth {

void AtDetections::Params::declare(ParamBinder<Params>& b) {
  b.field("cameras", &Params::cameras,
          "rig or scene file with both cameras' intrinsics and image sizes (rig.cameras, by name)")
      .path()
      .required();
  b.field("color_camera", &Params::color_camera,
          "colour camera: its name in `cameras` and its optical frame in the frame tree (the points' frame)")
      .required()
      .check(checks::non_empty())
      .frame_name();
  b.field("depth_camera", &Params::depth_camera,
          "depth camera: its name in `cameras` and its optical frame in the frame tree")
      .required()
      .check(checks::non_empty())
      .frame_name();
  b.field("frame_prefix", &Params::frame_prefix,
          "the cameras' frame names start with it and their names in `cameras` do not (a robot's namespace, e.g. r2/)");
  b.field("statistic", &Params::statistic, "depth of a detection: median or mean of its window's valid depths")
      .choices({"median", "mean"});
  b.field("window_fraction", &Params::window_fraction, "central part of the box used, per side (1 = the whole box)")
      .range(0.01, 1);
  b.field("edge_threshold_m", &Params::edge_threshold_m,
          "a depth differing from a valid 3x3 neighbour by more is an edge, left out; 0 = keep edges")
      .range(0, 1000)
      .unit("m");
  b.field("surface_offset_m", &Params::surface_offset_m,
          "added along the viewing ray from the surface to the reference point (a sphere's radius: its centre)")
      .range(-100, 100)
      .unit("m");
  b.field("min_valid_pixels", &Params::min_valid_pixels, "fewer valid depths in the window: no point").range(1, 1000000);
  b.field("pixel_sigma_px", &Params::pixel_sigma_px, "standard deviation of the ray's direction, colour pixels (covariance)")
      .range(0, 100)
      .unit("px");
  b.field("range_sigma_min_m", &Params::range_sigma_min_m,
          "smallest standard deviation along the ray (covariance): the biases no average of pixels removes")
      .range(0, 100)
      .unit("m");
  b.field("border_margin_px", &Params::border_margin_px,
          "a box this close to the image border is cut by it and gets no point; 0 = only boxes past the border; -1 = every box")
      .range(-1, 1000)
      .unit("px");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.color_camera.empty() && p.color_camera == p.depth_camera)
      issues.push_back({"depth_camera", "must differ from color_camera ('" + p.color_camera + "')"});
    for (const auto& [key, name] : {std::pair{"color_camera", &p.color_camera}, std::pair{"depth_camera", &p.depth_camera}})
      if (!p.frame_prefix.empty() && !name->starts_with(p.frame_prefix))
        issues.push_back({key, "'" + *name + "' does not start with frame_prefix '" + p.frame_prefix + "'"});
  });
}

void AtDetections::open(const OpenContext& ctx) {
  const size_t prefix = params_.frame_prefix.size();  // the names in the file are without it
  const common::CameraIntrinsics color = common::load_camera_intrinsics(params_.cameras, params_.color_camera.substr(prefix));
  const common::CameraIntrinsics depth = common::load_camera_intrinsics(params_.cameras, params_.depth_camera.substr(prefix));
  for (const auto* c : {&color, &depth})
    if (c->image_size.area() <= 0)
      VP_THROW(params_.cameras << ": camera '" << c->camera << "' has no image size (width, height)");
  K_color_ = cv::Matx33d(color.K);
  D_color_ = color.D.clone();
  color_lens_ = color.lens;
  color_distorted_ = color.lens == LensModel::kFisheye || cv::countNonZero(D_color_ != 0) > 0;
  color_size_ = color.image_size;
  depth_size_ = depth.image_size;
  // Eq. 6 from the tree: the transform taking depth-camera points to the colour camera.
  const FrameTree& tree = ctx.frames();
  RigidTransform t;
  try {
    t = tree.lookup(params_.color_camera, params_.depth_camera, 0);
  } catch (const Error& e) {
    VP_THROW("cannot register depth camera '" << params_.depth_camera << "' to colour camera '" << params_.color_camera
                                              << "' through the frame tree (static edges): " << e.what());
  }
  R_ = t.rotation;
  T_ = t.translation;
  // Every depth pixel's ray, once: undistortPoints handles the depth camera's lens model.
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<size_t>(depth_size_.area()));
  for (int y = 0; y < depth_size_.height; ++y)
    for (int x = 0; x < depth_size_.width; ++x) pixels.emplace_back(x, y);
  const std::vector<cv::Point2d> rays = common::undistort_pixels(pixels, depth.K, depth.D, depth.lens, cv::Mat(),
                                                                 "depth camera '" + params_.depth_camera + "'");
  depth_rays_.assign(rays.begin(), rays.end());
  frames_ = detections_ = located_ = no_depth_ = truncated_ = 0;
  valid_sum_ = window_depths_ = edge_excluded_ = coverage_sum_ = 0;
}

cv::Point2d AtDetections::normalised(const cv::Point2d& pixel) const {
  if (!color_distorted_)
    return {(pixel.x - K_color_(0, 2)) / K_color_(0, 0), (pixel.y - K_color_(1, 2)) / K_color_(1, 1)};
  return common::undistort_pixels({pixel}, cv::Mat(K_color_), D_color_, color_lens_, cv::Mat(),
                                  "colour camera '" + params_.color_camera + "'")[0];
}

void AtDetections::align(const cv::Mat& depth, cv::Mat& aligned) {
  aligned.create(color_size_, CV_32FC1);
  aligned.setTo(0);
  std::vector<cv::Point3d>& moved = moved_;
  std::vector<cv::Point2d>& projected = projected_;
  moved.clear();
  projected.clear();
  for (int y = 0; y < depth.rows; ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = 0; x < depth.cols; ++x) {
      const double z = row[x];
      if (!(z > 0)) continue;
      const cv::Point2f& ray = depth_rays_[static_cast<size_t>(y) * depth.cols + x];
      const cv::Vec3d p = R_ * cv::Vec3d(z * ray.x, z * ray.y, z) + T_;  // Eqs. 6-7
      if (p[2] <= 0) continue;
      moved.emplace_back(p[0], p[1], p[2]);
    }
  }
  if (color_distorted_) {
    projected = common::project_to_pixels(moved, cv::Mat(K_color_), D_color_, color_lens_,
                                          "colour camera '" + params_.color_camera + "'");
  } else {
    projected.reserve(moved.size());
    for (const cv::Point3d& p : moved)
      projected.emplace_back(K_color_(0, 0) * p.x / p.z + K_color_(0, 2), K_color_(1, 1) * p.y / p.z + K_color_(1, 2));
  }
  for (size_t k = 0; k < moved.size(); ++k) {
    const int u = static_cast<int>(std::lround(projected[k].x)), v = static_cast<int>(std::lround(projected[k].y));
    if (u < 0 || v < 0 || u >= color_size_.width || v >= color_size_.height) continue;
    float& cell = aligned.at<float>(v, u);
    const float z = static_cast<float>(moved[k].z);
    if (cell == 0 || z < cell) cell = z;  // the nearest surface hides what is behind it
  }
}

void AtDetections::process(ProcessContext& ctx) {
  const Detections& detections = ctx.require(kDetections);
  const Image& depth = ctx.require(kDepth);
  const std::uint64_t frame = ctx.frame_index();
  if (depth.mat.type() != CV_32FC1)
    VP_THROW("frame " << frame << ": input 'depth' must be CV_32FC1 depth in metres, got OpenCV type " << depth.mat.type());
  if (depth.mat.size() != depth_size_)
    VP_THROW("frame " << frame << ": the depth image is " << depth.mat.cols << "x" << depth.mat.rows << ", but depth camera '"
                      << params_.depth_camera << "' of " << params_.cameras << " is " << depth_size_.width << "x"
                      << depth_size_.height);
  if (detections.image_size.area() > 0 && detections.image_size != color_size_)
    VP_THROW("frame " << frame << ": the detections are on a " << detections.image_size.width << "x"
                      << detections.image_size.height << " image, but colour camera '" << params_.color_camera << "' is "
                      << color_size_.width << "x" << color_size_.height);
  ++frames_;
  Image aligned;
  aligned.camera = params_.color_camera;
  align(depth.mat, aligned.mat);
  coverage_sum_ += 100.0 * cv::countNonZero(aligned.mat) / static_cast<double>(aligned.mat.total());

  Points3D out;
  out.frame = params_.color_camera;
  const double edge = params_.edge_threshold_m;
  const cv::Mat& a = aligned.mat;
  const double focal = 0.5 * (K_color_(0, 0) + K_color_(1, 1));
  for (const Detection& d : detections.items) {
    ++detections_;
    if (common::box_cut_by_border(d.box, a.size(), params_.border_margin_px)) {
      ++truncated_;
      continue;
    }
    // The central window, in whole pixels (pixel k spans [k - 0.5, k + 0.5]).
    const double cx = d.box.x + 0.5 * d.box.width - 0.5, cy = d.box.y + 0.5 * d.box.height - 0.5;
    const double hw = 0.5 * d.box.width * params_.window_fraction, hh = 0.5 * d.box.height * params_.window_fraction;
    const int x0 = std::max(0, static_cast<int>(std::ceil(cx - hw))), x1 = std::min(a.cols - 1, static_cast<int>(std::floor(cx + hw)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(cy - hh))), y1 = std::min(a.rows - 1, static_cast<int>(std::floor(cy + hh)));
    window_.clear();
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const float z = a.at<float>(y, x);
        if (!(z > 0)) continue;
        window_depths_ += 1;
        bool is_edge = false;
        if (edge > 0)
          for (int dy = -1; dy <= 1 && !is_edge; ++dy)
            for (int dx = -1; dx <= 1 && !is_edge; ++dx) {
              const int yy = y + dy, xx = x + dx;
              if (yy < 0 || xx < 0 || yy >= a.rows || xx >= a.cols) continue;
              const float n = a.at<float>(yy, xx);
              is_edge = n > 0 && std::abs(n - z) > edge;
            }
        if (is_edge) {
          edge_excluded_ += 1;
          continue;
        }
        window_.push_back(z);
      }
    const size_t n = window_.size();
    if (n < static_cast<size_t>(params_.min_valid_pixels)) {
      ++no_depth_;
      continue;
    }
    double z = 0, spread = 0;
    if (params_.statistic == "median") {
      auto mid = window_.begin() + static_cast<std::ptrdiff_t>(n / 2);
      std::nth_element(window_.begin(), mid, window_.end());
      z = *mid;
      if (n % 2 == 0) z = 0.5 * (z + *std::max_element(window_.begin(), mid));
      for (float& v : window_) v = static_cast<float>(std::abs(v - z));
      std::nth_element(window_.begin(), mid, window_.end());
      spread = 1.4826 * *mid * std::sqrt(M_PI / 2.0);  // MAD as sigma; the median's efficiency
    } else {
      double sum = 0, squares = 0;
      for (float v : window_) {
        sum += v;
        squares += static_cast<double>(v) * v;
      }
      z = sum / static_cast<double>(n);
      spread = std::sqrt(std::max(0.0, squares / static_cast<double>(n) - z * z));
    }
    // The viewing ray: bisecting the angles of the box's opposite edges.
    const cv::Point2d left = normalised({d.box.x - 0.5, cy}), right = normalised({d.box.x + d.box.width - 0.5, cy});
    const cv::Point2d top = normalised({cx, d.box.y - 0.5}), bottom = normalised({cx, d.box.y + d.box.height - 0.5});
    const double rx = std::tan(0.5 * (std::atan(left.x) + std::atan(right.x)));
    const double ry = std::tan(0.5 * (std::atan(top.y) + std::atan(bottom.y)));
    const cv::Vec3d ray(rx, ry, 1.0);
    const cv::Vec3d unit = ray / cv::norm(ray);
    const cv::Vec3d p = z * ray + params_.surface_offset_m * unit;
    out.points.emplace_back(p[0], p[1], p[2]);
    out.ids.push_back(d.label);
    const double range = cv::norm(p);
    const double sigma_range =
        std::max(spread / std::sqrt(static_cast<double>(n)) * cv::norm(ray), params_.range_sigma_min_m);
    const double sigma_lateral = params_.pixel_sigma_px * range / focal;
    const cv::Matx33d along = unit * unit.t();
    out.covariance.push_back(sigma_range * sigma_range * along +
                             sigma_lateral * sigma_lateral * (cv::Matx33d::eye() - along));
    ++located_;
    valid_sum_ += static_cast<double>(n);
  }
  ctx.put(kPoints, std::move(out));
  ctx.put(kAligned, std::move(aligned));
}

Metrics AtDetections::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["detections_count"] = static_cast<double>(detections_);
  m.values["located_count"] = static_cast<double>(located_);
  m.values["no_depth_count"] = static_cast<double>(no_depth_);
  m.values["truncated_count"] = static_cast<double>(truncated_);
  if (located_ > 0) m.values["mean_valid_pixels"] = valid_sum_ / static_cast<double>(located_);
  if (window_depths_ > 0) m.values["edge_excluded_pct"] = 100.0 * edge_excluded_ / window_depths_;
  if (frames_ > 0) m.values["aligned_coverage_pct"] = coverage_sum_ / static_cast<double>(frames_);
  return m;
}

}  // namespace visionpipe::depth
