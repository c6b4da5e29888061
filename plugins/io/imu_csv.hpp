// io.imu_csv — replays an IMU log: one sample per row, stamped with the row's own timestamp.
//
// Purpose: the inertial source for recorded data. Each data row holds a timestamp, three gyro
//          rates and three accelerations; `columns` says where (from 0, in the order timestamp,
//          w_x, w_y, w_z, a_x, a_y, a_z; extra columns are ignored), `timestamp_unit` what the
//          timestamps count (decimals are read exactly, so seconds keep their nanoseconds), and
//          `gyro_unit` / `accel_unit` the units of the rates and accelerations. Fields are split
//          at commas, or at blanks when a row has no comma; lines starting with '#' and blank
//          lines are skipped, and `header_lines` lines at the top besides. The defaults read
//          EuRoC's mav0/imu0/data.csv as it is. A timed source: the executor replays it in time
//          order beside other timed sources. `start` skips samples, `limit` caps them (0 = all).
//          The file is read row by row as the replay goes, so a log of any length takes constant
//          memory; a bad row is reported when the replay reaches it.
// Output:  imu: visionpipe::ImuSample with angular_velocity (rad/s) and linear_acceleration
//          (m/s^2) in the sensor frame named `frame`; roll, pitch and yaw stay 0 (a raw IMU gives
//          no attitude: imu.attitude estimates one).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.imu_csv`.
// Errors:  validate: columns not 7 distinct indices. open: the file is missing (names it).
//          process: a row with too few fields, a field that is not a number, a timestamp that does
//          not strictly increase (each names file:line and the column).
//
//   - id: imu
//     stage: io.imu_csv
//     params: {file: mav0/imu0/data.csv}     # EuRoC: the defaults fit
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "imu_table.hpp"

namespace visionpipe::io {

class ImuCsv final : public Stage {
 public:
  static constexpr std::string_view kName = "io.imu_csv";
  static constexpr std::string_view kSummary =
      "replays an IMU log (timestamp, gyro, accel per row; columns and units as parameters) at its own timestamps";
  static constexpr OutputPort<ImuSample> kImu{"imu", "one IMU sample per row: rates and accelerations, sensor frame"};

  struct Params {
    std::string file;
    std::vector<int> columns = {0, 1, 2, 3, 4, 5, 6};
    std::string timestamp_unit = "ns";
    std::string gyro_unit = "rad/s";
    std::string accel_unit = "m/s^2";
    int header_lines = 0;
    std::string frame = "imu0";
    int start = 0;
    int limit = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kImu).timed_source()
        .metric("imu_samples_count", "count", MetricGoal::kNone, "samples emitted");
  }
  explicit ImuCsv(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::unique_ptr<ImuTableReader> reader_;
  std::uint64_t emitted_ = 0;
};

}  // namespace visionpipe::io
