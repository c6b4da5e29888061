// io.image_pairs — reads the left and right images of a stereo sequence, paired by file name.
//
// Purpose: the source for stereo data sets and calibration views stored as two lists of files.
//          Two io.image_sequence sources pair their files by position, so one missing or extra
//          file shifts every later pair without a word. Here each file's pair key is taken from
//          its name (the regex `pair_key`, searched in the file stem; its first group, or the whole
//          match) and a left file is paired with the right file of the same key: left03.png with
//          right03.png, cam0/0003.png with cam1/0003.png. Every file must have a partner. Pairs
//          come in natural order of the left files; timestamps are frame/fps. Each pair is logged
//          (info) with both file names, so that a frame index can be traced back to its files.
// Ports:   out left (image), out right (image)   the decoded images; Image::camera =
//                                                left_camera / right_camera
// Params:  left         path     glob of the left images (relative to the pipeline file)  default ""
//          right        path     glob of the right images                                 default ""
//          pair_key     string   regex searched in each file stem; the key is its first
//                                group (or the whole match)                      default "(\d+)$"
//          color        enum     color (8-bit BGR) | gray (8-bit) | unchanged             default color
//          left_camera  string   camera name of the left images                           default "left"
//          right_camera string   camera name of the right images                          default "right"
//          fps          double   frames per second, for timestamps (Hz), in (0, 1e6]      default 25
// Errors:  validate: pair_key is no valid regex. open: a glob matches no file, a file's stem has no
//          key, two files of one side share a key, a file has no partner on the other side (all
//          name the files; the numbers of files on both sides are given). process: a file that is
//          not a readable image (names the file and the frame).
// Metrics: frames_count (pairs emitted).
//
//   - id: views
//     stage: io.image_pairs
//     params: {left: "views/left*.png", right: "views/right*.png", color: gray}
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class ImagePairs final : public Stage {
 public:
  static constexpr std::string_view kName = "io.image_pairs";
  static constexpr std::string_view kSummary = "reads left and right image files paired by a key in their names";
  static constexpr OutputPort<Image> kLeft{"left", "the left image of the pair"};
  static constexpr OutputPort<Image> kRight{"right", "the right image of the pair"};

  struct Params {
    std::string left;
    std::string right;
    std::string pair_key = "(\\d+)$";
    std::string color = "color";
    std::string left_camera = "left";
    std::string right_camera = "right";
    double fps = 25.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kLeft).output(kRight).metric("frames_count", "count", MetricGoal::kNone,
                                                          "image pairs read");
  }
  explicit ImagePairs(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // Left and right files paired by key (exposed for tests); throws naming the files.
  static std::vector<std::pair<std::string, std::string>> pair_files(const std::vector<std::string>& left,
                                                                      const std::vector<std::string>& right,
                                                                      const std::string& pair_key);

 private:
  Params params_;
  std::vector<std::pair<std::string, std::string>> pairs_;
  size_t next_ = 0;
  std::uint64_t frames_emitted_ = 0;
};

}  // namespace visionpipe::io
