// stereo.rectify_detections through the one-stage harness, on the panoramic pair's flat-port
// (underwater) calibration, share/rigs/panoramic_pair_underwater.yaml, whose geometry stereo.rectify
// makes: each moved box holds exactly the rectified images of its outline (checked by distorting
// them back: the original outline within 1e-6 px), a sphere's box in the original image becomes
// nearly the box of its rectified silhouette (the bound below), boxes outside the rectified image
// are dropped, so are boxes cut by the original border, the air calibration (no distortion, R = I) leaves boxes where they are, and the
// geometry and parameter mistakes.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/undistort_points.hpp>
#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::StereoGeometry;

const fs::path kRigs = fs::path(VISIONPIPE_SOURCE_DIR) / "share" / "rigs";
// The underwater pair rectified at its paraxial focal length (pipelines/panoramic/land_underwater.yaml).
constexpr double kWaterFocalPx = 266.6;

// The geometry stereo.rectify makes of a calibration file (858 x 400 images).
StereoGeometry geometry_of(const fs::path& calibration, const fs::path& dir, double focal_px = 0) {
  auto rectify = make_stage("stage: stereo.rectify\nparams: {calibration: " + calibration.string() +
                                ", rectified_focal_px: " + std::to_string(focal_px) + "}\n",
                            dir);
  const cv::Mat blank(400, 858, CV_8UC3, cv::Scalar::all(128));
  rectify.push("left", Packet::make(Image{blank, "left"}));
  rectify.push("right", Packet::make(Image{blank, "right"}));
  rectify.run_frame();
  const auto geometry = rectify.outputs_as<StereoGeometry>("geometry");
  EXPECT_EQ(geometry.size(), 1u);
  return geometry.empty() ? StereoGeometry{} : *geometry[0];
}

Detections boxes(std::initializer_list<cv::Rect2d> list) {
  Detections d;
  d.camera = "pair0_left";
  d.image_size = {858, 400};
  int label = 0;
  for (const cv::Rect2d& b : list) d.items.push_back({b, 0.9 - 0.1 * label, label, "robot"}), ++label;
  return d;
}

Detections moved(const StereoGeometry& g, const Detections& in, const fs::path& dir, const std::string& params = "{}") {
  auto h = make_stage("stage: stereo.rectify_detections\nparams: " + params + "\n", dir);
  h.push("detections", Packet::make(in));
  h.push("geometry", Packet::make(g));
  h.run_frame();
  const auto out = h.outputs_as<Detections>("detections");
  EXPECT_EQ(out.size(), 1u);
  return out.empty() ? Detections{} : *out[0];
}

// Original pixel of a rectified left pixel: through P1^-1, R1^T and the lens model.
cv::Point2d original_of(const StereoGeometry& g, cv::Point2d rectified) {
  const double f = g.P1(0, 0), cx = g.P1(0, 2), cy = g.P1(1, 2);
  const cv::Vec3d ray = g.R1.t() * cv::Vec3d((rectified.x - cx) / f, (rectified.y - cy) / f, 1.0);
  std::vector<cv::Point2d> image;
  cv::projectPoints(std::vector<cv::Point3d>{{ray[0], ray[1], ray[2]}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), g.K1,
                    g.D1, image);
  return image[0];
}

}  // namespace

