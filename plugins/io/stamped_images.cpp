#include "stamped_images.hpp"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "common.hpp"

namespace visionpipe::io {
namespace {

namespace fs = std::filesystem;

// An extension as `extension` takes it: the letters after the dot, without the dot.
ValueCheck bare_extension() {
  return {"no dot or slash", [](const ParamValue& v) -> std::string {
            const auto* s = std::get_if<std::string>(&v);
            if (!s) return {};
            if (s->empty()) return "must not be empty";
            if (s->find_first_of("./\\") != std::string::npos)
              return "must be the extension without its dot (e.g. png), got '" + *s + "'";
            return {};
          }};
}

}  // namespace

void StampedImages::Params::declare(ParamBinder<Params>& b) {
  b.field("folder", &Params::folder, "the images' folder; the names a CSV lists are resolved against it")
      .path().required();
  b.field("timestamps", &Params::timestamps,
          "where the timestamps come from: a list naming each image (`csv`), or the file names themselves")
      .choices({"csv", "from_names"});
  b.field("csv", &Params::csv,
          "with timestamps: csv, the list of timestamps and file names (comma or blank separated)")
      .path();
  b.field("timestamp_column", &Params::timestamp_column, "with csv: column (from 0) of the timestamp").range(0, 1000);
  b.field("file_column", &Params::file_column, "with csv: column (from 0) of the image's file name").range(0, 1000);
  b.field("header_lines", &Params::header_lines,
          "with csv: lines skipped at the top (a header without '#'); '#' lines are always skipped")
      .range(0, 1000000);
  b.field("extension", &Params::extension, "with from_names: the images' extension, without the dot (other files are ignored)")
      .check(bare_extension());
  b.field("timestamp_unit", &Params::timestamp_unit, "what the timestamps count (decimals read exactly)")
      .choices(time_unit_names());
  b.field("color", &Params::color, "how to decode: 8-bit BGR, 8-bit gray, or as stored")
      .choices({"color", "gray", "unchanged"});
  b.field("camera", &Params::camera, "camera name stored in every image");
  b.field("start", &Params::start, "images skipped at the start, in time order").min(0);
  b.field("limit", &Params::limit, "most images replayed; 0 = all").min(0);
  b.field("allow_empty", &Params::allow_empty,
          "a list or folder without any image is a warning and an empty stream, not an error");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const Params defaults;
    if (p.timestamps == "csv") {
      if (p.csv.empty()) issues.push_back({"csv", "timestamps: csv needs `csv`, the list naming each image"});
      if (p.timestamp_column == p.file_column)
        issues.push_back({"file_column", "the file name and the timestamp cannot share column " +
                                             std::to_string(p.file_column)});
      if (p.extension != defaults.extension)
        issues.push_back({"extension", "extension selects files with timestamps: from_names; the csv names each file"});
    } else {
      if (!p.csv.empty())
        issues.push_back({"csv", "timestamps: from_names reads no list; drop `csv` or set timestamps: csv"});
      for (const auto& [key, differs] :
           {std::pair{"timestamp_column", p.timestamp_column != defaults.timestamp_column},
            std::pair{"file_column", p.file_column != defaults.file_column},
            std::pair{"header_lines", p.header_lines != defaults.header_lines}})
        if (differs) issues.push_back({key, std::string(key) + " describes the csv and timestamps is from_names"});
    }
  });
}

std::vector<TimedFile> StampedImages::images_from_csv() const {
  TimedFileListFormat format;
  format.unit = time_unit(params_.timestamp_unit);
  format.timestamp_column = static_cast<size_t>(params_.timestamp_column);
  format.file_column = static_cast<size_t>(params_.file_column);
  format.header_lines = params_.header_lines;
  format.extra_columns = true;
  return read_timed_file_list(params_.csv, format, params_.folder);
}

std::vector<TimedFile> StampedImages::images_from_names() const {
  const TimeUnit unit = time_unit(params_.timestamp_unit);
  const std::string extension = "." + params_.extension;
  std::vector<TimedFile> images;
  std::error_code ec;
  fs::directory_iterator it(params_.folder, ec);
  if (ec) VP_THROW("cannot list the images' folder '" << params_.folder << "': " << ec.message());
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec) || it->path().extension() != extension) continue;
    const std::string stem = it->path().stem().string();
    const auto t = parse_timestamp_ns(stem, unit);
    if (!t)
      VP_THROW("'" << it->path().string() << "': the file name '" << stem << "' is no timestamp in "
                   << params_.timestamp_unit << " (timestamps: from_names takes every *" << extension
                   << " file of the folder as <timestamp>" << extension << ")");
    images.push_back({*t, it->path(), 0});
  }
  if (ec) VP_THROW("cannot list the images' folder '" << params_.folder << "': " << ec.message());
  std::sort(images.begin(), images.end(), [](const TimedFile& a, const TimedFile& b) {
    return a.timestamp_ns != b.timestamp_ns ? a.timestamp_ns < b.timestamp_ns : a.path < b.path;
  });
  const auto repeat = std::adjacent_find(images.begin(), images.end(), [](const TimedFile& a, const TimedFile& b) {
    return a.timestamp_ns == b.timestamp_ns;
  });
  if (repeat != images.end())
    VP_THROW("'" << repeat->path.string() << "' and '" << std::next(repeat)->path.string()
                 << "' name one timestamp, " << format_timestamp(repeat->timestamp_ns)
                 << "; timestamps must strictly increase");
  return images;
}

void StampedImages::open(const OpenContext& ctx) {
  std::error_code ec;
  if (!fs::is_directory(params_.folder, ec))
    VP_THROW("the images' folder '" << params_.folder << "' does not exist or is not a folder");
  const bool from_csv = params_.timestamps == "csv";
  std::vector<TimedFile> all = from_csv ? images_from_csv() : images_from_names();
  const std::string source = "'" + (from_csv ? params_.csv : params_.folder) + "'";
  images_.clear();
  if (all.empty()) {
    const std::string problem = from_csv ? source + " lists no image" : source + " holds no *." + params_.extension + " file";
    if (!params_.allow_empty) VP_THROW(problem << "; set allow_empty: true if an empty recording is expected");
    ctx.log(LogLevel::kWarning, problem + " (allow_empty: true): the stream is empty");
  } else {
    images_ = select_rows(std::move(all), params_.start, params_.limit, "image(s) of " + source);
    if (from_csv)
      for (const TimedFile& image : images_) check_listed_file_exists(params_.csv, image);
  }
  next_ = 0;
  emitted_ = 0;
}

std::optional<std::int64_t> StampedImages::next_timestamp_ns() {
  if (next_ == images_.size()) return std::nullopt;
  return images_[next_].timestamp_ns;
}

void StampedImages::process(ProcessContext& ctx) {
  if (next_ == images_.size()) {
    ctx.end_of_stream();
    return;
  }
  const TimedFile& image = images_[next_];
  const std::string file = image.path.string();
  cv::Mat mat = read_image(file, imread_flags(params_.color), ctx.frame_index());
  ctx.set_timestamp_ns(image.timestamp_ns);
  ctx.put(kImage, Image{std::move(mat), params_.camera, file});
  ++next_;
  ++emitted_;
}

Metrics StampedImages::metrics() const { return {{{"frames_count", static_cast<double>(emitted_)}}}; }

}  // namespace visionpipe::io
