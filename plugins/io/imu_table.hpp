// IMU logs as text tables (timestamp, gyro xyz, accel xyz per row), streamed row by row: what
// io.imu_csv reads, and io.euroc for mav0/imu0/data.csv.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/types.hpp>

#include "text_table.hpp"

namespace visionpipe::io {

// How the columns of an IMU table are laid out. The defaults are EuRoC's imu0/data.csv:
// "timestamp [ns], w_x, w_y, w_z [rad/s], a_x, a_y, a_z [m/s^2]".
struct ImuTableFormat {
  // Columns (from 0) of timestamp, w_x, w_y, w_z, a_x, a_y, a_z.
  std::array<int, 7> columns = {0, 1, 2, 3, 4, 5, 6};
  TimeUnit timestamp_unit = TimeUnit::kNanoseconds;
  double gyro_to_rad_per_s = 1.0;      // multiplies the gyro columns
  double accel_to_m_per_s2 = 1.0;      // multiplies the accelerometer columns
  int header_lines = 0;                // lines skipped at the top besides '#' comments
};

struct TimedImuRow {
  std::int64_t timestamp_ns = 0;
  cv::Vec3d angular_velocity;     // rad/s
  cv::Vec3d linear_acceleration;  // m/s^2
  int line = 0;

  // The packet: rates and accelerations in `frame`; a raw IMU gives no attitude (roll, pitch, yaw 0).
  ImuSample sample(std::string frame) const {
    ImuSample s;
    s.angular_velocity = angular_velocity;
    s.linear_acceleration = linear_acceleration;
    s.frame = std::move(frame);
    return s;
  }
};

// Reads the rows one at a time, so that a source can announce the next timestamp before it emits
// the sample. Rows must strictly increase in time; a bad row fails naming file:line when peek()
// reaches it.
class ImuTableReader {
 public:
  ImuTableReader(const std::filesystem::path& file, const ImuTableFormat& format);
  // The next row (read now if not yet), or nullptr at the end of the file.
  const TimedImuRow* peek();
  // Done with the row peek() returned; the following one is read by the next peek().
  void pop() { loaded_ = false; }
  const std::filesystem::path& file() const { return table_.file(); }

 private:
  void read_next();

  ImuTableFormat format_;
  TextTableReader table_;
  IncreasingTimestamps increasing_;
  std::vector<std::string_view> fields_;
  std::optional<TimedImuRow> pending_;
  bool loaded_ = false;  // pending_ holds the row after the last popped one (or the end)
};

}  // namespace visionpipe::io
