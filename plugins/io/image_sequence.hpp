// io.image_sequence — reads a sequence of image files, one per frame.
//
// Purpose: the source for stored data sets. Files come from a glob `pattern` (sorted in natural
//          order: "f2.png" before "f10.png") or from an explicit `files` list (kept in the given
//          order); exactly one of the two must be set. `start`/`step` select a subset, `loop`
//          restarts at the first selected file after the last. Timestamps are frame/fps.
//          Every image's camera is the `camera` parameter.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.image_sequence`.
// Errors:  open: the glob matches no file (names the pattern), a listed file does not exist, or
//          start is past the last file. process: a file that is not a readable image (names the
//          file and the frame index).
//
//   - id: camera
//     stage: io.image_sequence
//     params: {pattern: "data/left*.png", color: gray, camera: left}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class ImageSequence final : public Stage {
 public:
  static constexpr std::string_view kName = "io.image_sequence";
  static constexpr std::string_view kSummary = "reads image files (a glob or a list), one per frame";
  static constexpr OutputPort<Image> kImage{"image", "the decoded image"};

  struct Params {
    std::string pattern;
    std::vector<std::string> files;
    std::string color = "color";
    std::string camera;
    double fps = 25.0;
    bool loop = false;
    int start = 0;
    int step = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kImage)
        .metric("frames_count", "count", MetricGoal::kNone, "frames read");
  }
  explicit ImageSequence(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The files a glob matches, regular files only, in natural order (exposed for tests).
  static std::vector<std::string> expand_glob(const std::string& pattern);

 private:
  Params params_;
  std::vector<std::string> selected_;  // files to read, after start/step
  size_t next_ = 0;                    // position in selected_
  std::uint64_t frames_emitted_ = 0;
};

}  // namespace visionpipe::io
