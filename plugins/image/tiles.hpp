// image.join and image.split — several views in one frame and back: the panoramic paper's
// "splitting and scaling" of the frame a binocular USB camera captures (its left and right views
// side by side in one image, its Fig. 6).
//
// image.join: the images of its `images` array (all of one size and type) laid out row by row in a
//          grid `columns` wide: one frame, as such a camera delivers it (camera = `camera`).
// image.split: one image cut into a grid of rows x columns equal tiles, row by row, each scaled by
//          `scale` (interpolation as image.resize's) and named by `names` (one per tile; empty: the
//          image's camera and "/k"); tile k is element k of the `tiles` array (tiles.0, tiles.1, ...).
//          The image's width must be a multiple of `columns` and its height of `rows`.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.split` (image.join).
// Errors:  validate: names not one per tile. process (name the frame): join's images of different
//          sizes or types or a missing one; split's image not divisible into the grid.
//
//   - id: capture
//     stage: image.join
//     params: {columns: 2, camera: pair0}
//     inputs: {images: [scene.image.0, scene.image.1]}
//   - id: split
//     stage: image.split
//     params: {columns: 2, names: [pair0_left, pair0_right]}
//     inputs: {image: capture.image}
#pragma once

#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Join final : public Stage {
 public:
  static constexpr std::string_view kName = "image.join";
  static constexpr std::string_view kSummary = "several images of one size laid out in a grid as one frame";
  static constexpr InputPort<Image> kImages{.name = "images", .doc = "the views, row by row", .array = true};
  static constexpr OutputPort<Image> kImage{"image", "the joined frame"};

  struct Params {
    int columns = 2;
    std::string camera = "joined";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kImages).output(kImage); }
  explicit Join(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;

 private:
  Params params_;
};

class Split final : public Stage {
 public:
  static constexpr std::string_view kName = "image.split";
  static constexpr std::string_view kSummary = "one image cut into a grid of equal tiles, each scaled (an array output)";
  static constexpr InputPort<Image> kImage{"image", "the frame holding several views"};
  static constexpr OutputPort<Image> kTiles{"tiles", "tile k, row by row", true};

  struct Params {
    int columns = 2;
    int rows = 1;
    double scale = 1.0;
    std::string interpolation = "area";
    std::vector<std::string> names;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kImage).output(kTiles); }
  explicit Split(const Params& params);
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;

 private:
  Params params_;
  int interpolation_flag_ = 0;
};

}  // namespace visionpipe::image
