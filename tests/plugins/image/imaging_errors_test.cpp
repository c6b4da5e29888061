// image.noise, image.blur and image.photometric through the one-stage harness: each does to an
// image what its contract says, measured on the output.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::Metrics;
using visionpipe::Packet;

std::string stage_yaml(const std::string& stage, const std::string& params) {
  return "stage: " + stage + "\nparams: " + params + "\n";
}

// The images a stage makes of `inputs` (one frame each); the harness stays alive while they are used.
struct Frames {
  Frames(const std::string& stage, const std::string& params, const std::vector<Image>& inputs)
      : harness(make_stage(stage_yaml(stage, params), dir.path())) {
    for (const Image& in : inputs) {
      harness.push("image", in);
      harness.run_frame();
    }
  }
  std::shared_ptr<const Image> out(size_t k) const { return harness.outputs_as<Image>("image").at(k); }
  Metrics close_metrics() {
    harness.close();
    return harness.metrics();
  }
  ScratchDir dir;
  visionpipe::testing::StageHarness harness;
};

double stddev_of_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::subtract(a, b, d, cv::noArray(), CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(d.reshape(1), mean, sd);
  return sd[0];
}

// --- image.noise ---------------------------------------------------------------------------------

// 200 x 200 samples: the standard deviation's own sampling error is sigma / sqrt(2 N) = 0.35 %;
// rounding to integers adds 1/12 DN² (4.0104 for sigma 4). The bound, 0.05 DN, is ~3 of those errors.
TEST(Noise, GaussianReadNoiseHasTheRequestedSigma) {
  const cv::Mat flat(200, 200, CV_8UC1, cv::Scalar(128));
  Frames f("image.noise", "{sigma_dn: 4}", {Image{flat, "left"}});
  EXPECT_NEAR(stddev_of_difference(f.out(0)->mat, flat), std::sqrt(16 + 1.0 / 12), 0.05);
  EXPECT_EQ(f.out(0)->camera, "left");
  const Metrics m = f.close_metrics();
  EXPECT_NEAR(m.values.at("measured_sigma_dn"), std::sqrt(16 + 1.0 / 12), 0.05);
  EXPECT_EQ(m.values.at("clipped_pct"), 0.0);
}

// Shot noise: at full_well_e 255 a grey level of 10 holds 10 electrons (the exact Poisson branch),
// at full_well_e 2550 a level of 100 holds 1000 (the normal approximation): variance = mean in
// electrons, i.e. sigma = sqrt(10) = 3.16 DN and sqrt(1000) / 10 = 3.16 DN. Means stay put.
TEST(Noise, ShotNoiseIsPoisson) {
  for (const auto& [level, full_well] : {std::pair{10, 255}, std::pair{100, 2550}}) {
    SCOPED_TRACE(level);
    const cv::Mat flat(200, 200, CV_8UC1, cv::Scalar(level));
    Frames f("image.noise", "{full_well_e: " + std::to_string(full_well) + "}", {Image{flat, "left"}});
    cv::Scalar mean, sd;
    cv::meanStdDev(f.out(0)->mat, mean, sd);
    EXPECT_NEAR(mean[0], level, 0.05);
    EXPECT_NEAR(sd[0], std::sqrt(10.0), 0.05);
  }
}

// One seed gives the same noise again for the same camera and frame, and other noise for another
// camera, frame or seed (so a pair's two views are not correlated).
TEST(Noise, NoiseIsSeededByCameraAndFrame) {
  const cv::Mat flat(64, 64, CV_8UC3, cv::Scalar(100, 120, 140));
  Frames a("image.noise", "{sigma_dn: 3, seed: 5}", {Image{flat, "left"}, Image{flat, "left"}});
  Frames again("image.noise", "{sigma_dn: 3, seed: 5}", {Image{flat, "left"}});
  Frames right("image.noise", "{sigma_dn: 3, seed: 5}", {Image{flat, "right"}});
  Frames other_seed("image.noise", "{sigma_dn: 3, seed: 6}", {Image{flat, "left"}});
  const auto same = [](const cv::Mat& x, const cv::Mat& y) { return cv::norm(x, y, cv::NORM_INF) == 0; };
  EXPECT_TRUE(same(a.out(0)->mat, again.out(0)->mat));
  EXPECT_FALSE(same(a.out(0)->mat, a.out(1)->mat)) << "frames 0 and 1 got the same noise";
  EXPECT_FALSE(same(a.out(0)->mat, right.out(0)->mat)) << "two cameras got the same noise";
  EXPECT_FALSE(same(a.out(0)->mat, other_seed.out(0)->mat));
  EXPECT_EQ(a.out(0)->mat.type(), CV_8UC3);
}

