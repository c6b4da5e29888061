#include "points_writer.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <visionpipe/common/file_naming.hpp>

namespace visionpipe::io {

void PointsWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "output folder, relative to the run's --output folder").output_path();
  b.field("filename", &Params::filename, "file name stem; {index} or {index:06} is the frame index; .ply is added")
      .check(common::stem_pattern_check());
  b.field("format", &Params::format, "PLY encoding").choices({"binary", "ascii"});
  b.field("q", &Params::q, "disparity-to-depth matrix Q, 16 values row-major; empty = from the geometry input");
  b.field("max_depth", &Params::max_depth, "farthest point kept; 0 = no limit").unit("m").range(0, 1e9);
  b.field("every", &Params::every, "write frames whose index is a multiple of this").min(1);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.q.empty() && p.q.size() != 16)
      issues.push_back({"q", "must have 16 values (a 4x4 matrix, row-major) or none, got " + std::to_string(p.q.size())});
  });
}

void PointsWriter::open(const OpenContext&) {
  std::error_code ec;
  std::filesystem::create_directories(params_.directory, ec);
  if (ec) VP_THROW("cannot create folder '" << params_.directory << "': " << ec.message());
  files_written_ = points_written_ = 0;
}

std::vector<ColoredPoint> PointsWriter::reproject(const Disparity& disparity, const cv::Matx44d& Q,
                                                  const cv::Mat& colors, double max_depth) {
  std::vector<ColoredPoint> points;
  const cv::Mat& d = disparity.values;
  for (int y = 0; y < d.rows; ++y) {
    const float* row = d.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x) {
      if (!Disparity::is_valid(row[x])) continue;
      const cv::Vec4d h = Q * cv::Vec4d(x, y, row[x], 1.0);
      if (h[3] == 0) continue;  // disparity at infinity
      const double X = h[0] / h[3], Y = h[1] / h[3], Z = h[2] / h[3];
      if (!(Z > 0) || (max_depth > 0 && Z > max_depth)) continue;
      ColoredPoint p{static_cast<float>(X), static_cast<float>(Y), static_cast<float>(Z), 255, 255, 255};
      if (!colors.empty()) {
        if (colors.channels() == 3) {
          const auto& bgr = colors.at<cv::Vec3b>(y, x);
          p.r = bgr[2], p.g = bgr[1], p.b = bgr[0];
        } else {
          p.r = p.g = p.b = colors.at<unsigned char>(y, x);
        }
      }
      points.push_back(p);
    }
  }
  return points;
}

std::string PointsWriter::encode_ply(const std::vector<ColoredPoint>& points, bool binary) {
  std::ostringstream os;
  os << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
     << "comment written by visionpipe io.points_writer\n"
     << "element vertex " << points.size() << "\n"
     << "property float x\nproperty float y\nproperty float z\n"
     << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  std::string out = os.str();
  if (binary) {
    constexpr size_t kRecord = 3 * sizeof(float) + 3;
    const size_t offset = out.size();
    out.resize(offset + points.size() * kRecord);
    char* dst = out.data() + offset;
    for (const ColoredPoint& p : points) {
      for (float v : {p.x, p.y, p.z}) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
        std::memcpy(dst, &bits, sizeof bits);
        dst += sizeof bits;
      }
      *dst++ = static_cast<char>(p.r);
      *dst++ = static_cast<char>(p.g);
      *dst++ = static_cast<char>(p.b);
    }
  } else {
    std::ostringstream body;
    body.precision(7);
    for (const ColoredPoint& p : points)
      body << p.x << ' ' << p.y << ' ' << p.z << ' ' << int(p.r) << ' ' << int(p.g) << ' ' << int(p.b) << '\n';
    out += body.str();
  }
  return out;
}

void PointsWriter::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  if (frame % static_cast<std::uint64_t>(params_.every) != 0) return;
  const Disparity& disparity = ctx.require(kDisparity);
  const auto geometry = ctx.get(kGeometry);
  const auto image = ctx.get(kImage);
  if (geometry && !params_.q.empty())
    VP_THROW("frame " << frame << ": Q is given twice, by the geometry input and by the q parameter; use one");
  if (!geometry && params_.q.empty())
    VP_THROW("frame " << frame << ": no Q: connect the geometry input (stereo.rectify's geometry) or set q");
  cv::Matx44d Q;
  if (geometry)
    Q = geometry->Q;
  else
    for (int i = 0; i < 16; ++i) Q.val[i] = params_.q[static_cast<size_t>(i)];
  cv::Mat colors;
  if (image) {
    if (image->mat.size() != disparity.values.size())
      VP_THROW("frame " << frame << ": the colour image is " << image->mat.cols << "x" << image->mat.rows
                        << " but the disparity map is " << disparity.values.cols << "x" << disparity.values.rows);
    if (image->mat.depth() != CV_8U || (image->mat.channels() != 1 && image->mat.channels() != 3))
      VP_THROW("frame " << frame << ": the colour image must be 8-bit gray or BGR");
    colors = image->mat;
  }
  const auto points = reproject(disparity, Q, colors, params_.max_depth);
  const std::filesystem::path file =
      std::filesystem::path(params_.directory) / (common::expand_stem(params_.filename, frame) + ".ply");
  try {
    write_file_atomically(file, encode_ply(points, params_.format == "binary"));
  } catch (const Error& e) {
    VP_THROW("frame " << frame << ": " << e.what());
  }
  ++files_written_;
  points_written_ += points.size();
}

Metrics PointsWriter::metrics() const {
  Metrics m;
  m.values["files_written_count"] = static_cast<double>(files_written_);
  m.values["points_written_count"] = static_cast<double>(points_written_);
  return m;
}

}  // namespace visionpipe::io
