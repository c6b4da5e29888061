// io.points_writer — writes a coloured point cloud (PLY) from a disparity map and Q.
//
// Purpose: look at a reconstruction in MeshLab / CloudCompare. Every pixel with a disparity is
//          reprojected with the 4x4 disparity-to-depth matrix Q ([X Y Z W]^T = Q [x y d 1]^T, the
//          point is (X/W, Y/W, Z/W), as cv::reprojectImageTo3D does); points behind the camera
//          (Z <= 0) and, when max_depth > 0, farther than max_depth are left out. Q comes from
//          the `geometry` input (stereo.rectify) or, without it, from the `q` parameter (e.g. for
//          Middlebury pairs, whose rectified geometry is known from their papers). Colours come
//          from the `image` input (the rectified left image; gray is replicated), else white.
//          Coordinates are in the units of Q's translation part (metres for stereo.rectify) and
//          in the rectified left camera's frame (x right, y down, z forward). The file is built in
//          memory and renamed into place.
// Ports:   in  disparity (disparity)               left view's disparity
//              geometry (stereo.geometry, optional) Q from stereo.rectify
//              image (image, optional)             colours, same size as the disparity
// Params:  directory   output_path        folder, relative to --output               default "."
//          filename    string             stem pattern with {index} / {index:06}     default "points_{index:06}"
//          format      enum               binary (little-endian) | ascii             default binary
//          q           double_list        Q row-major, 16 values; [] = from geometry default []
//          max_depth   double 0..1e9 (m)  farthest point kept; 0 = no limit          default 0
//          every       int >= 1           write frames whose index is a multiple     default 1
// Errors:  process: neither geometry nor q (or both), image size differs from the disparity,
//          the file cannot be written (all name the frame).
// Metrics: files_written_count, points_written_count.
//
//   - id: cloud
//     stage: io.points_writer
//     params: {directory: clouds, max_depth: 5}
//     inputs: {disparity: match.disparity, geometry: rectify.geometry, image: rectify.left}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>


namespace visionpipe::io {

struct ColoredPoint {
  float x, y, z;
  unsigned char r, g, b;
};

class PointsWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.points_writer";
  static constexpr std::string_view kSummary = "writes a coloured PLY point cloud from disparity + Q";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "left view's disparity"};
  static constexpr InputPort<StereoGeometry> kGeometry{"geometry", "rectified geometry with Q", false};
  static constexpr InputPort<Image> kImage{"image", "colours (the rectified left image)", false};

  struct Params {
    std::string directory = ".";
    std::string filename = "points_{index:06}";
    std::string format = "binary";
    std::vector<double> q;
    double max_depth = 0.0;
    int every = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kDisparity).input(kGeometry).input(kImage); }
  explicit PointsWriter(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The points of one map (exposed for tests); `colors` may be empty.
  static std::vector<ColoredPoint> reproject(const Disparity& disparity, const cv::Matx44d& Q, const cv::Mat& colors,
                                             double max_depth);
  static std::string encode_ply(const std::vector<ColoredPoint>& points, bool binary);

 private:
  Params params_;
  std::uint64_t files_written_ = 0, points_written_ = 0;
};

}  // namespace visionpipe::io
