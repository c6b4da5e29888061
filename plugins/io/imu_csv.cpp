#include "imu_csv.hpp"

#include <algorithm>
#include <cmath>

namespace visionpipe::io {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g

}  // namespace

void ImuCsv::Params::declare(ParamBinder<Params>& b) {
  b.field("file", &Params::file, "the IMU log (CSV or blank-separated text)").path().required();
  b.field("columns", &Params::columns,
          "columns (from 0) of timestamp, w_x, w_y, w_z, a_x, a_y, a_z; the default is EuRoC's imu0/data.csv")
      .min(0).max(1000).check(checks::list_size(7));
  b.field("timestamp_unit", &Params::timestamp_unit, "what the timestamp column counts (decimals read exactly)")
      .choices(time_unit_names());
  b.field("gyro_unit", &Params::gyro_unit, "unit of the gyro columns").choices({"rad/s", "deg/s"});
  b.field("accel_unit", &Params::accel_unit, "unit of the accelerometer columns (g = 9.80665 m/s^2)")
      .choices({"m/s^2", "g"});
  b.field("header_lines", &Params::header_lines,
          "lines skipped at the top of the file (a header without '#'); '#' lines are always skipped")
      .min(0).max(1000000);
  b.field("frame", &Params::frame, "sensor frame name of the samples").check(checks::non_empty());
  b.field("start", &Params::start, "samples skipped at the start").min(0);
  b.field("limit", &Params::limit, "most samples emitted; 0 = all").min(0);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    std::vector<int> sorted = p.columns;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      issues.push_back({"columns", "the 7 columns must be distinct (timestamp, w_x, w_y, w_z, a_x, a_y, a_z)"});
  });
}

void ImuCsv::open(const OpenContext&) {
  ImuTableFormat format;
  std::copy(params_.columns.begin(), params_.columns.end(), format.columns.begin());
  format.timestamp_unit = time_unit(params_.timestamp_unit);
  format.gyro_to_rad_per_s = params_.gyro_unit == "deg/s" ? M_PI / 180.0 : 1.0;
  format.accel_to_m_per_s2 = params_.accel_unit == "g" ? kStandardGravity : 1.0;
  format.header_lines = params_.header_lines;
  reader_ = std::make_unique<ImuTableReader>(params_.file, format);
  for (int i = 0; i < params_.start && reader_->peek(); ++i) reader_->pop();
  emitted_ = 0;
}

std::optional<std::int64_t> ImuCsv::next_timestamp_ns() {
  if (params_.limit > 0 && emitted_ >= static_cast<std::uint64_t>(params_.limit)) return std::nullopt;
  const TimedImuRow* row = reader_->peek();
  if (!row) return std::nullopt;
  return row->timestamp_ns;
}

void ImuCsv::process(ProcessContext& ctx) {
  const std::optional<std::int64_t> next = next_timestamp_ns();
  if (!next) {
    ctx.end_of_stream();
    return;
  }
  const TimedImuRow& row = *reader_->peek();
  ctx.set_timestamp_ns(row.timestamp_ns);
  ctx.put(kImu, row.sample(params_.frame));
  ++emitted_;
  reader_->pop();
}

Metrics ImuCsv::metrics() const { return {{{"imu_samples_count", static_cast<double>(emitted_)}}}; }

}  // namespace visionpipe::io
