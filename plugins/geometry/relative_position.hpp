// geometry.relative_position — where one localized target is from another: the displacement
// p_to - p_from and its length, with covariance.
//
// Purpose: the panoramic paper's formation use: two robots seen by different stereo pairs of the
//          same body (pair I sees one, pair II the other), and what a formation controller needs
//          is where each is from the other, not from the body. `from` and `to` are two point
//          packets in one frame (two pairs' points_body, or one packet such as fusion.multi_view's
//          tracks given on both inputs); the target on each is chosen by id. Run on the scene's
//          truth as well, the same stage gives the truth the estimate is scored against
//          (eval.position on the two `relative` outputs).
// Output:  relative (points3d): one point, the displacement p_to - p_from in the inputs' frame, id
//          `output_id`. It is a vector, not a position: moving it to another frame must rotate it
//          only (geometry.transform would also translate it). Covariance S_from + S_to when both
//          points carry one (the two measurements taken as independent: true of two pairs'
//          triangulations, and of two tracks of fusion.multi_view); none otherwise.
//          distance (scalar, m): |p_to - p_from|. Nothing is emitted for a call that lacks
//          either target (counted in missing_count).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.relative_position`.
// Errors:  validate: from_id equal to to_id. process: the two packets in different frames (naming
//          both and the frame index).
//
//   - id: formation
//     stage: geometry.relative_position
//     params: {from_id: 0, to_id: 1}
//     inputs: {from: pair0.points_body, to: pair1.points_body}
#pragma once

#include <cstdint>
#include <limits>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

class RelativePosition final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.relative_position";
  static constexpr std::string_view kSummary =
      "displacement and distance from one localized target to another, with covariance (formations)";
  static constexpr InputPort<Points3D> kFrom{"from", "points holding the target the displacement starts at"};
  static constexpr InputPort<Points3D> kTo{"to", "points holding the target it ends at, in the same frame"};
  static constexpr OutputPort<Points3D> kRelative{"relative", "one point: p_to - p_from, id output_id, with covariance"};
  static constexpr OutputPort<Scalar> kDistance{"distance", "|p_to - p_from| (m)"};

  struct Params {
    int from_id = 0;
    int to_id = 1;
    int output_id = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit RelativePosition(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t calls_ = 0, measured_ = 0, missing_ = 0;
  double sum_distance_ = 0.0;
  double last_distance_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace visionpipe::geometry
