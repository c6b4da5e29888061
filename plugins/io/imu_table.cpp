#include "imu_table.hpp"

namespace visionpipe::io {

ImuTableReader::ImuTableReader(const std::filesystem::path& file, const ImuTableFormat& format)
    : format_(format), table_(file, format.header_lines) {}

const TimedImuRow* ImuTableReader::peek() {
  if (!loaded_) {
    read_next();
    loaded_ = true;
  }
  return pending_ ? &*pending_ : nullptr;
}

void ImuTableReader::read_next() {
  pending_.reset();
  if (!table_.next(fields_)) return;
  static constexpr const char* kNames[] = {"timestamp", "w_x", "w_y", "w_z", "a_x", "a_y", "a_z"};
  const auto& c = format_.columns;
  TimedImuRow row;
  row.line = table_.line();
  row.timestamp_ns = timestamp_field(table_, fields_, static_cast<size_t>(c[0]), format_.timestamp_unit, kNames[0]);
  increasing_.check(table_, row.timestamp_ns);
  for (int axis = 0; axis < 3; ++axis) {
    row.angular_velocity[axis] =
        number_field(table_, fields_, static_cast<size_t>(c[1 + axis]), kNames[1 + axis]) * format_.gyro_to_rad_per_s;
    row.linear_acceleration[axis] =
        number_field(table_, fields_, static_cast<size_t>(c[4 + axis]), kNames[4 + axis]) * format_.accel_to_m_per_s2;
  }
  pending_ = row;
}

}  // namespace visionpipe::io