TEST(Noise, ClippingIsCountedAndOtherTypesKeepTheirRange) {
  Frames bright("image.noise", "{sigma_dn: 10}", {Image{cv::Mat(100, 100, CV_8UC1, cv::Scalar(254)), "c"}});
  // A sample is clipped when 254 + n rounds above 255, n >= 1.5: P(N(0, 10) > 1.5) = 44.04 %; over
  // 10 000 samples the share's sampling error is 0.5 points, the bound 3 of those.
  EXPECT_NEAR(bright.close_metrics().values.at("clipped_pct"), 44.04, 1.5);
  Frames wide("image.noise", "{sigma_dn: 50}", {Image{cv::Mat(100, 100, CV_16UC1, cv::Scalar(30000)), "c"}});
  EXPECT_EQ(wide.out(0)->mat.type(), CV_16UC1);
  EXPECT_NEAR(stddev_of_difference(wide.out(0)->mat, cv::Mat(100, 100, CV_16UC1, cv::Scalar(30000))), 50, 1.5);
  Frames unit("image.noise", "{sigma_dn: 0.01}", {Image{cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.5)), "c"}});
  EXPECT_EQ(unit.out(0)->mat.type(), CV_32FC1);
  EXPECT_NEAR(stddev_of_difference(unit.out(0)->mat, cv::Mat(100, 100, CV_32FC1, cv::Scalar(0.5))), 0.01, 0.0005);
}

TEST(Noise, NeutralSettingsPassTheSamePacketAndBadInputIsNamed) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.noise", "{}"), dir.path());
  const Packet in = Packet::make(Image{cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)), "c"});
  h.push("image", in);
  h.run_frame();
  EXPECT_EQ(h.outputs("image").at(0).payload_address(), in.payload_address());
  auto bad = make_stage(stage_yaml("image.noise", "{sigma_dn: 1}"), dir.path());
  bad.push("image", Image{cv::Mat(4, 4, CV_16SC1), "c"});
  const std::string message = error_of([&] { bad.run_frame(); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("8-bit, 16-bit or float"), std::string::npos) << message;
}

// --- image.blur ----------------------------------------------------------------------------------

// The second moments of a kernel: what each blur spreads a point into.
cv::Vec3d moments(const cv::Mat& k) {
  double xx = 0, yy = 0, sum = 0;
  const double cx = (k.cols - 1) / 2.0, cy = (k.rows - 1) / 2.0;
  for (int y = 0; y < k.rows; ++y)
    for (int x = 0; x < k.cols; ++x) {
      const double w = k.at<float>(y, x);
      xx += w * (x - cx) * (x - cx);
      yy += w * (y - cy) * (y - cy);
      sum += w;
    }
  return {xx, yy, sum};
}

// Blurring a single bright pixel draws the kernel; its moments are the model's: a Gaussian σ² per
// axis, a disk of radius r r²/4, a streak of length L L²/12 along it (pixel sampling adds up to
// 1/12 px², hence the bounds).
TEST(Blur, EachKindSpreadsAPointAsItsModelSays) {
  cv::Mat point(41, 41, CV_32FC1, cv::Scalar(0));
  point.at<float>(20, 20) = 1.0f;
  const auto spread = [&](const std::string& params) {
    Frames f("image.blur", params, {Image{point, "c"}});
    return moments(f.out(0)->mat(cv::Rect(5, 5, 31, 31)));
  };
  const cv::Vec3d gaussian = spread("{kind: gaussian, size_px: 2}");
  EXPECT_NEAR(gaussian[0], 4.0, 0.05);
  EXPECT_NEAR(gaussian[1], 4.0, 0.05);
  EXPECT_NEAR(gaussian[2], 1.0, 1e-4);
  const cv::Vec3d disk = spread("{kind: defocus, size_px: 6}");
  EXPECT_NEAR(disk[0], 36.0 / 4, 0.15);
  EXPECT_NEAR(disk[1], 36.0 / 4, 0.15);
  EXPECT_NEAR(disk[2], 1.0, 1e-4);
  const cv::Vec3d along_x = spread("{kind: motion, size_px: 12}");
  EXPECT_NEAR(along_x[0], 144.0 / 12, 0.2);
  EXPECT_LT(along_x[1], 0.1);
  const cv::Vec3d along_y = spread("{kind: motion, size_px: 12, angle_deg: 90}");
  EXPECT_LT(along_y[0], 0.1);
  EXPECT_NEAR(along_y[1], 144.0 / 12, 0.2);
}