TEST(RectifyDetections, MovedBoxHoldsTheRectifiedOutlineExactly) {
  ScratchDir dir;
  const StereoGeometry g = geometry_of(kRigs / "panoramic_pair_underwater.yaml", dir.path(), kWaterFocalPx);
  ASSERT_GT(g.focal_px, 0);
  // Near the centre, and near the right border where the port bends most.
  const Detections in = boxes({{400, 180, 60, 50}, {760, 120, 80, 90}});
  const Detections out = moved(g, in, dir.path());
  ASSERT_EQ(out.items.size(), 2u);
  EXPECT_EQ(out.image_size, g.image_size);
  EXPECT_EQ(out.items[1].label, 1);
  EXPECT_DOUBLE_EQ(out.items[1].score, in.items[1].score);
  for (size_t k = 0; k < 2; ++k) {
    const cv::Rect2d& a = in.items[k].box;
    const cv::Rect2d& b = out.items[k].box;
    // Every corner of the original box maps inside the moved box, and maps back onto itself.
    for (const cv::Point2d corner : {a.tl(), a.br(), cv::Point2d(a.x, a.y + a.height), cv::Point2d(a.x + a.width, a.y)}) {
      const std::optional<cv::Point2d> q = visionpipe::common::undistort_point(corner, g.K1, g.D1, g.R1, g.P1);
      ASSERT_TRUE(q.has_value());
      const std::vector<cv::Point2d> p{*q};
      EXPECT_GE(p[0].x, b.x - 1e-9);
      EXPECT_LE(p[0].x, b.x + b.width + 1e-9);
      EXPECT_GE(p[0].y, b.y - 1e-9);
      EXPECT_LE(p[0].y, b.y + b.height + 1e-9);
      // Undistortion converged: the moved point distorts back onto the corner.
      const cv::Point2d back = original_of(g, p[0]);
      EXPECT_NEAR(back.x, corner.x, 1e-6);
      EXPECT_NEAR(back.y, corner.y, 1e-6);
    }
  }
  // The port bends rays towards the axis (a pincushion): a box near the border moves inwards.
  // Its centre column, 371.5 px right of the axis at f = 200 px in air, is 61.7 deg in air, 41.3 deg in
  // water: 266.6 tan(41.3 deg) = 234.5 px in the rectified view (the box's centre is not its
  // centre column's image: within 5 px).
  EXPECT_NEAR(out.items[1].box.x + out.items[1].box.width / 2 - g.P1(0, 2), 234.5, 5.0);
}

