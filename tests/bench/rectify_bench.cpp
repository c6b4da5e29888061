// stereo.rectify on the panoramic rig's fisheye pair (share/rigs/panoramic_fisheye_pair.yaml:
// 858 x 400 colour views, equidistant lenses, rectified to 200 px, the pipelines' setting) against
// OpenCV called directly with the same maps, and the pinhole pair of the same size for comparison.
//
// BM_Rectify/<lens> (0 = pinhole, panoramic_pair.yaml with rectified_focal_px 201 so that the views
// are resampled rather than passed through; 1 = fisheye) runs, in each iteration, kFrames frames
// twice, interleaved so that load from other processes hits both alike:
//   stage   stereo.rectify through the one-stage harness (push both views, run_frame), the maps
//           built at the first frame (not timed per frame; open_ms);
//   direct  cv::remap of both views with cv::fisheye::initUndistortRectifyMap's (or
//           cv::initUndistortRectifyMap's) CV_16SC2 maps, linear, what a user would write.
// Counters: stage_ms and direct_ms per frame (both views), ratio = stage_ms / direct_ms,
// open_ms (the stage reading the file and building both maps), direct_maps_ms (OpenCV building
// the two maps alone). The first frame's output is checked equal to the direct result.
//
// Run: build/bin/visionpipe_rectify_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/common/stereo_calibration.hpp>
#include <visionpipe/common/undistort_points.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/testing/harness.hpp>

namespace {

namespace fs = std::filesystem;
using visionpipe::Image;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 20;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void BM_Rectify(benchmark::State& state) {
  const bool fisheye = state.range(0) == 1;
  const fs::path rigs = fs::path(VISIONPIPE_SOURCE_DIR) / "share" / "rigs";
  const fs::path file = rigs / (fisheye ? "panoramic_fisheye_pair.yaml" : "panoramic_pair.yaml");
  const double focal = fisheye ? 200.0 : 201.0;
  cv::Mat left(400, 858, CV_8UC3), right(400, 858, CV_8UC3);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));

  // What a user would write: the rectification and both maps, then two remaps per frame.
  const auto maps_t0 = Clock::now();
  const visionpipe::common::StereoCalibration c = visionpipe::common::load_stereo_calibration(file);
  const auto r = visionpipe::common::bouguet_rectify(c, c.T, c.image_size, c.image_size, true, 0.0, focal);
  cv::Mat m1x, m1y, m2x, m2y;
  if (fisheye) {
    cv::fisheye::initUndistortRectifyMap(c.K1, c.D1, r.R1, r.P1, c.image_size, CV_16SC2, m1x, m1y);
    cv::fisheye::initUndistortRectifyMap(c.K2, c.D2, r.R2, r.P2, c.image_size, CV_16SC2, m2x, m2y);
  } else {
    cv::initUndistortRectifyMap(c.K1, c.D1, r.R1, r.P1, c.image_size, CV_16SC2, m1x, m1y);
    cv::initUndistortRectifyMap(c.K2, c.D2, r.R2, r.P2, c.image_size, CV_16SC2, m2x, m2y);
  }
  const double direct_maps_ms = ms_since(maps_t0);

  visionpipe::testing::HarnessOptions options;
  options.plugin_dirs = {VISIONPIPE_PLUGIN_DIR};
  const std::string yaml = "stage: stereo.rectify\nparams: {calibration: " + file.string() +
                           ", rectified_focal_px: " + std::to_string(focal) + "}\n";
  double stage_ms = 0, direct_ms = 0, open_ms = 0;
  std::int64_t frames = 0;
  bool checked = false;
  for (auto _ : state) {
    auto h = visionpipe::testing::StageHarness::from_yaml(yaml, options);
    // The first frame opens the stage (reads the file, builds the maps).
    h.push("left", Image{left, "l"});
    h.push("right", Image{right, "r"});
    auto t0 = Clock::now();
    h.run_frame();
    open_ms += ms_since(t0);
    for (int f = 0; f < kFrames; ++f) {
      h.push("left", Image{left, "l"});
      h.push("right", Image{right, "r"});
      t0 = Clock::now();
      h.run_frame();
      stage_ms += ms_since(t0);
      cv::Mat out_left, out_right;
      t0 = Clock::now();
      cv::remap(left, out_left, m1x, m1y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      cv::remap(right, out_right, m2x, m2y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
      direct_ms += ms_since(t0);
      benchmark::DoNotOptimize(out_left.data);
      if (!checked) {
        const auto got = h.outputs_as<Image>("left");
        if (cv::norm(got.back()->mat, out_left, cv::NORM_INF) != 0) {
          state.SkipWithError("the stage's rectified view differs from cv::remap's");
          return;
        }
        checked = true;
      }
      ++frames;
    }
  }
  state.counters["stage_ms"] = stage_ms / static_cast<double>(frames);
  state.counters["direct_ms"] = direct_ms / static_cast<double>(frames);
  state.counters["ratio"] = stage_ms / direct_ms;
  state.counters["open_ms"] = open_ms / static_cast<double>(state.iterations());
  state.counters["direct_maps_ms"] = direct_maps_ms;
  state.SetLabel(fisheye ? "fisheye" : "pinhole");
}

BENCHMARK(BM_Rectify)->Arg(0)->Arg(1)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
