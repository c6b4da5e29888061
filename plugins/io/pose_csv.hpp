// io.pose_csv — replays a ground-truth trajectory: one pose per row, at the row's own timestamp.
//
// Purpose: the truth source for trajectory evaluation (eval.trajectory, eval.position). Two
//          formats, chosen by `format`:
//            tum  TUM RGB-D / evo's "timestamp tx ty tz qx qy qz qw", seconds, blank-separated
//                 (comma-separated rows are read too), e.g. groundtruth.txt
//            asl  EuRoC/ASL "#timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z[, ...]", as in
//                 mav0/state_groundtruth_estimate0/data.csv and OpenVINS' csv files; columns after
//                 the quaternion (velocities, biases) are ignored
//          '#' lines and blank lines are skipped. Each pose is that of the body in the world:
//          p_world = R p_body + t, with R from the quaternion normalised. A quaternion whose norm
//          is off 1 by more than `quaternion_tolerance` is a mistake in the file (wrong column
//          order, a cut-off number), not a rounding, and is refused. A timed source: the file is
//          read row by row as the replay goes.
// Output:  pose: visionpipe::RigidTransform from_frame = `body_frame`, to_frame = `world_frame`.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.pose_csv`.
// Errors:  open: the file is missing (names it). process: a row with the wrong number of fields,
//          a field that is not a number, a non-unit quaternion, a timestamp that does not strictly
//          increase (each names file:line).
//
//   - id: truth
//     stage: io.pose_csv
//     params: {file: groundtruth.txt, format: tum}
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "text_table.hpp"

namespace visionpipe::io {

class PoseCsv final : public Stage {
 public:
  static constexpr std::string_view kName = "io.pose_csv";
  static constexpr std::string_view kSummary =
      "replays a ground-truth trajectory (TUM or EuRoC/ASL format) at its own timestamps";
  static constexpr OutputPort<RigidTransform> kPose{"pose", "pose of the body in the world, one per row"};

  struct Params {
    std::string file;
    std::string format = "tum";
    std::string body_frame = "body";
    std::string world_frame = "world";
    double quaternion_tolerance = 1e-3;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kPose).timed_source()
        .metric("poses_count", "count", MetricGoal::kNone, "poses emitted");
  }
  explicit PoseCsv(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  struct TimedPose {
    std::int64_t timestamp_ns = 0;
    RigidTransform pose;
  };
  void read_next();

  Params params_;
  std::unique_ptr<TextTableReader> table_;
  IncreasingTimestamps increasing_;
  std::vector<std::string_view> fields_;
  std::optional<TimedPose> pending_;
  bool loaded_ = false;  // pending_ holds the row after the last emitted one (or the end)
  std::uint64_t emitted_ = 0;
};

}  // namespace visionpipe::io
