// Scene files: what parses, and every user mistake gets "<file>:<line>:<column>: <what>".
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <unistd.h>

#include <visionpipe/error.hpp>

#include "scene.hpp"
#include "sim_test_util.hpp"

namespace {

using visionpipe::sim::parse_scene;
using visionpipe::sim::Scene;

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "bad.yaml");
  } catch (const visionpipe::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return {};
}

const std::string kCamera =
    "rig:\n"
    "  cameras:\n"
    "    - {name: c, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n";

struct BadScene {
  const char* what;
  std::string yaml;
  const char* location;  // file:line:column expected at the start
  const char* message;   // a part of the message
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.what; }

class BadScenes : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadScenes, NameFileLineAndProblem) {
  const BadScene& c = GetParam();
  const std::string message = error_of(c.yaml);
  EXPECT_EQ(message.rfind(c.location, 0), 0u) << message;
  EXPECT_NE(message.find(c.message), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    SceneFile, BadScenes,
    ::testing::Values(
        BadScene{"unknown object type",
                 kCamera + "objects:\n  - name: hat\n    type: cone\n    radius: 1\n",
                 "bad.yaml:6:11:", "unknown object type 'cone' for object 'hat' (expected plane, box, sphere or cylinder)"},
        BadScene{"camera without intrinsics",
                 "rig:\n  cameras:\n    - name: left\n      pose: {position: [0, 0, 0]}\n",
                 "bad.yaml:3:7:", "camera 'left' has no intrinsics"},
        BadScene{"incomplete intrinsics",
                 "rig:\n  cameras:\n    - name: left\n      intrinsics: {fx: 100, fy: 100, cx: 1, width: 4, height: 4}\n",
                 "bad.yaml:4:19:", "needs 'cy'"},
        BadScene{"negative radius",
                 kCamera + "objects:\n  - name: ball\n    type: sphere\n    radius: -0.02\n",
                 "bad.yaml:7:13:", "object 'ball'.radius must be positive, got -0.02"},
        BadScene{"unknown key with a suggestion",
                 kCamera + "objects:\n  - {name: ball, type: sphere, radius: 1, materail: {color: red}}\n",
                 "bad.yaml:5:43:", "unknown key 'materail' in object 'ball' (did you mean 'material'?)"},
        BadScene{"YAML syntax",
                 kCamera + "objects: [\n", "bad.yaml:5:", "YAML syntax error"},
        BadScene{"no rig", "objects: []\n", "bad.yaml:1:1:", "needs a 'rig'"},
        BadScene{"mount on a later object",
                 kCamera + "objects:\n  - {name: a, type: sphere, radius: 1, mount: b}\n  - {name: b, type: sphere, radius: 1}\n",
                 "bad.yaml:5:47:", "'b' is not world, body or an object declared earlier"},
        BadScene{"unknown trajectory",
                 kCamera + "objects:\n  - {name: a, type: sphere, radius: 1, trajectory: {type: spiral}}\n",
                 "bad.yaml:5:59:", "unknown trajectory type 'spiral'"},
        BadScene{"colour out of range",
                 kCamera + "objects:\n  - {name: a, type: sphere, radius: 1, material: {color: [300, 0, 0]}}\n",
                 "bad.yaml:5:59:", "components must be in 0..255"},
        BadScene{"not rectified",
                 "rig:\n  cameras:\n"
                 "    - {name: l, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
                 "    - {name: r, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0], yaw_deg: 5}}\n"
                 "  stereo_pairs: [{left: l, right: r}]\n",
                 "bad.yaml:5:18:", "is not a rectified pair: the cameras are not parallel"},
        BadScene{"pair swapped",
                 "rig:\n  cameras:\n"
                 "    - {name: l, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
                 "    - {name: r, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0]}}\n"
                 "  stereo_pairs: [{left: r, right: l}]\n",
                 "bad.yaml:5:18:", "the right camera is not to the right of the left one"},
        BadScene{"unknown lens model",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fishey, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n",
                 "bad.yaml:3:24:", "camera 'l'.model is 'fishey'; expected pinhole (Brown-Conrady `distortion`) or fisheye"},
        BadScene{"fisheye coefficients on a pinhole",
                 "rig:\n  cameras:\n"
                 "    - {name: l, fisheye: {k1: 0.01}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n",
                 "bad.yaml:3:26:", "camera 'l'.fisheye needs model: fisheye"},
        BadScene{"Brown-Conrady terms on a fisheye",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fisheye, distortion: {k1: 0.01}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n",
                 "bad.yaml:3:45:", "camera 'l' is a fisheye: its lens is `fisheye: {k1, k2, k3, k4}`, not `distortion`"},
        BadScene{"unknown fisheye key",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fisheye, fisheye: {k1: 0.01, p1: 0.001}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n",
                 "bad.yaml:3:53:", "unknown key 'p1' in camera 'l'.fisheye"},
        BadScene{"fisheye coefficient out of range",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fisheye, fisheye: {k2: 3}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n",
                 "bad.yaml:3:", "k2"},
        BadScene{"fisheye paired with a pinhole",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fisheye, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
                 "    - {name: r, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0]}}\n"
                 "  stereo_pairs: [{left: l, right: r}]\n",
                 "bad.yaml:5:18:", "is not a rectified pair: one camera is a fisheye, the other a pinhole"},
        BadScene{"fisheyes with different lenses",
                 "rig:\n  cameras:\n"
                 "    - {name: l, model: fisheye, fisheye: {k1: 0.01}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
                 "    - {name: r, model: fisheye, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0]}}\n"
                 "  stereo_pairs: [{left: l, right: r}]\n",
                 "bad.yaml:5:18:", "the fisheyes' k1..k4 differ"},
        // No camera limit any more (sim.scene's ports are arrays): a ninth camera is checked like any.
        BadScene{"ninth camera without intrinsics",
                 "rig:\n  cameras: [{name: a}, {name: b}, {name: c}, {name: d}, {name: e}, {name: f}, {name: g}, {name: h}, {name: i}]\n",
                 "bad.yaml:2:13:", "intrinsics"}),
    [](const ::testing::TestParamInfo<BadScene>& info) {
      std::string name = info.param.what;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name;
    });

TEST(SceneFile, MissingFileIsNamed) {
  try {
    visionpipe::sim::load_scene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const visionpipe::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open scene file '/nonexistent/scene.yaml'"), std::string::npos);
  }
}

TEST(SceneFile, ParsesPosesTrajectoriesAndDefaults) {
  const Scene s = parse_scene(sim_test::stereo_rig() +
                                  "fps: 20\nframes: 7\n"
                                  "objects:\n"
                                  "  - {name: floor, type: plane}\n"
                                  "  - name: ball\n"
                                  "    type: sphere\n"
                                  "    radius: 0.5\n"
                                  "    trajectory: {type: circle, center: [1, 2, 3], radius: 2, turns: 1, start_deg: 90}\n",
                              "ok.yaml");
  ASSERT_EQ(s.cameras.size(), 2u);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_NEAR(s.pairs[0].baseline, 0.1, 1e-15);
  EXPECT_FALSE(s.objects[0].target) << "planes are not targets by default";
  EXPECT_TRUE(s.objects[1].target);
  // Circle: a full turn over the scene's 7 frames at 20 fps, starting at 90 deg.
  const auto p0 = visionpipe::sim::evaluate(s.objects[1].trajectory, 0, s.fps, s.seed);
  EXPECT_NEAR(p0.translation.x, 1.0, 1e-12);
  EXPECT_NEAR(p0.translation.y, 4.0, 1e-12);
  EXPECT_NEAR(p0.translation.z, 3.0, 1e-12);
  const auto p7 = visionpipe::sim::evaluate(s.objects[1].trajectory, 7, s.fps, s.seed);
  EXPECT_NEAR(p7.translation.y, 4.0, 1e-12) << "back at the start after `frames` frames";
  const auto p1 = visionpipe::sim::evaluate(s.objects[1].trajectory, 1.75, s.fps, s.seed);
  EXPECT_NEAR(p1.translation.x, -1.0, 1e-12) << "a quarter turn later: at 180 deg";
}

TEST(SceneFile, FisheyeCamerasAndTheirPair) {
  const Scene s = parse_scene(
      "rig:\n  cameras:\n"
      "    - {name: l, model: fisheye, fisheye: {k1: 0.01, k2: -0.002, k3: 0.0003, k4: -0.00004}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
      "    - {name: r, model: fisheye, fisheye: {k1: 0.01, k2: -0.002, k3: 0.0003, k4: -0.00004}, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0]}}\n"
      "  stereo_pairs: [{left: l, right: r}]\n",
      "ok.yaml");
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_EQ(s.cameras[0].model.lens, visionpipe::sim::Lens::kFisheye);
  EXPECT_EQ(s.cameras[0].model.fisheye, (visionpipe::sim::FisheyeDistortion{0.01, -0.002, 0.0003, -0.00004}));
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_TRUE(s.pairs[0].fisheye) << "a fisheye pair gives no disparity truth";
  EXPECT_NEAR(s.pairs[0].baseline, 0.1, 1e-15);
  // The shipped rig parses, every camera a fisheye.
  const Scene rig = visionpipe::sim::load_scene(std::string(VISIONPIPE_SOURCE_DIR) + "/share/scenes/panoramic_robot_fisheye.yaml");
  ASSERT_EQ(rig.cameras.size(), 8u);
  for (const auto& c : rig.cameras) EXPECT_EQ(c.model.lens, visionpipe::sim::Lens::kFisheye) << c.name;
  EXPECT_EQ(rig.pairs.size(), 4u);
}

TEST(SceneFile, WaypointsRandomSequenceAndWobble) {
  const Scene s = parse_scene(sim_test::stereo_rig() +
                                  "fps: 10\n"
                                  "objects:\n"
                                  "  - name: w\n"
                                  "    type: sphere\n"
                                  "    radius: 0.1\n"
                                  "    trajectory:\n"
                                  "      type: waypoints\n"
                                  "      points: [{t: 0, position: [0, 0, 0], yaw_deg: 0}, {t: 2, position: [2, 0, 0], yaw_deg: 90}]\n"
                                  "  - name: s\n"
                                  "    type: sphere\n"
                                  "    radius: 0.1\n"
                                  "    trajectory:\n"
                                  "      type: sequence\n"
                                  "      segments:\n"
                                  "        - {frames: 3, pose: {position: [5, 5, 5]}}\n"
                                  "        - {frames: 4, trajectory: {type: random, min: [0, 0, 1], max: [1, 1, 1], seed: 3}}\n"
                                  "      wobble: {roll_deg: 2, period_s: 4}\n",
                              "ok.yaml");
  using visionpipe::sim::evaluate;
  const auto mid = evaluate(s.objects[0].trajectory, 10, s.fps, 1);  // t = 1 s, halfway
  EXPECT_NEAR(mid.translation.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.rotation.m[3], std::sin(M_PI / 4), 1e-12) << "yaw 45 deg halfway";
  const auto late = evaluate(s.objects[0].trajectory, 50, s.fps, 1);
  EXPECT_NEAR(late.translation.x, 2.0, 1e-12) << "holds the last waypoint";
  const auto seg0 = evaluate(s.objects[1].trajectory, 2, s.fps, 1);
  EXPECT_EQ(seg0.translation, (visionpipe::sim::Vec3{5, 5, 5}));
  for (int f = 3; f < 12; ++f) {
    const auto p = evaluate(s.objects[1].trajectory, f, s.fps, 1);
    EXPECT_GE(p.translation.x, 0.0);
    EXPECT_LE(p.translation.x, 1.0);
    EXPECT_EQ(p.translation.z, 1.0);
  }
  const auto a = evaluate(s.objects[1].trajectory, 4, s.fps, 1);
  const auto b = evaluate(s.objects[1].trajectory, 5, s.fps, 1);
  const auto a_again = evaluate(s.objects[1].trajectory, 4, s.fps, 1);
  const auto other_seed = evaluate(s.objects[1].trajectory, 4, s.fps, 2);
  EXPECT_NE(a.translation, b.translation) << "a new draw every frame";
  EXPECT_EQ(a.translation, a_again.translation) << "draws depend on (seed, frame) only";
  EXPECT_NE(a.translation, other_seed.translation);
  // Wobble: roll 2 deg * sin(2 pi t / 4): at t = 1 s the roll is 2 deg.
  const auto w = evaluate(s.objects[1].trajectory, 10, s.fps, 1);
  EXPECT_NEAR(std::atan2(w.rotation.m[7], w.rotation.m[8]), 2.0 * M_PI / 180.0, 1e-9);
}

}  // namespace

