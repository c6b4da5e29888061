// io.euroc — replays a EuRoC/ASL recording: cam0 + cam1 images and the IMU, each at its own timestamps.
//
// Purpose: the source for the EuRoC MAV data sets (and any recording in the ASL layout):
//            <folder>/mav0/cam0/data.csv    "#timestamp [ns],filename", images in cam0/data/
//            <folder>/mav0/cam1/data.csv    the same for the right camera
//            <folder>/mav0/imu0/data.csv    "timestamp [ns], w_x, w_y, w_z [rad/s], a_x, a_y, a_z [m/s^2]"
//          (`folder` may also name mav0 itself). One timed source for the three streams: the
//          executor asks it for its next timestamp, the earliest pending one of the streams, and
//          at that timestamp it emits on every port whose stream is due (a pair and an IMU sample
//          that share a timestamp come in one call). Each cam0 frame is paired with the cam1 frame
//          nearest in time; they must be within `pair_tolerance_ms`, and the pair is stamped with
//          cam0's timestamp (exact inputs downstream, stereo.rectify's, need one timestamp). cam1
//          rows outside cam0's time span are not replayed (the micro set's cam1/data.csv lists 4
//          rows past its last image) and are counted; inside it, every cam1 row needs a partner.
//          `start` / `limit` select camera frames; with `imu_span: frames` the IMU is replayed
//          from the first selected frame to the last, else the whole of imu0/data.csv. The
//          frame lists are read and paired, and every selected image checked to exist, at open;
//          the IMU is read row by row as the replay goes.
//          Calibration: stereo.rectify (and geometry.stereo_calibration) read the cameras'
//          sensor.yaml files when their `calibration` names the same mav0 folder.
// Output:  left, right: visionpipe::Image, camera "cam0" / "cam1", source = the png path.
//          imu: visionpipe::ImuSample, frame "imu0", rates (rad/s) and accelerations (m/s^2);
//          roll, pitch and yaw stay 0.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.euroc`.
// Errors:  validate: no stream selected; start/limit without cameras. open: no mav0 layout in
//          `folder`, a missing data.csv, a malformed row or a timestamp that does not strictly
//          increase (file:line), a cam0 frame without a cam1 frame within pair_tolerance_ms or a
//          cam1 frame without a cam0 partner (naming both files and lines), a listed image that
//          does not exist, start past the last frame. process: an unreadable image (names the
//          file and the frame), a bad IMU row (file:line).
//
//   - id: euroc
//     stage: io.euroc
//     params: {folder: ../../../shared/data/euroc-v1_01-micro}
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "imu_table.hpp"
#include "text_table.hpp"

namespace visionpipe::io {

class Euroc final : public Stage {
 public:
  static constexpr std::string_view kName = "io.euroc";
  static constexpr std::string_view kSummary =
      "replays a EuRoC/ASL recording (mav0: cam0, cam1, imu0) at the recorded timestamps";
  static constexpr OutputPort<Image> kLeft{"left", "cam0 image (camera \"cam0\"), at cam0's timestamps"};
  static constexpr OutputPort<Image> kRight{"right",
                                            "cam1 image (camera \"cam1\"), with its cam0 partner and stamped like it"};
  static constexpr OutputPort<ImuSample> kImu{"imu", "imu0 sample (frame \"imu0\"), at the IMU's timestamps"};

  struct Params {
    std::string folder;
    bool cameras = true;
    bool stereo = true;
    bool imu = true;
    std::string color = "gray";
    double pair_tolerance_ms = 1.0;
    int start = 0;
    int limit = 0;
    std::string imu_span = "frames";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kLeft).output(kRight).output(kImu).timed_source()
        .metric("frames_count", "count", MetricGoal::kNone, "camera frames (pairs when stereo) emitted")
        .metric("imu_samples_count", "count", MetricGoal::kNone, "IMU samples emitted")
        .metric("cam1_unpaired_count", "count", MetricGoal::kNone,
                "cam1 rows outside cam0's time span, not replayed");
  }
  explicit Euroc(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  struct Frame {
    TimedFile left;
    std::optional<TimedFile> right;
  };
  void open_cameras(const std::filesystem::path& mav0, const OpenContext& ctx);
  std::optional<std::int64_t> next_imu_timestamp_ns();

  Params params_;
  std::vector<Frame> frames_;  // the selected frames, in time order
  size_t next_frame_ = 0;
  std::unique_ptr<ImuTableReader> imu_;
  std::int64_t imu_end_ns_ = 0;  // no IMU sample after this one is replayed
  std::uint64_t frames_emitted_ = 0;
  std::uint64_t imu_emitted_ = 0;
  std::uint64_t cam1_unpaired_ = 0;
};

}  // namespace visionpipe::io
