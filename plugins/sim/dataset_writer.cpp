#include "dataset_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "dataset_format.hpp"
#include <visionpipe/common/pfm.hpp>

namespace visionpipe::sim {
namespace {

std::string frame_name(std::uint64_t frame, const char* extension) {
  char name[48];
  std::snprintf(name, sizeof(name), "%06llu.%s", static_cast<unsigned long long>(frame), extension);
  return name;
}

}  // namespace

void DatasetWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "dataset folder").output_path().check(checks::non_empty())
      .deprecated_alias("folder");
  b.field("png_compression", &Params::png_compression, "PNG compression level").range(0, 9);
}

Contract DatasetWriter::contract() {
  Contract c;
  c.input(kTruth);
  c.input(kImage).input(kDepth).input(kDisparity);
  c.metric("frames_count", "count", MetricGoal::kNone, "frames written")
      .metric("files_count", "count", MetricGoal::kNone, "files written")
      .metric("written_mb", "MB", MetricGoal::kNone, "data written (10^6 bytes)");
  return c;
}

void DatasetWriter::open(const OpenContext& ctx) {
  folder_ = params_.directory;
  if (folder_.is_relative()) folder_ = ctx.output_dir() / folder_;
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) VP_THROW("cannot create dataset folder '" << folder_.string() << "': " << ec.message());
}

void DatasetWriter::process(ProcessContext& ctx) {
  const FrameTruth& truth = ctx.require(kTruth);
  if (!truth.rig) VP_THROW("the truth packet of frame " << ctx.frame_index() << " carries no rig calibration");
  rig_ = truth.rig;
  const RigCalibration& rig = *rig_;
  const auto write = [&](const std::filesystem::path& path, const std::string& bytes) {
    write_file_atomically(path, bytes);
    ++files_;
    bytes_ += static_cast<double>(bytes.size());
  };

  const auto images = ctx.batch(kImage);
  const auto depths = ctx.batch(kDepth);
  for (size_t c = 0; c < std::max(images.size(), depths.size()); ++c) {
    const auto image = c < images.size() ? images[c] : nullptr;
    const auto depth = c < depths.size() ? depths[c] : nullptr;
    const std::string what = std::string(image ? kImage.name : kDepth.name) + "[" + std::to_string(c) + "]";
    if ((image || depth) && c >= rig.cameras.size())
      VP_THROW("input " << what << " has a packet but the scene has only " << rig.cameras.size() << " camera(s)");
    if (image) {
      std::vector<unsigned char> png;
      if (!cv::imencode(".png", image->mat, png, {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression}))
        VP_THROW("cannot encode " << what << " of frame " << truth.frame << " as PNG");
      write(folder_ / "images" / rig.cameras[c].name / frame_name(truth.frame, "png"),
            std::string(png.begin(), png.end()));
    }
    if (depth) {
      if (depth->mat.type() != CV_32FC1)
        VP_THROW("input depth[" << c << "] must be a CV_32FC1 depth map, got type " << depth->mat.type());
      write(folder_ / "depth" / rig.cameras[c].name / frame_name(truth.frame, "pfm"), common::encode_pfm(depth->mat));
    }
  }
  const auto disparities = ctx.batch(kDisparity);
  for (size_t p = 0; p < disparities.size(); ++p) {
    const auto& disparity = disparities[p];
    if (!disparity) continue;
    if (p >= rig.pairs.size())
      VP_THROW("input disparity[" << p << "] has a packet but the scene has only " << rig.pairs.size()
                                  << " stereo pair(s)");
    const PairCalibration& pair = rig.pairs[p];
    write(folder_ / "disparity" / (pair.left + "_" + pair.right) / frame_name(truth.frame, "pfm"),
          common::encode_pfm(disparity->values));
  }
  write(folder_ / "truth" / frame_name(truth.frame, "json"), truth_json(truth));
  ++frames_;
}

void DatasetWriter::close() {
  // Written last: its presence says the dataset is complete.
  if (rig_) write_file_atomically(folder_ / "dataset.json", calibration_json(*rig_, frames_));
}

Metrics DatasetWriter::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["files_count"] = static_cast<double>(files_);
  m.values["written_mb"] = bytes_ / 1e6;
  return m;
}

}  // namespace visionpipe::sim