// --- rig files --------------------------------------------------------------------------------

struct RigFolder {
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              ("vp-rig-test-" + std::to_string(::getpid()) + "-" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  RigFolder() { std::filesystem::create_directories(dir); }
  ~RigFolder() { std::filesystem::remove_all(dir); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

const std::string kTwoCameraRig =
    "name: test-rig\n"
    "rig:\n"
    "  cameras:\n"
    "    - {name: l, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
    "    - {name: r, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.12, 0]}}\n"
    "  stereo_pairs: [{left: l, right: r}]\n";

TEST(SceneFile, RigFromARigFileWithTheScenesBodyPose) {
  RigFolder folder;
  folder.write("rig.yaml", kTwoCameraRig);
  const Scene scene = parse_scene("rig: {file: rig.yaml, pose: {position: [0, 0, 0.5]}}\n", folder.dir / "scene.yaml");
  ASSERT_EQ(scene.cameras.size(), 2u);
  EXPECT_EQ(scene.cameras[1].name, "r");
  ASSERT_EQ(scene.pairs.size(), 1u);
  EXPECT_NEAR(scene.pairs[0].baseline, 0.12, 1e-12);
  EXPECT_EQ(scene.rig_file, folder.dir / "rig.yaml");
  EXPECT_EQ(scene.cameras[0].line, 4) << "the camera's line in the rig file";
  // The shipped panoramic scene and its rig: eight cameras, four pairs 0.1 m wide.
  const Scene panoramic = visionpipe::sim::load_scene("share/scenes/panoramic_robot.yaml");
  EXPECT_EQ(panoramic.cameras.size(), 8u);
  ASSERT_EQ(panoramic.pairs.size(), 4u);
  for (const auto& pair : panoramic.pairs) EXPECT_NEAR(pair.baseline, 0.1, 1e-9);
  EXPECT_EQ(panoramic.rig_file.filename(), "panoramic.yaml");
}

TEST(SceneFile, RigFileErrorsNameTheRigFilesLines) {
  RigFolder folder;
  struct Case {
    std::string rig;
    std::string location;
    std::string message;
  };
  const Case cases[] = {
      {kTwoCameraRig.substr(0, kTwoCameraRig.find("  stereo_pairs")) + "  stereo_pairs:\n    - {left: l, right: x}\n",
       "rig.yaml:7:", "no camera named 'x'"},
      {"rig:\n  cameras:\n    - {name: l, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}\n"
       "    - {name: l, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}\n",
       "rig.yaml:4:", "duplicate camera name 'l'"},
      {"rig:\n  pose: {position: [0, 0, 1]}\n  cameras: []\n", "rig.yaml:2:", "unknown key 'pose'"},
      {"cameras: []\n", "rig.yaml:1:", "unknown key 'cameras' in the rig file"},
      {"rig: [\n", "rig.yaml:", "YAML syntax error"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.rig);
    folder.write("rig.yaml", c.rig);
    std::string message;
    try {
      parse_scene("rig: {file: rig.yaml}\n", folder.dir / "scene.yaml");
      ADD_FAILURE() << "no error";
    } catch (const visionpipe::Error& e) {
      message = e.what();
    }
    EXPECT_EQ(message.rfind((folder.dir / c.location).string(), 0), 0u) << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
  std::string message;
  try {
    parse_scene("name: s\nrig: {file: absent.yaml}\n", folder.dir / "scene.yaml");
  } catch (const visionpipe::Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message.rfind((folder.dir / "scene.yaml:2:").string(), 0), 0u) << message;
  EXPECT_NE(message.find("rig file '" + (folder.dir / "absent.yaml").string() + "' does not exist"), std::string::npos)
      << message;
}
