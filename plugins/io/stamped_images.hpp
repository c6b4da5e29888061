// io.stamped_images — replays the images of one camera at their own recorded timestamps.
//
// Purpose: the timed image source for recordings that are not one of the layouts io.euroc and
//          io.tum_rgbd read whole. The images are the files of `folder`; their timestamps come
//          from one of two places (`timestamps`):
//            csv         a list naming each image (`csv`): EuRoC's "#timestamp [ns],filename"
//                        layout by default; `timestamp_column` / `file_column` (from 0) say where
//                        the two fields are (extra fields are ignored), `header_lines` lines are
//                        skipped at the top besides the '#' and blank lines, and fields are split
//                        at commas or, in a row without a comma, at blanks (TUM's rgb.txt). Listed
//                        names are resolved against `folder`. Timestamps must strictly increase
//                        from row to row.
//            from_names  every `*.<extension>` file of `folder` is an image whose name, less the
//                        extension, is its timestamp: EuRoC's data/<t_ns>.png, TUM's
//                        1305031102.175304.png (seconds). Files are replayed in timestamp order;
//                        two names of one timestamp ("1.5.png", "1.50.png") are an error.
//          `timestamp_unit` says what the timestamps count (ns, us, ms, s; decimals are read
//          exactly, so seconds keep their nanoseconds). `start` / `limit` select images in time
//          order. The list is read and every selected image checked to exist at open; images are
//          decoded one per call. A timed source: the executor replays it in time order beside
//          other timed sources (two of them feed a stereo pair's exact inputs).
// Output:  image: visionpipe::Image decoded as `color` says, camera `camera`, source = the file's
//          path.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.stamped_images`.
// Errors:  validate: timestamps: csv without `csv`, or `csv` / the column parameters with
//          from_names, `extension` with csv, the two columns equal. open: a missing list, a
//          malformed row, a timestamp that does not strictly increase, a listed image that does
//          not exist (each names file:line); a file name that is no timestamp, or two names of one
//          timestamp (naming the files); no image at all (unless `allow_empty`: then a warning
//          and an empty stream); start past the last image. process: an unreadable image (names
//          the file and the frame).
//
//   - id: cam0
//     stage: io.stamped_images
//     params: {folder: mav0/cam0/data, csv: mav0/cam0/data.csv, camera: cam0}
//   - id: rgb
//     stage: io.stamped_images
//     params: {folder: rgbd_dataset_freiburg1_xyz/rgb, timestamps: from_names, timestamp_unit: s}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "text_table.hpp"

namespace visionpipe::io {

class StampedImages final : public Stage {
 public:
  static constexpr std::string_view kName = "io.stamped_images";
  static constexpr std::string_view kSummary =
      "replays one camera's images at their recorded timestamps (from a CSV or from the file names)";
  static constexpr OutputPort<Image> kImage{"image", "the decoded image, stamped with its recorded timestamp"};

  struct Params {
    std::string folder;
    std::string timestamps = "csv";
    std::string csv;
    int timestamp_column = 0;
    int file_column = 1;
    int header_lines = 0;
    std::string extension = "png";
    std::string timestamp_unit = "ns";
    std::string color = "color";
    std::string camera;
    int start = 0;
    int limit = 0;
    bool allow_empty = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kImage).timed_source()
        .metric("frames_count", "count", MetricGoal::kNone, "images emitted");
  }
  explicit StampedImages(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  std::vector<TimedFile> images_from_csv() const;
  std::vector<TimedFile> images_from_names() const;

  Params params_;
  std::vector<TimedFile> images_;  // the selected images, in time order
  size_t next_ = 0;
  std::uint64_t emitted_ = 0;
};

}  // namespace visionpipe::io
