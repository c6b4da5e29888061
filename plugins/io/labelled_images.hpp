// io.labelled_images — reads a labelled image set (detector training or test data), one image and
// its ground truth per frame.
//
// Purpose: the source for detector training and evaluation. Three ways to name the images, exactly
//          one of which must be used:
//            - crop folders: `positives` and/or `negatives`, every image file in them (not
//              recursive). A positive's truth is one box covering the whole crop (label 0,
//              label_name `crop_label_name`); a negative's truth has no box.
//            - `frames`: a folder of full frames (with `recursive`, its sub-folders too), each with a
//              darknet/YOLO label file beside it (same stem, .txt): one line per object
//              "class cx cy w h", normalised to [0, 1] by the image width and height. The truth has
//              one box per object in pixels (label = class id, label_name from `names`); `classes`
//              keeps only some class ids. An empty label file is a frame without objects.
//            - `list`: a text file, one image per line, relative to the list file's folder:
//              "<image> positive", "<image> negative" (crops) or "<image>" alone (a frame with its
//              label file beside it). Blank lines and lines starting with '#' are skipped.
//          Images are files ending in .png .jpg .jpeg .jpe .bmp .ppm .pgm .pnm .tif .tiff .webp (any
//          case); other files are ignored. Order: positives, then negatives, then frames, each in
//          natural order of the path ("b2" before "b10"); `shuffle` permutes that with
//          `shuffle_seed`.
//          Held-back split: each kind (positives, negatives, frames) is ranked separately by a
//          64-bit hash (FNV-1a + splitmix64) of `split_seed` and the image's path relative to its
//          folder (the list file's folder for a list), and the first round(split_fraction * n) of
//          the ranking form the test part, the rest the train part. So the split is disjoint,
//          keeps the positive/negative ratio, does not depend on where the set is stored or on
//          the order files are listed, and two runs with the same seed agree.
//          With `groups` (CSV files whose first two columns are an image path, relative to the CSV's
//          folder, and a group key, after a header line; plain commas, no quoting), whole groups are
//          held back instead: the groups of all kinds together are ranked by the hash of seed and
//          key, the first round(split_fraction * groups) are the test groups, and an image is in
//          the test part when its group is. So crops cut from one source frame never fall on both
//          sides; every image must then be in a group.
// Output:  8-bit BGR images; image and truth carry the file stem as camera, and the truth its
//          image size.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.labelled_images`.
// Errors:  validation: not exactly one way to name images, classes < 0, split_part train/test with
//          split_fraction 0 (test part empty) or train with 1. open: a folder or list file that
//          does not exist, a folder without images, a list line naming a missing file or an unknown
//          tag (file:line), a `groups` line without two fields (file:line), an image in no group,
//          a missing label file (with missing_labels: error), a malformed label line (file:line:
//          what is wrong), a class id (in a label file or in `classes`) out of range of `names`,
//          a selected part that is empty. process: an image that cannot be read (names the file
//          and the frame).
//
//   - id: samples
//     stage: io.labelled_images
//     params: {positives: data/pos, negatives: data/neg, split_fraction: 0.25, split_part: test}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class LabelledImages final : public Stage {
 public:
  static constexpr std::string_view kName = "io.labelled_images";
  static constexpr std::string_view kSummary =
      "reads labelled crops (positive/negative folders) or frames with YOLO labels, with a held-back split";
  static constexpr OutputPort<Image> kImage{"image", "the image, 8-bit BGR; camera = file stem"};
  static constexpr OutputPort<Detections> kTruth{
      "truth", "ground truth: one whole-image box for a positive crop, none for a negative, the labelled boxes of a frame"};

  struct Params {
    std::string positives;
    std::string negatives;
    std::string frames;
    std::string list;
    bool recursive = false;
    std::string names;
    std::vector<int> classes;
    std::string crop_label_name;
    std::string missing_labels = "error";
    double split_fraction = 0.0;
    int split_seed = 0;
    std::vector<std::string> groups;
    std::string split_part = "all";
    bool shuffle = false;
    int shuffle_seed = 0;
    static void declare(ParamBinder<Params>& b);
  };

  enum class Kind { kPositive, kNegative, kFrame };

  // One normalised YOLO box of a label file.
  struct LabelBox {
    int class_id = 0;
    double cx = 0, cy = 0, w = 0, h = 0;
  };

  struct Sample {
    std::string file;                // absolute or as given
    std::string key;                 // path relative to its folder: what the split hashes
    Kind kind = Kind::kFrame;
    std::vector<LabelBox> objects;   // frames only, after the `classes` filter
    std::string group;               // with `groups`: the group key
  };

  static Contract contract() {
    return Contract{}.output(kImage).output(kTruth)
        .metric("frames_count", "count", MetricGoal::kNone, "images emitted")
        .metric("positives_count", "count", MetricGoal::kNone, "positive images emitted")
        .metric("negatives_count", "count", MetricGoal::kNone, "negative images emitted")
        .metric("labelled_frames_count", "count", MetricGoal::kNone, "images with labelled boxes emitted")
        .metric("objects_count", "count", MetricGoal::kNone, "labelled boxes emitted")
        .metric("available_count", "count", MetricGoal::kNone, "images in the set before the split")
        .metric("skipped_unlabelled_count", "count", MetricGoal::kNone, "images skipped for want of labels");
  }
  explicit LabelledImages(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The rank of a sample in the split (exposed for tests): a hash of seed and key.
  static std::uint64_t split_hash(int seed, const std::string& key);
  // Splits `samples` (one kind) into the test part (first) and the train part, as described above.
  static void split(std::vector<Sample> samples, double fraction, int seed, std::vector<Sample>& test,
                    std::vector<Sample>& train);
  // The test groups: the first round(fraction * n) of the distinct `groups` ranked by split_hash.
  static std::vector<std::string> test_groups(std::vector<std::string> groups, double fraction, int seed);
  // Parses one YOLO label file; throws naming file:line (exposed for tests).
  static std::vector<LabelBox> read_label_file(const std::string& file, int class_count);

 private:
  Params params_;
  std::vector<std::string> class_names_;
  std::vector<Sample> selected_;
  size_t next_ = 0;
  std::uint64_t frames_ = 0, positives_ = 0, negatives_ = 0, labelled_frames_ = 0, objects_ = 0;
  std::uint64_t available_ = 0, skipped_unlabelled_ = 0;
};

}  // namespace visionpipe::io
