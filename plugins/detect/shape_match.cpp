#include "shape_match.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

namespace visionpipe::detect {

namespace {

// Guil needs a few pairs of edge points to vote with; fewer than this is no shape.
constexpr int kMinTemplateEdges = 20;

void to_grey(const cv::Mat& in, cv::Mat& out) {
  if (in.channels() == 1) out = in;
  else cv::cvtColor(in, out, in.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
}

// The template's edge points and gradients turned by angle_deg about its centre
// (cv::getRotationMatrix2D's sense: counter-clockwise on screen), onto a canvas that holds them all. Edge points, not
// pixels, are turned, so no edge is blurred or lost. Returns the turned centre.
cv::Point turn_template(const cv::Mat& edges, const cv::Mat& dx, const cv::Mat& dy, double angle_deg, cv::Mat& out_edges,
                        cv::Mat& out_dx, cv::Mat& out_dy) {
  const cv::Point2d centre((edges.cols - 1) / 2.0, (edges.rows - 1) / 2.0);
  const cv::Matx23d turn = cv::getRotationMatrix2D(centre, angle_deg, 1.0);
  const double half = std::hypot(edges.cols, edges.rows) / 2 + 2;
  const int side = static_cast<int>(std::ceil(2 * half));
  const cv::Point2d shift(half - centre.x, half - centre.y);
  out_edges = cv::Mat::zeros(side, side, CV_8UC1);
  out_dx = cv::Mat::zeros(side, side, CV_32FC1);
  out_dy = cv::Mat::zeros(side, side, CV_32FC1);
  for (int y = 0; y < edges.rows; ++y)
    for (int x = 0; x < edges.cols; ++x) {
      if (!edges.at<std::uint8_t>(y, x)) continue;
      const cv::Point2d p(turn(0, 0) * x + turn(0, 1) * y + turn(0, 2) + shift.x, turn(1, 0) * x + turn(1, 1) * y + turn(1, 2) + shift.y);
      const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
      const float gx = dx.at<float>(y, x), gy = dy.at<float>(y, x);
      out_edges.at<std::uint8_t>(v, u) = 255;
      out_dx.at<float>(v, u) = static_cast<float>(turn(0, 0) * gx + turn(0, 1) * gy);
      out_dy.at<float>(v, u) = static_cast<float>(turn(1, 0) * gx + turn(1, 1) * gy);
    }
  return {static_cast<int>(std::lround(half)), static_cast<int>(std::lround(half))};
}

}  // namespace

void ShapeMatch::Params::declare(ParamBinder<Params>& b) {
  b.field("template", &Params::template_file, "template image of the object (8-bit PNG or any format OpenCV reads)")
      .path().required();
  b.field("min_angle_deg", &Params::min_angle_deg, "smallest rotation searched (image plane; positive turns image x towards image y, clockwise on screen)")
      .unit("deg").range(-360, 360);
  b.field("max_angle_deg", &Params::max_angle_deg, "largest rotation searched").unit("deg").range(-360, 360);
  b.field("angle_step_deg", &Params::angle_step_deg, "rotation step").unit("deg").range(0.1, 90);
  b.field("min_scale", &Params::min_scale, "smallest scale of the template searched").range(0.05, 20);
  b.field("max_scale", &Params::max_scale, "largest scale searched").range(0.05, 20);
  b.field("scale_step", &Params::scale_step, "scale step").range(0.001, 5);
  b.field("angle_epsilon_deg", &Params::angle_epsilon_deg,
          "how far a pair of edge points' gradient directions may differ from the template's (perspective)")
      .unit("deg").range(0.1, 20);
  b.field("canny_low", &Params::canny_low, "Canny's lower threshold, template and image").range(0, 10000);
  b.field("canny_high", &Params::canny_high, "Canny's upper threshold, template and image").range(0, 10000);
  b.field("angle_votes", &Params::angle_votes, "votes a rotation needs (Guil's angle threshold)").range(1, 1 << 30);
  b.field("scale_votes", &Params::scale_votes, "votes a scale needs (Guil's scale threshold)").range(1, 1 << 30);
  b.field("position_votes", &Params::position_votes, "votes a position needs to be a match (Guil's position threshold)")
      .range(1, 1 << 30);
  b.field("search_scale", &Params::search_scale, "the image and the template are searched at this scale (speed)")
      .range(0.1, 1.0);
  b.field("dp", &Params::dp, "inverse resolution of the position accumulator (2 = half the search image's)").range(1, 8);
  b.field("min_distance_px", &Params::min_distance_px, "smallest distance between two matches' centres (full-image pixels)")
      .unit("px").range(1, 100000);
  b.field("max_matches", &Params::max_matches, "strongest matches kept per frame").range(1, 1000);
  b.field("label", &Params::label, "class index given to every match").range(0, 1e6);
  b.field("label_name", &Params::label_name, "class name given to every match");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const auto ordered = [&](const char* key, double lo, double hi, const char* other) {
      if (lo > hi)
        issues.push_back({key, "must not exceed " + std::string(other) + " (" + std::to_string(hi) + "), got " + std::to_string(lo)});
    };
    ordered("min_angle_deg", p.min_angle_deg, p.max_angle_deg, "max_angle_deg");
    ordered("min_scale", p.min_scale, p.max_scale, "max_scale");
    ordered("canny_low", p.canny_low, p.canny_high, "canny_high");
  });
}