TEST(Blur, BrightnessIsKeptAndSizeZeroPassesTheSamePacket) {
  cv::Mat texture(60, 80, CV_8UC3);
  cv::RNG(3).fill(texture, cv::RNG::UNIFORM, 0, 256);
  Frames f("image.blur", "{kind: defocus, size_px: 3}", {Image{texture, "c"}});
  EXPECT_EQ(f.out(0)->mat.type(), CV_8UC3);
  // Reflected borders and rounding keep the mean within half a grey level.
  EXPECT_NEAR(cv::mean(f.out(0)->mat)[0], cv::mean(texture)[0], 0.5);
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.blur", "{kind: motion, size_px: 0}"), dir.path());
  const Packet in = Packet::make(Image{texture, "c"});
  h.push("image", in);
  h.run_frame();
  EXPECT_EQ(h.outputs("image").at(0).payload_address(), in.payload_address());
}

// --- image.photometric ---------------------------------------------------------------------------

TEST(Photometric, GainGammaOffsetAndVignettingAsTheFormulaSays) {
  const cv::Mat flat(101, 101, CV_8UC1, cv::Scalar(128));
  Frames gain("image.photometric", "{gain: 0.5}", {Image{flat, "right"}});
  EXPECT_EQ(gain.out(0)->mat.at<uchar>(50, 50), 64);
  EXPECT_EQ(gain.out(0)->camera, "right");
  Frames gamma("image.photometric", "{gamma: 2, offset_dn: 10}", {Image{flat, "c"}});
  EXPECT_EQ(gamma.out(0)->mat.at<uchar>(0, 0), static_cast<int>(std::lround(10 + 255 * std::pow(128 / 255.0, 2))));
  Frames vignette("image.photometric", "{vignetting: 0.5}", {Image{flat, "c"}});
  EXPECT_EQ(vignette.out(0)->mat.at<uchar>(50, 50), 128);  // the centre keeps its light
  EXPECT_EQ(vignette.out(0)->mat.at<uchar>(0, 0), 64);     // a corner loses half
  EXPECT_EQ(vignette.out(0)->mat.at<uchar>(0, 50), 96);    // an edge's middle (r² = 1/2) a quarter
  Frames clip("image.photometric", "{gain: 4}", {Image{flat, "c"}});
  EXPECT_EQ(clip.out(0)->mat.at<uchar>(3, 3), 255);
  EXPECT_NEAR(clip.close_metrics().values.at("clipped_pct"), 100.0, 1e-9);
}

// Neutral settings change nothing: the same packet goes on (the centre alone moves no light).
TEST(Photometric, NeutralSettingsAreTheIdentity) {
  cv::Mat texture(40, 60, CV_8UC3);
  cv::randu(texture, 0, 256);
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.photometric", "{gain: 1, gamma: 1, offset_dn: 0, vignetting: 0, "
                                                      "vignetting_centre: [0.2, 0.9]}"),
                      dir.path());
  const Packet in = Packet::make(Image{texture, "right"});
  h.push("image", in);
  h.run_frame();
  EXPECT_EQ(h.outputs("image").at(0).payload_address(), in.payload_address());
  EXPECT_EQ(cv::norm(h.outputs_as<Image>("image").at(0)->mat, texture, cv::NORM_INF), 0.0);
  h.close();
  EXPECT_EQ(h.metrics().values.at("clipped_pct"), 0.0);
}

