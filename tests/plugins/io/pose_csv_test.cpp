// io.pose_csv through the one-stage harness: TUM and ASL rows with known rotations, the real
// EuRoC ground truth in both formats, normalisation, and every error a user can cause.
#include <gtest/gtest.h>

#include <cmath>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"
#include "recorded_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::RigidTransform;

std::string pose_yaml(const std::string& params) { return "stage: io.pose_csv\nparams: " + params + "\n"; }

double rotation_error(const cv::Matx33d& a, const cv::Matx33d& b) { return cv::norm(a - b, cv::NORM_INF); }

// A rotation of 90 degrees about z takes x to y: qw = qz = sqrt(1/2).
const cv::Matx33d kQuarterTurnZ(0, -1, 0, 1, 0, 0, 0, 0, 1);

TEST(PoseCsv, TumRowsGiveBodyInWorldWithExactTimestamps) {
  ScratchDir dir;
  write_text(dir / "groundtruth.txt",
             "# ground truth trajectory\n"
             "# timestamp tx ty tz qx qy qz qw\n"
             "1305031098.6659 1.3563 0.6305 1.6380 0 0 0.7071067811865476 0.7071067811865476\n"
             "1305031098.6759 1 2 3 0 0 0 1\n");
  auto h = make_stage(pose_yaml("{file: groundtruth.txt, format: tum, body_frame: kinect, world_frame: mocap}"),
                      dir.path());
  EXPECT_EQ(run_all(h), 2);
  const auto& packets = h.outputs("pose");
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(packets[0].timestamp_ns(), 1305031098665900000);
  EXPECT_EQ(packets[1].timestamp_ns(), 1305031098675900000);
  const auto first = packets[0].as<RigidTransform>();
  EXPECT_LT(rotation_error(first->rotation, kQuarterTurnZ), 1e-12);
  EXPECT_EQ(first->translation, cv::Vec3d(1.3563, 0.6305, 1.6380));
  EXPECT_EQ(first->from_frame, "kinect");
  EXPECT_EQ(first->to_frame, "mocap");
  // p_world = R p_body + t
  const cv::Point3d p = first->apply({1, 0, 0});
  EXPECT_NEAR(p.x, 1.3563, 1e-12);
  EXPECT_NEAR(p.y, 1.6305, 1e-12);
  EXPECT_LT(rotation_error(packets[1].as<RigidTransform>()->rotation, cv::Matx33d::eye()), 1e-15);
  h.close();
  EXPECT_EQ(h.metrics().values.at("poses_count"), 2);
}

TEST(PoseCsv, AslRowsPutTheScalarFirstAndIgnoreLaterColumns) {
  ScratchDir dir;
  write_text(dir / "data.csv",
             "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
             "v_RS_R_x [m s^-1]\n"
             "1403715273262142976, 0.5, -1, 2, 0.7071067811865476, 0, 0, 0.7071067811865476, 9\n");
  auto h = make_stage(pose_yaml("{file: data.csv, format: asl}"), dir.path());
  EXPECT_EQ(run_all(h), 1);
  const auto& packets = h.outputs("pose");
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0].timestamp_ns(), 1403715273262142976);
  const auto pose = packets[0].as<RigidTransform>();
  EXPECT_LT(rotation_error(pose->rotation, kQuarterTurnZ), 1e-12);
  EXPECT_EQ(pose->translation, cv::Vec3d(0.5, -1, 2));
  EXPECT_EQ(pose->from_frame, "body");
  EXPECT_EQ(pose->to_frame, "world");
}

TEST(PoseCsv, SlightlyOffQuaternionsAreNormalised) {
  ScratchDir dir;
  // Norm 1.0005: within the default tolerance 1e-3; the rotation must still be orthonormal.
  write_text(dir / "gt.txt", "1 0 0 0 0.3 0.2 0.1 0.9268\n");
  auto h = make_stage(pose_yaml("{file: gt.txt}"), dir.path());
  ASSERT_TRUE(h.run_frame());
  const cv::Matx33d r = h.outputs_as<RigidTransform>("pose")[0]->rotation;
  EXPECT_LT(cv::norm(r.t() * r - cv::Matx33d::eye(), cv::NORM_INF), 1e-12);
  EXPECT_NEAR(cv::determinant(r), 1.0, 1e-12);
}