TEST(RectifyDetections, SphereBoxBecomesItsRectifiedSilhouettesBox) {
  // A 300 mm sphere 1.2-1.6 m away in water, up to 38 deg off the axis (the port's view is 43 deg
  // across the half width): its silhouette (the circle where the tangent cone touches it)
  // projected through the flat port gives the original box; projected by the rectified pinhole it
  // gives the box the stage should find. Measured largest edge differences: 2.50 px moving the
  // inscribed ellipse (outline: ellipse), 9.15 px moving the box itself, which always holds the
  // silhouette's box (its corners bulge outwards; to 1e-3 px, the outline's sampling). Bounds: 3 px and 10 px.
  ScratchDir dir;
  const StereoGeometry g = geometry_of(kRigs / "panoramic_pair_underwater.yaml", dir.path(), kWaterFocalPx);
  double worst_ellipse = 0, worst_box = 0;
  for (const cv::Point3d centre : {cv::Point3d(0, 0, 1.5), cv::Point3d(0.8, 0.15, 1.3), cv::Point3d(-0.7, -0.2, 1.2),
                                   cv::Point3d(0.9, 0.25, 1.4), cv::Point3d(0.5, 0.0, 1.6)}) {
    const double radius = 0.15, distance = cv::norm(centre);
    const cv::Vec3d axis = cv::Vec3d(centre.x, centre.y, centre.z) / distance;
    cv::Vec3d u = axis.cross(cv::Vec3d(0, 1, 0));
    u /= cv::norm(u);
    const cv::Vec3d v = axis.cross(u);
    // Tangent circle: at distance d - r^2/d along the axis, radius r sqrt(1 - r^2/d^2).
    const double along = distance - radius * radius / distance;
    const double across = radius * std::sqrt(1 - radius * radius / (distance * distance));
    std::vector<cv::Point3d> silhouette;
    for (int k = 0; k < 720; ++k) {
      const double a = k * CV_PI / 360;
      const cv::Vec3d p = axis * along + (u * std::cos(a) + v * std::sin(a)) * across;
      silhouette.emplace_back(p[0], p[1], p[2]);
    }
    std::vector<cv::Point2d> original, rectified;
    cv::projectPoints(silhouette, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), g.K1, g.D1, original);
    cv::Mat rvec;
    cv::Rodrigues(cv::Mat(g.R1), rvec);
    cv::projectPoints(silhouette, rvec, cv::Vec3d(0, 0, 0), cv::Mat(g.P1.get_minor<3, 3>(0, 0)), cv::noArray(), rectified);
    const auto bounds = [](const std::vector<cv::Point2d>& pts) {
      double x0 = pts[0].x, x1 = x0, y0 = pts[0].y, y1 = y0;
      for (const cv::Point2d& p : pts) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
      return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
    };
    const cv::Rect2d expected = bounds(rectified);
    const Detections round = moved(g, boxes({bounds(original)}), dir.path(), "{edge_samples: 64, outline: ellipse}");
    const Detections whole = moved(g, boxes({bounds(original)}), dir.path(), "{edge_samples: 64}");
    ASSERT_EQ(round.items.size(), 1u);
    ASSERT_EQ(whole.items.size(), 1u);
    const cv::Rect2d &got = round.items[0].box, &box = whole.items[0].box;
    for (const double d : {got.x - expected.x, got.y - expected.y, got.br().x - expected.br().x, got.br().y - expected.br().y})
      worst_ellipse = std::max(worst_ellipse, std::abs(d));
    for (const double d : {expected.x - box.x, expected.y - box.y, box.br().x - expected.br().x, box.br().y - expected.br().y}) {
      EXPECT_GT(d, -1e-3) << "the moved box holds the silhouette's box (sphere at " << centre << ")";
      worst_box = std::max(worst_box, d);
    }
  }
  std::cout << "[ figures  ] rectify_detections: largest box-edge difference from the rectified silhouette's box: "
            << worst_ellipse << " px (outline ellipse), " << worst_box << " px (outline box)\n";
  EXPECT_LT(worst_ellipse, 3.0);
  EXPECT_LT(worst_box, 10.0);
}

TEST(RectifyDetections, AirCalibrationKeepsBoxesAndDropsNone) {
  ScratchDir dir;
  const StereoGeometry g = geometry_of(kRigs / "panoramic_pair.yaml", dir.path());
  const Detections in = boxes({{10.5, 20.25, 100, 60}, {700, 300, 150, 99}});
  // The second box reaches the bottom border: kept here (-1) to check the clipping.
  auto h = make_stage("stage: stereo.rectify_detections\nparams: {border_margin_px: -1}\n", dir.path());
  h.push("detections", Packet::make(in));
  h.push("geometry", Packet::make(g));
  h.run_frame();
  const auto out = h.outputs_as<Detections>("detections");
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0]->items.size(), 2u);
  // No distortion and a parallel pair: the rectified view is the original up to P1's scaling.
  const double s = g.P1(0, 0) / g.K1(0, 0);
  EXPECT_NEAR(s, 1.0, 0.02);
  for (size_t k = 0; k < 2; ++k) {
    const cv::Rect2d& a = in.items[k].box;
    const cv::Rect2d& b = out[0]->items[k].box;
    EXPECT_NEAR(b.x, (a.x - g.K1(0, 2)) * s + g.P1(0, 2), 1e-6);
    EXPECT_NEAR(b.y, (a.y - g.K1(1, 2)) * s + g.P1(1, 2), 1e-6);
    EXPECT_NEAR(std::min(b.br().x, g.image_size.width - 0.5), std::min((a.br().x - g.K1(0, 2)) * s + g.P1(0, 2), g.image_size.width - 0.5), 1e-6);
  }
  h.close();
  EXPECT_EQ(h.metrics().values.at("boxes_count"), 2);
  EXPECT_EQ(h.metrics().values.at("dropped_count"), 0);
}