// gain before the response, then gamma: 255 (gain in / 255)^gamma, every channel alike.
TEST(Photometric, GainThenGammaGiveTheFormulasValues) {
  const cv::Mat levels = (cv::Mat_<cv::Vec3b>(1, 3) << cv::Vec3b(0, 32, 64), cv::Vec3b(100, 127, 128),
                          cv::Vec3b(200, 250, 255));
  Frames f("image.photometric", "{gain: 2, gamma: 0.5}", {Image{levels, "right"}});
  const cv::Mat& out = f.out(0)->mat;
  ASSERT_EQ(out.type(), CV_8UC3);
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 3; ++c) {
      const int in = levels.at<cv::Vec3b>(0, x)[c];
      const double expected = std::min(255.0, std::round(255 * std::sqrt(2.0 * in / 255.0)));
      EXPECT_EQ(out.at<cv::Vec3b>(0, x)[c], expected) << "input " << in;
    }
  // By hand: 32 -> 255 sqrt(64 / 255) = 127.75 -> 128; 128 -> 255.4995 -> 255, still in range.
  EXPECT_EQ(out.at<cv::Vec3b>(0, 0)[1], 128);
  EXPECT_EQ(out.at<cv::Vec3b>(0, 1)[2], 255);
  // Clipped: the samples that round above 255, 200, 250 and 255: 3 of 9.
  EXPECT_NEAR(f.close_metrics().values.at("clipped_pct"), 100.0 * 3 / 9, 1e-9);
}

// The centre moved to the top-left corner: that corner keeps its light, the opposite (farthest)
// corner loses exactly `vignetting` of it, the other two corners (r² = 1/2 of the farthest) half
// as much; with gamma the loss is raised to it as well: (1 - vignetting)^gamma.
TEST(Photometric, VignettingDarkensTheFarthestCornerByTheStatedFactor) {
  const cv::Mat flat(101, 201, CV_8UC1, cv::Scalar(200));
  Frames corner("image.photometric", "{vignetting: 0.4, vignetting_centre: [0, 0]}", {Image{flat, "c"}});
  const cv::Mat& out = corner.out(0)->mat;
  EXPECT_EQ(out.at<uchar>(0, 0), 200);
  EXPECT_EQ(out.at<uchar>(100, 200), 120);  // 200 x (1 - 0.4)
  // (200, 0): r² = 200² / (200² + 100²) = 0.8 -> 200 (1 - 0.32) = 136; (0, 100): 0.2 -> 184.
  EXPECT_EQ(out.at<uchar>(0, 200), 136);
  EXPECT_EQ(out.at<uchar>(100, 0), 184);
  double darkest = 255;
  cv::minMaxLoc(out, &darkest);
  EXPECT_EQ(darkest, 120) << "no pixel darker than the farthest corner";
  Frames middle("image.photometric", "{vignetting: 0.4, gamma: 2}", {Image{flat, "c"}});
  // Centred: every corner is the farthest. 255 (200 / 255 x 0.6)^2 = 56.47 -> 56; the middle
  // pixel (100, 50) keeps 255 (200 / 255)^2 = 156.86 -> 157.
  EXPECT_EQ(middle.out(0)->mat.at<uchar>(0, 0), 56);
  EXPECT_EQ(middle.out(0)->mat.at<uchar>(100, 200), 56);
  EXPECT_EQ(middle.out(0)->mat.at<uchar>(50, 100), 157);
}

TEST(Photometric, OnlyEightBitImages) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.photometric", "{gain: 2}"), dir.path());
  h.push("image", Image{cv::Mat(4, 4, CV_32FC1), "c"});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
}

TEST(ImagingErrors, BadParamsAreRefusedWithTheKeyAndReason) {
  const std::pair<const char*, const char*> cases[][1] = {
      {{"image.noise|{sigma_dn: -1}", "sigma_dn"}},
      {{"image.noise|{full_well_e: -5}", "full_well_e"}},
      {{"image.noise|{seed: -1}", "seed"}},
      {{"image.blur|{kind: box}", "gaussian, defocus, motion"}},
      {{"image.blur|{size_px: 101}", "size_px"}},
      {{"image.photometric|{gain: 0}", "gain"}},
      {{"image.photometric|{gamma: 0.01}", "gamma"}},
      {{"image.photometric|{vignetting: 1.5}", "vignetting"}},
      {{"image.photometric|{gain: 200}", "gain"}},
      {{"image.photometric|{offset_dn: -300}", "offset_dn"}},
      {{"image.photometric|{vignetting_centre: [0.5]}", "vignetting_centre"}},
      {{"image.photometric|{vignetting_centre: [0.5, 1.5]}", "vignetting_centre"}},
      {{"image.photometric|{vignetting_centre: 0.5}", "vignetting_centre"}},
  };
  ScratchDir dir;
  for (const auto& c : cases) {
    const std::string spec = c[0].first;
    const std::string stage = spec.substr(0, spec.find('|')), params = spec.substr(spec.find('|') + 1);
    SCOPED_TRACE(spec);
    const std::string message = error_of([&] { make_stage(stage_yaml(stage, params), dir.path()); });
    EXPECT_NE(message.find(c[0].second), std::string::npos) << message;
  }
}

}  // namespace

