#include "image_writer.hpp"

#include <algorithm>
#include <cctype>

#include <opencv2/imgcodecs.hpp>

#include "common.hpp"

namespace visionpipe::io {

namespace {

// Depths a format stores as they are. cv::imencode would silently saturate anything else to 8 bits
// (a float image in 0..1 would come out black), so those are refused instead. Formats not listed
// (.tif, .exr, ...) are left to OpenCV.
std::vector<int> lossless_depths(const std::string& lower_extension) {
  if (lower_extension == ".png" || lower_extension == ".ppm" || lower_extension == ".pgm" ||
      lower_extension == ".pnm")
    return {CV_8U, CV_16U};
  if (lower_extension == ".jpg" || lower_extension == ".jpeg" || lower_extension == ".bmp" ||
      lower_extension == ".webp")
    return {CV_8U};
  return {};
}

}  // namespace

void ImageWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "folder the images go to").output_path();
  b.field("filename", &Params::filename,
          "file name pattern: {index}, {index:06} (zero-padded frame index), {camera}; the extension picks the format")
      .check({"contains {index}, an image extension, no '/'",
              [](const ParamValue& v) -> std::string {
                auto* s = std::get_if<std::string>(&v);
                return s ? FilenamePattern::problem(*s) : std::string{};
              }});
  b.field("every", &Params::every, "write only frames whose index is a multiple of this").min(1).unit("frames");
  b.field("jpeg_quality", &Params::jpeg_quality, "JPEG quality, for .jpg/.jpeg files").range(0, 100);
  b.field("png_compression", &Params::png_compression, "PNG compression level, for .png files").range(0, 9);
}

ImageWriter::ImageWriter(const Params& params) : params_(params) {
  // The check ran at validate time; a Params built by hand (tests, embedding) is checked here.
  if (auto problem = FilenamePattern::problem(params_.filename); !problem.empty())
    VP_THROW("filename '" << params_.filename << "': " << problem);
  extension_ = params_.filename.substr(params_.filename.rfind('.'));
  std::string lower = extension_;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == ".jpg" || lower == ".jpeg") encode_params_ = {cv::IMWRITE_JPEG_QUALITY, params_.jpeg_quality};
  if (lower == ".png") encode_params_ = {cv::IMWRITE_PNG_COMPRESSION, params_.png_compression};
  depths_ = lossless_depths(lower);
}

void ImageWriter::open(const OpenContext&) {
  std::error_code ec;
  std::filesystem::create_directories(params_.directory, ec);
  if (ec) VP_THROW("cannot create folder '" << params_.directory << "': " << ec.message());
  images_written_ = 0;
}

void ImageWriter::process(ProcessContext& ctx) {
  const std::uint64_t index = ctx.frame_index();
  if (index % static_cast<std::uint64_t>(params_.every) != 0) return;
  const Image& image = ctx.require(kImage);
  const std::filesystem::path file =
      std::filesystem::path(params_.directory) / FilenamePattern::expand(params_.filename, index, image.camera);
  if (image.mat.empty()) VP_THROW("frame " << index << ": cannot write '" << file.string() << "': the image is empty");
  if (!depths_.empty() && std::find(depths_.begin(), depths_.end(), image.mat.depth()) == depths_.end()) {
    std::string names;
    for (int d : depths_) names += (names.empty() ? "" : " or ") + std::string(cv::depthToString(d));
    VP_THROW("frame " << index << ": cannot write '" << file.string() << "': " << extension_ << " files hold "
                      << names << " pixels, the image has " << cv::depthToString(image.mat.depth())
                      << " (convert it first, or use .tif)");
  }
  bool encoded = false;
  std::string reason = "OpenCV cannot encode this image in " + extension_;
  try {
    encoded = cv::imencode(extension_, image.mat, encoded_, encode_params_);
  } catch (const cv::Exception& e) {
    reason = e.err;
  }
  if (!encoded)
    VP_THROW("frame " << index << ": cannot write '" << file.string() << "' (" << image.mat.cols << "x"
                      << image.mat.rows << ", " << image.mat.channels() << " channel(s), depth "
                      << cv::depthToString(image.mat.depth()) << "): " << reason);
  try {
    write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(encoded_.data()), encoded_.size()));
  } catch (const Error& e) {
    VP_THROW("frame " << index << ": " << e.what());
  }
  ++images_written_;
}

Metrics ImageWriter::metrics() const {
  return {{{"images_written_count", static_cast<double>(images_written_)}}};
}

}  // namespace visionpipe::io