// The EuRoC ground truth of the shared micro set in both formats: first rows as written, every
// rotation a rotation.
TEST(PoseCsv, ReadsEurocGroundTruthInBothFormats) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path gt = vp_stereo_test::euroc_micro_dir() / "gt_openvins";
  auto asl = make_stage(pose_yaml("{file: \"" + (gt / "V1_01_easy.csv").string() + "\", format: asl}"), gt);
  EXPECT_EQ(run_all(asl), 2895);
  auto tum = make_stage(pose_yaml("{file: \"" + (gt / "V1_01_easy_original.txt").string() + "\"}"), gt);
  EXPECT_EQ(run_all(tum), 28712);
  // 1403715273262142976,0.878895,2.1834,0.948427,0.069433,-0.824237,-0.106942,-0.551702,...
  const auto& asl_packets = asl.outputs("pose");
  EXPECT_EQ(asl_packets[0].timestamp_ns(), 1403715273262142976);
  EXPECT_EQ(asl_packets[0].as<RigidTransform>()->translation, cv::Vec3d(0.878895, 2.1834, 0.948427));
  // 1403715274.30214 0.878612 2.142470 0.947262 -0.828459 -0.058956 -0.553641 0.060514
  const auto& tum_packets = tum.outputs("pose");
  EXPECT_EQ(tum_packets[0].timestamp_ns(), 1403715274302140000);
  EXPECT_EQ(tum_packets[0].as<RigidTransform>()->translation, cv::Vec3d(0.878612, 2.142470, 0.947262));
  for (const auto* packets : {&asl_packets, &tum_packets})
    for (const auto& p : *packets) {
      const cv::Matx33d r = p.as<RigidTransform>()->rotation;
      ASSERT_LT(cv::norm(r.t() * r - cv::Matx33d::eye(), cv::NORM_INF), 1e-12);
    }
  // The two are estimates of one trajectory: where the 200 Hz truth has a row within 2.5 ms of the
  // first camera-rate row it covers, their positions agree to a few centimetres (vicon2gt re-estimates).
  size_t j = 0;
  int compared = 0;
  for (const auto& a : asl_packets) {
    while (j + 1 < tum_packets.size() && tum_packets[j + 1].timestamp_ns() <= a.timestamp_ns()) ++j;
    size_t nearest = j;  // the last row at or before, or the next one
    if (j + 1 < tum_packets.size() && std::llabs(tum_packets[j + 1].timestamp_ns() - a.timestamp_ns()) <
                                          std::llabs(tum_packets[j].timestamp_ns() - a.timestamp_ns()))
      nearest = j + 1;
    if (std::llabs(tum_packets[nearest].timestamp_ns() - a.timestamp_ns()) > 2'500'000) continue;
    EXPECT_LT(cv::norm(a.as<RigidTransform>()->translation - tum_packets[nearest].as<RigidTransform>()->translation),
              0.05);
    if (++compared == 100) break;
  }
  EXPECT_EQ(compared, 100);
}

TEST(PoseCsv, BadRowsNameFileAndLine) {
  struct Case {
    const char* name;
    const char* format;
    const char* second_row;
    const char* expected;
  };
  const Case cases[] = {
      {"tum fields", "tum", "2 0 0 0 0 0 1", "expected 8 fields (timestamp tx ty tz qx qy qz qw), got 7"},
      {"asl fields", "asl", "2,0,0,0,1,0,0", "expected at least 8 fields"},
      {"non-unit", "tum", "2 0 0 0 0 0 0.5 0.5", "has norm 0.707107, not 1 within quaternion_tolerance"},
      {"asl order", "asl", "2,0,0,0,0,0,0,0.9", "has norm 0.9"},
      {"number", "tum", "2 0 0 x 0 0 0 1", "position 'x' (column 3) is not a finite number"},
      {"time", "tum", "1 0 0 0 0 0 0 1", "timestamp 1.000000000 s repeats that of line 1"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ScratchDir dir;
    const std::string first = std::string(c.format) == "tum" ? "1 0 0 0 0 0 0 1\n" : "1000000000,0,0,0,1,0,0,0\n";
    std::string second = c.second_row;
    if (std::string(c.format) == "asl") second.replace(0, 1, "2000000000");
    if (std::string(c.name) == "time") second = "1 0 0 0 0 0 0 1";
    write_text(dir / "poses.txt", first + second + "\n");
    auto h = make_stage(pose_yaml(std::string("{file: poses.txt, format: ") + c.format + "}"), dir.path());
    EXPECT_TRUE(h.run_frame());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find((dir / "poses.txt").string() + ":2: "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(PoseCsv, MissingFileAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage(pose_yaml("{file: none.txt}"), dir.path());
  const std::string missing = error_of([&] { h.run_frame(); });
  EXPECT_NE(missing.find((dir / "none.txt").string() + "' does not exist"), std::string::npos) << missing;
  write_text(dir / "gt.txt", "1 0 0 0 0 0 0 1\n");
  for (const char* params : {"{file: gt.txt, format: kitti}", "{file: gt.txt, quaternion_tolerance: -0.1}",
                             "{file: gt.txt, world_frame: \"\"}"}) {
    SCOPED_TRACE(params);
    const std::string message = error_of([&] { make_stage(pose_yaml(params), dir.path()); });
    const std::string key = std::string(params).find("format") != std::string::npos ? "format"
                            : std::string(params).find("tolerance") != std::string::npos ? "quaternion_tolerance"
                                                                                         : "world_frame";
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
}

}  // namespace