// image.join and image.split: two views side by side and back, pixel for pixel; a scaled split;
// the grid's mistakes.
TEST(ImageTiles, JoinThenSplitGivesTheViewsBack) {
  vp_test::ScratchDir dir;
  cv::Mat left(4, 6, CV_8UC3, cv::Scalar(10, 20, 30)), right(4, 6, CV_8UC3, cv::Scalar(200, 100, 50));
  right.at<cv::Vec3b>(3, 5) = {1, 2, 3};
  auto join = vp_test::make_stage("stage: image.join\nparams: {columns: 2, camera: pair0}\n", dir.path());
  join.push("images", visionpipe::Packet::make(visionpipe::Image{left, "l"}));
  join.push("images", visionpipe::Packet::make(visionpipe::Image{right, "r"}));
  ASSERT_TRUE(join.run_frame());
  const auto frame = join.outputs_as<visionpipe::Image>("image")[0];
  EXPECT_EQ(frame->mat.size(), cv::Size(12, 4));
  EXPECT_EQ(frame->camera, "pair0");
  EXPECT_EQ(frame->mat.at<cv::Vec3b>(3, 11), (cv::Vec3b{1, 2, 3}));

  auto split = vp_test::make_stage("stage: image.split\nparams: {columns: 2, names: [pair0_left, pair0_right]}\n", dir.path());
  split.push("image", visionpipe::Packet::make(*frame));
  ASSERT_TRUE(split.run_frame());
  const auto l = split.outputs_as<visionpipe::Image>("tiles.0")[0], r = split.outputs_as<visionpipe::Image>("tiles.1")[0];
  EXPECT_EQ(l->camera, "pair0_left");
  EXPECT_EQ(r->camera, "pair0_right");
  EXPECT_EQ(cv::norm(l->mat, left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(r->mat, right, cv::NORM_INF), 0);

  auto half = vp_test::make_stage("stage: image.split\nparams: {columns: 2, scale: 0.5}\n", dir.path());
  half.push("image", visionpipe::Packet::make(*frame));
  ASSERT_TRUE(half.run_frame());
  const auto small = half.outputs_as<visionpipe::Image>("tiles.0")[0];
  EXPECT_EQ(small->mat.size(), cv::Size(3, 2));
  EXPECT_EQ(small->camera, "pair0/0");
  EXPECT_EQ(small->mat.at<cv::Vec3b>(1, 1), (cv::Vec3b{10, 20, 30})) << "a flat view stays flat";
}

TEST(ImageTiles, RefusesGridsThatDoNotFit) {
  vp_test::ScratchDir dir;
  auto split = vp_test::make_stage("stage: image.split\nparams: {columns: 5}\n", dir.path());
  split.push("image", visionpipe::Packet::make(visionpipe::Image{cv::Mat(4, 12, CV_8UC1, cv::Scalar(0)), "c"}));
  EXPECT_NE(vp_test::error_of([&] { split.run_frame(); }).find("does not cut into 5 x 1 equal tiles"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { vp_test::make_stage("stage: image.split\nparams: {columns: 2, names: [a]}\n", dir.path()); })
                .find("1 names for 2 tiles"),
            std::string::npos);
  auto join = vp_test::make_stage("stage: image.join\nparams: {columns: 2}\n", dir.path());
  join.push("images", visionpipe::Packet::make(visionpipe::Image{cv::Mat(4, 6, CV_8UC1, cv::Scalar(0)), "l"}));
  join.push("images", visionpipe::Packet::make(visionpipe::Image{cv::Mat(4, 7, CV_8UC1, cv::Scalar(0)), "r"}));
  EXPECT_NE(vp_test::error_of([&] { join.run_frame(); }).find("connection 1's image is 7x4"), std::string::npos);
}
