// fusion.multi_view — one target seen by several overlapping views (the panoramic robot's four
// stereo pairs), fused into one measurement, and followed through time by a constant-velocity
// Kalman filter, so that it has a trajectory through the frames no view measures it in.
//
// Purpose: each connection of `measurements` is one view's points in `frame` (the body frame),
//          with their covariance (a stereo triangulator's, turned by geometry.transform). Per call:
//          1. Association across views: two points of different connections are the same target
//             when their Mahalanobis distance d^2 = (a - b)^T (S_a + S_b)^-1 (a - b) is within
//             gate_chi2 (default 11.34: 99 % of a 3-D Gaussian); a point joins the cluster it is
//             nearest to, one point per connection per cluster (a view's two points are two
//             targets). The ids the views give are not used: views do not know identities.
//          2. Fusion: each cluster by covariance (information form): S = (sum S_i^-1)^-1,
//             x = S sum S_i^-1 x_i; a point without covariance counts with measurement_sigma_m.
//          3. Tracking: every track (state position and velocity, 6x6 covariance) is predicted to
//             the call's timestamp (constant velocity; white acceleration noise accel_sigma_mps2);
//             fused measurements are assigned to tracks by the smallest innovation Mahalanobis
//             distance within gate_chi2, one each; an assigned track is updated, an unassigned
//             measurement starts a track (velocity 0 +- initial_speed_sigma_mps), a track without
//             a measurement coasts on its prediction and is dropped after max_coast_s.
// Outputs: fused (points3d, frame): this call's fused measurements, with covariance, ids = the
//          track each updated or started; tracks (points3d): every track with at least
//          confirm_hits updates, at the call's time (coasting ones included: the trajectory through
//          the gaps), with its position covariance, ids = track ids (0, 1, ... in order of start).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe fusion.multi_view`.
// Errors:  validate: `frame` not a frame of the tree. process (names the frame and connection): a
//          packet in another frame than `frame`, ids or covariance not one per point, a timestamp
//          before the previous call's.
//
//   - id: fuse
//     stage: fusion.multi_view
//     params: {frame: body}
//     inputs: {measurements: [pair0/to_body.points, pair1/to_body.points, pair2/to_body.points, pair3/to_body.points]}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::fusion {

class MultiView final : public Stage {
 public:
  static constexpr std::string_view kName = "fusion.multi_view";
  static constexpr std::string_view kSummary =
      "measurements of one target from overlapping views, gated and fused by covariance, tracked at constant velocity";
  static constexpr InputPort<Points3D> kMeasurements{
      .name = "measurements", .doc = "each view's points in `frame`, with covariance", .required = true, .array = true};
  static constexpr OutputPort<Points3D> kFused{"fused", "this call's fused measurements, ids = their tracks"};
  static constexpr OutputPort<Points3D> kTracks{"tracks", "every confirmed track at the call's time, coasting ones included"};

  struct Params {
    std::string frame = "body";
    double gate_chi2 = 11.34;
    double measurement_sigma_m = 0.05;
    double accel_sigma_mps2 = 2.0;
    double initial_speed_sigma_mps = 2.0;
    double max_coast_s = 2.0;
    int confirm_hits = 2;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit MultiView(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  struct Measurement {
    cv::Vec3d position;
    cv::Matx33d covariance;
    size_t view = 0;
  };
  struct Track {
    int id = 0;
    cv::Vec6d state;       // position, velocity
    cv::Matx66d covariance;
    std::int64_t updated_ns = 0;
    int hits = 0;
  };

 private:
  std::vector<Measurement> fuse_views(const std::vector<Measurement>& all);
  void predict(Track& track, double dt) const;

  Params params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
  std::int64_t last_ns_ = 0;
  bool started_ = false;
  std::uint64_t calls_ = 0, measurements_ = 0, merged_ = 0, fused_ = 0, coasted_ = 0;
  double longest_coast_s_ = 0;
};

}  // namespace visionpipe::fusion
