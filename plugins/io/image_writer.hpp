// io.image_writer — writes images to files, one file per selected frame.
//
// Purpose: keep what a pipeline computed (edges, rectified views, masks) for looking at later.
//          The file format follows the extension of `filename` (anything cv::imencode writes:
//          .png .jpg .bmp .tif .ppm ...). Each file is encoded in memory and written atomically
//          (temporary name, then rename), so a failed or interrupted run never leaves half a file.
//          The folder is created at open(); it stays empty when no frame is written.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.image_writer`.
// Errors:  process: the format cannot hold the image as it is (float pixels in .png/.jpg/.bmp,
//          16-bit in .jpg, 2 channels in anything; refused rather than silently saturated to
//          8 bits), or the file cannot be written (both name the file and the frame index).
//
//   - id: save
//     stage: io.image_writer
//     params: {directory: edges, filename: "edges_{index:06}.png", every: 50}
//     inputs: {image: canny.image}
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class ImageWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.image_writer";
  static constexpr std::string_view kSummary = "writes images to files (format from the extension), atomically";
  static constexpr InputPort<Image> kImage{"image", "the image to write"};

  struct Params {
    std::string directory = ".";
    std::string filename = "frame_{index:06}.png";
    int every = 1;
    int jpeg_quality = 95;
    int png_compression = 3;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage)
        .metric("images_written_count", "count", MetricGoal::kNone, "images written");
  }
  explicit ImageWriter(const Params& params);

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::string extension_;           // ".png", for cv::imencode
  std::vector<int> encode_params_;  // quality / compression for cv::imencode
  std::vector<int> depths_;         // depths the format holds losslessly; empty = let OpenCV decide
  std::vector<std::uint8_t> encoded_;  // scratch, reused across frames
  std::uint64_t images_written_ = 0;
};

}  // namespace visionpipe::io
