// eval.top_view — the estimated and true positions of a run seen from above, as one PNG.
//
// Purpose: the top-view plot the localization papers draw (a robot's path across a room, a target
//          circling the robot): every estimate (dots) and truth (a line) of the run on the x-y
//          plane of their frame, one colour per target id, equal scale on both axes, a metric grid
//          (0.1 / 0.2 / 0.5 / 1 / 2 / 5 m, the step that gives 4-10 lines), the extent in metres and
//          the frame named in the corner. Written at close() atomically (include/visionpipe/io.hpp),
//          so `visionpipe compare` shows it beside the other runs' (images of the same path side by
//          side). Only x and y count: the plot is the view down the frame's z axis.
// Inputs:  estimate (points3d): the estimated positions; truth (points3d, optional): the true ones,
//          in the same frame (require_same_frame), e.g. `{from: scene.positions_world, policy:
//          nearest, tolerance_ms: 1}` when the estimates come at another rate.
// Output:  `path` (PNG) at close(); nothing when no point came (a warning, written_count 0).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.top_view`.
// Errors:  process: a packet naming no frame or another one than the first (require_same_frame),
//          ids not one per point; close: the file cannot be written (naming it).
//
//   - id: top_view
//     stage: eval.top_view
//     params: {path: coarse_top_view.png, ids: [2]}
//     inputs: {estimate: fuse.position, truth: {from: scene.positions_world, policy: nearest, tolerance_ms: 1}}
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

class TopView final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.top_view";
  static constexpr std::string_view kSummary = "estimated and true positions of a run from above (x-y), one PNG at the end";
  static constexpr InputPort<Points3D> kEstimate{"estimate", "estimated positions"};
  static constexpr InputPort<Points3D> kTruth{"truth", "true positions, same frame", false};

  struct Params {
    std::string path = "top_view.png";
    std::vector<int> ids;
    int size_px = 800;
    double margin_m = 0.2;
    bool require_same_frame = true;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit TopView(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

  // The picture of what was collected (exposed for tests); empty when nothing was.
  cv::Mat render() const;

 private:
  void collect(const Points3D& points, std::map<int, std::vector<cv::Point2d>>& into, std::uint64_t& count,
               const char* which);

  Params params_;
  const OpenContext* log_ = nullptr;
  std::string frame_;
  std::map<int, std::vector<cv::Point2d>> estimates_, truths_;
  std::uint64_t estimate_count_ = 0, truth_count_ = 0, written_ = 0;
};

}  // namespace visionpipe::eval
