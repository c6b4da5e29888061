// Where the stereo tests find their data: the real Middlebury pairs and the EuRoC micro recording of
// the shared data folder (never copied into the repository) and OpenCV's sample chessboards from
// Debian's opencv-doc.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace vp_stereo_test {

namespace fs = std::filesystem;

// VISIONPIPE_DATA when set, else <source>/../shared/data. Empty when the folder is absent.
inline fs::path shared_data_dir() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) {
    if (fs::is_directory(env)) return env;
    return {};
  }
  const fs::path dir = fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::is_directory(dir) ? fs::canonical(dir) : fs::path();
}

// One Middlebury pair with ground truth (see the shared data's README for files and scales).
struct MiddleburyScene {
  std::string name;       // "tsukuba"
  std::string folder;     // relative to the data folder
  std::string left, right, gt;
  double gt_scale;
  int num_disparities;    // the usual range rounded up to a multiple of 16
  bool has_masks;
  fs::path path(const std::string& file) const { return shared_data_dir() / folder / file; }
};

inline const std::vector<MiddleburyScene>& middlebury_scenes() {
  static const std::vector<MiddleburyScene> scenes = {
      {"tsukuba", "middlebury2001/tsukuba", "scene1.row3.col3.ppm", "scene1.row3.col4.ppm", "truedisp.row3.col3.pgm",
       16, 16, true},
      {"venus", "middlebury2001/venus", "im2.ppm", "im6.ppm", "disp2.pgm", 8, 32, true},
      {"sawtooth", "middlebury2001/sawtooth", "im2.ppm", "im6.ppm", "disp2.pgm", 8, 32, false},
      {"map", "middlebury2001/map", "im0.pgm", "im1.pgm", "disp0.pgm", 8, 32, false},
      {"cones", "middlebury2003/cones", "im2.ppm", "im6.ppm", "disp2.pgm", 4, 64, true},
      {"teddy", "middlebury2003/teddy", "im2.ppm", "im6.ppm", "disp2.pgm", 4, 64, true},
  };
  return scenes;
}

// The EuRoC V1_01_easy micro subset (95 stereo pairs, the IMU; see its README.txt). Empty when absent.
inline fs::path euroc_micro_dir() {
  const fs::path data = shared_data_dir();
  if (data.empty() || !fs::is_directory(data / "euroc-v1_01-micro" / "mav0")) return {};
  return data / "euroc-v1_01-micro";
}

inline const fs::path kOpenCvSamples = "/usr/share/doc/opencv-doc/examples/data";

// The stereo chessboard pairs of opencv-doc (left01..left14, right01..right14; 10 is missing).
inline std::vector<std::pair<fs::path, fs::path>> opencv_chessboard_pairs() {
  std::vector<std::pair<fs::path, fs::path>> pairs;
  for (int i = 1; i <= 14; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d.jpg", i);
    const fs::path left = kOpenCvSamples / ("left" + std::string(name));
    const fs::path right = kOpenCvSamples / ("right" + std::string(name));
    if (fs::is_regular_file(left) && fs::is_regular_file(right)) pairs.emplace_back(left, right);
  }
  return pairs;
}

}  // namespace vp_stereo_test

// Skip, visibly, when the shared data folder is absent.
#define VP_REQUIRE_SHARED_DATA()                                                                  \
  do {                                                                                            \
    if (::vp_stereo_test::shared_data_dir().empty())                                              \
      GTEST_SKIP() << "shared data folder not found (set VISIONPIPE_DATA or provide "             \
                   << VISIONPIPE_SOURCE_DIR << "/../shared/data); real-data test skipped";       \
  } while (false)

#define VP_REQUIRE_EUROC_MICRO()                                                                  \
  do {                                                                                            \
    if (::vp_stereo_test::euroc_micro_dir().empty())                                              \
      GTEST_SKIP() << "euroc-v1_01-micro not found in the shared data folder (set VISIONPIPE_DATA); " \
                   << "real-data test skipped";                                                   \
  } while (false)

#define VP_REQUIRE_OPENCV_SAMPLES()                                                               \
  do {                                                                                            \
    if (::vp_stereo_test::opencv_chessboard_pairs().size() < 5)                                   \
      GTEST_SKIP() << "opencv-doc chessboard samples not found under "                            \
                   << ::vp_stereo_test::kOpenCvSamples << " (apt-get install opencv-doc); skipped"; \
  } while (false)
