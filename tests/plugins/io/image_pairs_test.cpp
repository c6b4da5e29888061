// io.image_pairs through the one-stage harness: pairing by the key in the file names, and the
// refusals that keep a missing or extra file from shifting every later pair.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

// A 4x3 gray PNG whose every pixel is `value`: the value identifies the file after reading.
void write_marker_png(const fs::path& file, int value) {
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(value))));
}

std::string pairs_yaml(const ScratchDir& dir, const std::string& left, const std::string& right,
                       const std::string& more = "") {
  return "stage: io.image_pairs\nparams: {left: \"" + dir.str() + "/" + left + "\", right: \"" + dir.str() + "/" +
         right + "\"" + more + "}\n";
}

std::vector<std::pair<int, int>> markers(visionpipe::testing::StageHarness& h) {
  while (h.run_frame()) {
  }
  const auto left = h.outputs_as<Image>("left");
  const auto right = h.outputs_as<Image>("right");
  EXPECT_EQ(left.size(), right.size());
  std::vector<std::pair<int, int>> out;
  for (size_t i = 0; i < left.size() && i < right.size(); ++i)
    out.emplace_back(left[i]->mat.at<uchar>(0, 0), right[i]->mat.at<uchar>(0, 0));
  return out;
}

TEST(ImagePairs, PairsByTheKeyInTheNamesInNaturalOrder) {
  ScratchDir dir;
  for (int k : {10, 2, 1}) {
    write_marker_png(dir / cv::format("left%d.png", k), k);
    write_marker_png(dir / cv::format("right%d.png", k), 100 + k);
  }
  auto h = make_stage(pairs_yaml(dir, "left*.png", "right*.png"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<std::pair<int, int>>{{1, 101}, {2, 102}, {10, 110}}));
  EXPECT_EQ(h.outputs_as<Image>("left").at(0)->camera, "left");
  EXPECT_EQ(h.outputs_as<Image>("right").at(0)->camera, "right");
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 3);
}

TEST(ImagePairs, EqualStemsInTwoFoldersAndAKeyGroup) {
  ScratchDir dir;
  fs::create_directories(dir / "cam0");
  fs::create_directories(dir / "cam1");
  for (int k : {3, 4}) {
    write_marker_png(dir / "cam0" / cv::format("%04d.png", k), k);
    write_marker_png(dir / "cam1" / cv::format("%04d.png", k), 100 + k);
  }
  auto h = make_stage(pairs_yaml(dir, "cam0/*.png", "cam1/*.png"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<std::pair<int, int>>{{3, 103}, {4, 104}}));
  // cam1_0003 / cam2_0003: the group takes the view number, not the camera number.
  write_marker_png(dir / "cam1_0007.png", 7);
  write_marker_png(dir / "cam2_0007.png", 107);
  auto g = make_stage(pairs_yaml(dir, "cam1_*.png", "cam2_*.png", ", pair_key: \"_(\\\\d+)$\""), dir.path());
  EXPECT_EQ(markers(g), (std::vector<std::pair<int, int>>{{7, 107}}));
}

// The case: the right list shifted by one image used to run and calibrate garbage.
TEST(ImagePairs, AFileWithoutPartnerIsRefusedNamingIt) {
  ScratchDir dir;
  for (int k : {1, 2, 3}) write_marker_png(dir / cv::format("left%02d.png", k), k);
  for (int k : {2, 3, 4}) write_marker_png(dir / cv::format("right%02d.png", k), k);
  std::string message = error_of([&] {
    auto h = make_stage(pairs_yaml(dir, "left*.png", "right*.png"), dir.path());
    h.run_frame();
  });
  EXPECT_NE(message.find("right04.png' (pair key '04') has no left partner"), std::string::npos) << message;
  EXPECT_NE(message.find("3 left, 3 right"), std::string::npos) << message;
  fs::remove(dir / "right04.png");
  message = error_of([&] {
    auto h = make_stage(pairs_yaml(dir, "left*.png", "right*.png"), dir.path());
    h.run_frame();
  });
  EXPECT_NE(message.find("left01.png' (pair key '01') has no right partner"), std::string::npos) << message;
  EXPECT_NE(message.find("3 left, 2 right"), std::string::npos) << message;
}

TEST(ImagePairs, NamesWithoutAKeyOrWithOneKeyTwiceAreRefused) {
  ScratchDir dir;
  write_marker_png(dir / "left.png", 1);
  write_marker_png(dir / "right.png", 1);
  std::string message = error_of([&] {
    auto h = make_stage(pairs_yaml(dir, "left*.png", "right*.png"), dir.path());
    h.run_frame();
  });
  EXPECT_NE(message.find("left.png': pair_key"), std::string::npos) << message;
  EXPECT_NE(message.find("does not match"), std::string::npos) << message;
  fs::remove(dir / "left.png");
  write_marker_png(dir / "left_a1.png", 1);
  write_marker_png(dir / "left_b1.png", 1);
  message = error_of([&] {
    auto h = make_stage(pairs_yaml(dir, "left_*.png", "right*.png"), dir.path());
    h.run_frame();
  });
  EXPECT_NE(message.find("share the pair key '1'"), std::string::npos) << message;
  message = error_of([&] { make_stage(pairs_yaml(dir, "left*.png", "right*.png", ", pair_key: \"(\""), dir.path()); });
  EXPECT_NE(message.find("pair_key"), std::string::npos) << message;
  EXPECT_NE(message.find("not a valid regular expression"), std::string::npos) << message;
  message = error_of([&] {
    auto h = make_stage(pairs_yaml(dir, "none*.png", "right*.png"), dir.path());
    h.run_frame();
  });
  EXPECT_NE(message.find("matches no file"), std::string::npos) << message;
}

}  // namespace