void ShapeMatch::open(const OpenContext& ctx) {
  const cv::Mat image = cv::imread(params_.template_file, cv::IMREAD_GRAYSCALE);
  if (image.empty())
    VP_THROW("template '" << params_.template_file << "': cannot be read as an image (missing, or not a format OpenCV reads)");
  template_size_ = image.size();
  cv::Mat small, edges;
  cv::resize(image, small, cv::Size(), params_.search_scale, params_.search_scale, cv::INTER_AREA);
  cv::Canny(small, edges, params_.canny_low, params_.canny_high);
  template_edges_ = cv::countNonZero(edges);
  if (template_edges_ < kMinTemplateEdges)
    VP_THROW("template '" << params_.template_file << "': " << template_edges_ << " edge points at search_scale "
                          << params_.search_scale << " with Canny " << params_.canny_low << "/" << params_.canny_high
                          << " (at least " << kMinTemplateEdges << " needed): no shape to match; lower canny_* or raise search_scale");
  guil_ = cv::createGeneralizedHoughGuil();
  // Guil searches angles in [0, 360) only: the template is trained turned by min_angle_deg and the
  // search runs over [0, max - min]; a match's angle is Guil's plus min_angle_deg. Guil's angles turn
  // image x towards image y (clockwise on screen), cv::getRotationMatrix2D's the other way.
  guil_->setMinAngle(0);
  guil_->setMaxAngle(params_.max_angle_deg - params_.min_angle_deg);
  guil_->setAngleStep(params_.angle_step_deg);
  guil_->setMinScale(params_.min_scale);
  guil_->setMaxScale(params_.max_scale);
  guil_->setScaleStep(params_.scale_step);
  guil_->setAngleThresh(params_.angle_votes);
  guil_->setScaleThresh(params_.scale_votes);
  guil_->setPosThresh(params_.position_votes);
  guil_->setCannyLowThresh(static_cast<int>(params_.canny_low));
  guil_->setCannyHighThresh(static_cast<int>(params_.canny_high));
  guil_->setDp(params_.dp);
  guil_->setAngleEpsilon(params_.angle_epsilon_deg);
  guil_->setMinDist(params_.min_distance_px * params_.search_scale);
  cv::Mat dx, dy;
  cv::Sobel(small, dx, CV_32F, 1, 0);
  cv::Sobel(small, dy, CV_32F, 0, 1);
  cv::Mat turned_edges, turned_dx, turned_dy;
  const cv::Point centre = turn_template(edges, dx, dy, -params_.min_angle_deg, turned_edges, turned_dx, turned_dy);
  guil_->setTemplate(turned_edges, turned_dx, turned_dy, centre);
  frames_ = frames_with_match_ = matches_ = 0;
  std::ostringstream os;
  os << "template '" << params_.template_file << "': " << template_size_.width << "x" << template_size_.height << " px, "
     << template_edges_ << " edge points at search scale " << params_.search_scale;
  ctx.log(LogLevel::kInfo, os.str());
}

void ShapeMatch::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  const cv::Mat& mat = image.mat;
  if (mat.depth() != CV_8U || (mat.channels() != 1 && mat.channels() != 3 && mat.channels() != 4))
    VP_THROW("frame " << ctx.frame_index() << ": the image must be 8-bit grey or BGR, got type " << cv::typeToString(mat.type()));
  to_grey(mat, grey_);
  cv::resize(grey_, search_, cv::Size(), params_.search_scale, params_.search_scale, cv::INTER_AREA);
  positions_.clear();
  votes_.clear();
  guil_->detect(search_, positions_, votes_);

  // Strongest first (position votes), at most max_matches.
  std::vector<size_t> order(positions_.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return votes_[a][0] > votes_[b][0]; });
  if (order.size() > static_cast<size_t>(params_.max_matches)) order.resize(static_cast<size_t>(params_.max_matches));

  Detections out;
  out.camera = image.camera;
  out.image_size = mat.size();
  const cv::Rect2d frame_box(-0.5, -0.5, mat.cols, mat.rows);  // the image's pixel extent (types.hpp)
  for (size_t k : order) {
    cv::Vec4f p = positions_[k];  // x, y (search image), scale, angle (deg, from the turned template)
    p[3] += static_cast<float>(params_.min_angle_deg);
    // Search-image pixel centres -> full-image ones: (x + 0.5) / s - 0.5.
    const cv::Point2f centre((p[0] + 0.5f) / static_cast<float>(params_.search_scale) - 0.5f,
                             (p[1] + 0.5f) / static_cast<float>(params_.search_scale) - 0.5f);
    const cv::RotatedRect turned(centre, cv::Size2f(template_size_.width * p[2], template_size_.height * p[2]), p[3]);
    const cv::Rect2d box = cv::Rect2d(turned.boundingRect2f()) & frame_box;
    out.items.push_back({box, static_cast<double>(votes_[k][0]), params_.label, params_.label_name});
    std::ostringstream os;
    os << "match at (" << centre.x << ", " << centre.y << ") px, angle " << p[3] << " deg, scale " << p[2] << ", votes "
       << votes_[k][0];
    ctx.log(LogLevel::kDebug, os.str());
  }
  ++frames_;
  if (!out.items.empty()) ++frames_with_match_;
  matches_ += out.items.size();
  ctx.put(kDetections, std::move(out));
}

Metrics ShapeMatch::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["frames_with_match_count"] = static_cast<double>(frames_with_match_);
  m.values["matches_count"] = static_cast<double>(matches_);
  m.values["template_edge_points_count"] = static_cast<double>(template_edges_);
  return m;
}

}  // namespace visionpipe::detect
