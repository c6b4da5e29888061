// Packet codecs (include/visionpipe/codec.hpp): every SDK packet type the registry knows has one;
// each round-trips exactly (envelope included); bytes that are cut off, of another type or layout,
// with trailing bytes or a count larger than what follows are refused naming the type and field.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include <opencv2/calib3d.hpp>

#include <visionpipe/codec.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/plugin.hpp>
#include <visionpipe/types.hpp>

#include "visionpipe/core/registry.hpp"

namespace {

using namespace visionpipe;

template <class T>
T round_trip(const T& value) {
  const std::string bytes = encode_packet(value, 42, -7);
  const Packet back = decode_packet<T>(bytes);
  EXPECT_EQ(back.frame_index(), 42u);
  EXPECT_EQ(back.timestamp_ns(), -7);
  return *back.as<T>();
}

bool same_mat(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

TEST(PacketCodecs, ImageAndDisparityKeepEveryPixel) {
  cv::Mat pixels(37, 53, CV_8UC3);
  cv::randu(pixels, 0, 255);
  const cv::Mat view = pixels(cv::Rect(3, 2, 20, 30));  // not continuous: written row by row
  const Image image = round_trip(Image{view, "cam3", "left03.png"});
  EXPECT_TRUE(same_mat(image.mat, view));
  EXPECT_EQ(image.camera, "cam3");
  EXPECT_EQ(image.source, "left03.png");
  cv::Mat depth(5, 4, CV_32FC1, cv::Scalar(1.5f));
  EXPECT_TRUE(same_mat(round_trip(Image{depth, "d"}).mat, depth));
  EXPECT_TRUE(round_trip(Image{}).mat.empty());

  Disparity d;
  d.values = cv::Mat(6, 9, CV_32FC1, cv::Scalar(3.25f));
  d.values.at<float>(2, 2) = Disparity::kInvalid;
  d.min_disparity = -4;
  d.num_disparities = 64;
  d.camera = "left";
  const Disparity back = round_trip(d);
  EXPECT_EQ(back.values.at<float>(2, 2), Disparity::kInvalid);
  EXPECT_EQ(back.values.at<float>(5, 8), 3.25f);
  EXPECT_EQ(back.min_disparity, -4);
  EXPECT_EQ(back.num_disparities, 64);
}

TEST(PacketCodecs, GeometricTypesRoundTripExactly) {
  Points3D p;
  p.points = {{1.5, -0.25, 3.0}, {0.1, 0.2, 1e-9}};
  p.ids = {4, 7};
  p.covariance = {cv::Matx33d(1, 2, 3, 2, 5, 6, 3, 6, 9) * 1e-4, cv::Matx33d::eye()};
  p.frame = "body";
  const Points3D q = round_trip(p);
  EXPECT_EQ(q.points, p.points);
  EXPECT_EQ(q.ids, p.ids);
  ASSERT_EQ(q.covariance.size(), 2u);
  EXPECT_EQ(cv::norm(q.covariance[0], p.covariance[0], cv::NORM_INF), 0);
  EXPECT_EQ(q.frame, "body");

  RigidTransform t;
  cv::Rodrigues(cv::Vec3d(0.1, -0.2, 0.3), t.rotation);
  t.translation = {1, 2, 3};
  t.from_frame = "camera0";
  t.to_frame = "body";
  const RigidTransform u = round_trip(t);
  EXPECT_EQ(cv::norm(u.rotation, t.rotation, cv::NORM_INF), 0);
  EXPECT_EQ(u.translation, t.translation);
  EXPECT_EQ(u.from_frame + ">" + u.to_frame, "camera0>body");

  ImuSample s;
  s.roll = 0.1;
  s.pitch = -0.2;
  s.yaw = 3.1;
  s.angular_velocity = {0.01, 0.02, 0.03};
  s.linear_acceleration = {0, 0, 9.81};
  s.frame = "imu";
  const ImuSample r = round_trip(s);
  EXPECT_EQ(r.yaw, 3.1);
  EXPECT_EQ(r.linear_acceleration, s.linear_acceleration);
  EXPECT_EQ(r.frame, "imu");

  StereoGeometry g;
  g.P1 = cv::Matx34d(200, 0, 320, 0, 0, 200, 240, 0, 0, 0, 1, 0);
  g.P2 = g.P1;
  g.P2(0, 3) = -20;
  g.Q(0, 3) = -320;
  g.baseline_m = 0.1;
  g.focal_px = 200;
  g.principal_left = {320, 240};
  g.image_size = {640, 480};
  g.valid_roi_right = {1, 2, 600, 400};
  g.D1 = {0.1, -0.2, 0, 0, 0.01};
  g.T = {-0.1, 0, 0};
  g.left_camera = "pair0_left";
  g.frame = "pair0";
  const StereoGeometry h = round_trip(g);
  EXPECT_EQ(cv::norm(h.P2, g.P2, cv::NORM_INF), 0);
  EXPECT_EQ(h.Q(0, 3), -320);
  EXPECT_EQ(h.D1, g.D1);
  EXPECT_TRUE(h.D2.empty());
  EXPECT_EQ(h.valid_roi_right, g.valid_roi_right);
  EXPECT_EQ(h.T, g.T);
  EXPECT_EQ(h.left_camera, "pair0_left");
  EXPECT_EQ(h.frame, "pair0");
  EXPECT_EQ(h.lens, visionpipe::LensModel::kPinhole);
  g.lens = visionpipe::LensModel::kFisheye;
  g.D1 = {0.0035, 0.0007, -0.002, 0.0002};
  EXPECT_EQ(round_trip(g).lens, visionpipe::LensModel::kFisheye);

  const Roi roi = round_trip(Roi{{5, 6, 70, 80}, "left"});
  EXPECT_EQ(roi.rect, cv::Rect(5, 6, 70, 80));
  EXPECT_EQ(roi.camera, "left");
}

TEST(PacketCodecs, DetectionsScalarsAndMetricsRoundTrip) {
  Detections d;
  d.items = {{{1.5, 2.5, 30, 40}, 0.9, 3, "ball"}, {{0, 0, 1, 1}, -2, 0, ""}};
  d.camera = "cam0";
  d.image_size = {640, 480};
  const Detections e = round_trip(d);
  ASSERT_EQ(e.items.size(), 2u);
  EXPECT_EQ(e.items[0].box, d.items[0].box);
  EXPECT_EQ(e.items[0].label_name, "ball");
  EXPECT_EQ(e.items[1].score, -2);
  EXPECT_EQ(e.image_size, d.image_size);

  const Scalar pressure = round_trip(Scalar{1.0132, "bar"});
  EXPECT_EQ(pressure.value, 1.0132);
  EXPECT_EQ(pressure.unit, "bar");

  Metrics m;
  m.values = {{"pressure_pa", 101325}, {"nothing_scored", std::numeric_limits<double>::quiet_NaN()}};
  const Metrics n = round_trip(m);
  EXPECT_EQ(n.values.at("pressure_pa"), 101325);
  EXPECT_TRUE(std::isnan(n.values.at("nothing_scored"))) << "NaN (no value) travels as NaN";
}

TEST(PacketCodecs, BadBytesAreRefusedNamingTypeAndField) {
  Points3D p;
  p.points = {{1, 2, 3}};
  p.frame = "camera0";
  const std::string bytes = encode_packet(p, 0, 0);
  auto error_of = [](auto decode) -> std::string {
    try {
      decode();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  // Every prefix of a valid packet is refused, never misread or crashed on.
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::string message = error_of([&] { decode_packet<Points3D>(std::string_view(bytes).substr(0, n)); });
    EXPECT_NE(message.find("cannot decode a 'points3d' packet"), std::string::npos) << n << ": " << message;
  }
  EXPECT_NE(error_of([&] { decode_packet<Points3D>(bytes + "x"); }).find("1 bytes follow the last field"),
            std::string::npos);
  EXPECT_NE(error_of([&] { decode_packet<Image>(bytes); }).find("'type' is 'points3d', expected 'image'"),
            std::string::npos);
  std::string other_layout = bytes;
  other_layout[4 + 8 + 8] = 2;  // magic, name length, "points3d", then the layout version
  EXPECT_NE(error_of([&] { decode_packet<Points3D>(other_layout); }).find("'layout_version' is 2; this build reads layout 1"),
            std::string::npos);
  EXPECT_NE(error_of([&] { decode_packet<Points3D>("GIF89a" + bytes); }).find("not a visionpipe packet"), std::string::npos);
  // A count claiming more entries than bytes follow: refused before allocating.
  std::string huge = bytes;
  const size_t count_at = 4 + 8 + 8 + 4 + 8 + 8;
  for (int i = 0; i < 8; ++i) huge[count_at + i] = static_cast<char>(0x7f);
  EXPECT_NE(error_of([&] { decode_packet<Points3D>(huge); }).find("'points' claims"), std::string::npos);
  // ids and covariance must match the points.
  Points3D mismatched = p;
  mismatched.ids = {1, 2};
  EXPECT_NE(error_of([&] { decode_packet<Points3D>(encode_packet(mismatched, 0, 0)); }).find("'ids' has another count"),
            std::string::npos);
}

// The registry's own types all have a codec, reachable by name (what a transport uses).
TEST(PacketCodecs, EverySdkTypeHasOneThroughTheRegistry) {
  core::Registry registry;
  size_t with_codec = 0;
  for (const PacketTypeInfo& type : registry.packet_types()) {
    if (type.name == kAnyPacketType) continue;
    EXPECT_TRUE(type.encode && type.decode) << type.name << " has no codec";
    // stereo.geometry is at 2 since it carries the lens model (pinhole or fisheye).
    EXPECT_EQ(type.layout_version, type.name == "stereo.geometry" ? 2u : 1u) << type.name;
    ++with_codec;
  }
  EXPECT_EQ(with_codec, 10u);
  const PacketTypeInfo* points = registry.packet_type("points3d");
  ASSERT_NE(points, nullptr);
  Points3D p;
  p.points = {{0, 0, 1}};
  const std::string bytes = points->encode(Packet::make(p, 3, 4));
  const Packet back = points->decode(bytes);
  EXPECT_EQ(back.type(), "points3d");
  EXPECT_EQ(back.as<Points3D>()->points, p.points);
  EXPECT_EQ(back.frame_index(), 3u);
}

}  // namespace