TEST(RectifyDetections, DropsBoxesOutsideTheRectifiedImage) {
  ScratchDir dir;
  StereoGeometry g = geometry_of(kRigs / "panoramic_pair.yaml", dir.path());
  g.P1(0, 2) += 2000;  // the rectified view shifted far right: nothing of the image is in it
  auto h = make_stage("stage: stereo.rectify_detections\n", dir.path());
  h.push("detections", Packet::make(boxes({{100, 100, 50, 50}})));
  h.push("geometry", Packet::make(g));
  h.run_frame();
  ASSERT_EQ(h.outputs_as<Detections>("detections").size(), 1u);
  EXPECT_TRUE(h.outputs_as<Detections>("detections")[0]->items.empty());
  h.close();
  EXPECT_EQ(h.metrics().values.at("dropped_count"), 1);
}

// A box at the original image's border holds a cut object. Under water the port's pincushion
// moves it inwards, away from the rectified border, where the triangulator's own border check
// cannot see the cut any more; so the stage drops it (cut_count) unless border_margin_px is -1.
TEST(RectifyDetections, DropsBoxesCutByTheOriginalBorderThatRectificationMovesInwards) {
  ScratchDir dir;
  const StereoGeometry g = geometry_of(kRigs / "panoramic_pair_underwater.yaml", dir.path(), kWaterFocalPx);
  const Detections in = boxes({{0, 150, 40, 60}, {400, 150, 40, 60}});  // the first touches x = 0
  const Detections kept = moved(g, in, dir.path(), "{border_margin_px: -1}");
  ASSERT_EQ(kept.items.size(), 2u);
  EXPECT_GT(kept.items[0].box.x, 5.0) << "the cut box moved inwards: a border check after rectification misses it";
  auto h = make_stage("stage: stereo.rectify_detections\n", dir.path());
  h.push("detections", Packet::make(in));
  h.push("geometry", Packet::make(g));
  h.run_frame();
  const auto out = h.outputs_as<Detections>("detections");
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0]->items.size(), 1u);
  EXPECT_EQ(out[0]->items[0].box, kept.items[1].box) << "the uncut box is moved as before";
  h.close();
  EXPECT_EQ(h.metrics().values.at("cut_count"), 1);
  EXPECT_EQ(h.metrics().values.at("boxes_count"), 1);
}

TEST(RectifyDetections, RefusesIncompleteGeometryOtherSizesAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage("stage: stereo.rectify_detections\n", dir.path());
  h.push("detections", Packet::make(boxes({{1, 1, 5, 5}})));
  h.push("geometry", Packet::make(StereoGeometry{}));
  const std::string empty = error_of([&] { h.run_frame(); });
  EXPECT_NE(empty.find("no original calibration"), std::string::npos) << empty;
  EXPECT_NE(empty.find("frame 0"), std::string::npos) << empty;

  const StereoGeometry g = geometry_of(kRigs / "panoramic_pair.yaml", dir.path());
  auto sized = make_stage("stage: stereo.rectify_detections\n", dir.path());
  Detections small = boxes({{1, 1, 5, 5}});
  small.image_size = {640, 480};
  sized.push("detections", Packet::make(small));
  sized.push("geometry", Packet::make(g));
  const std::string size = error_of([&] { sized.run_frame(); });
  EXPECT_NE(size.find("640x480"), std::string::npos) << size;
  EXPECT_NE(size.find("858x400"), std::string::npos) << size;

  EXPECT_NE(error_of([&] { make_stage("stage: stereo.rectify_detections\nparams: {view: middle}\n", dir.path()); })
                .find("view"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: stereo.rectify_detections\nparams: {edge_samples: 1}\n", dir.path()); })
                .find("edge_samples"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: stereo.rectify_detections\nparams: {border_margin_px: -2}\n", dir.path()); })
                .find("border_margin_px"),
            std::string::npos);
}
