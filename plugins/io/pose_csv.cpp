#include "pose_csv.hpp"

#include <cmath>

namespace visionpipe::io {
namespace {

// Rotation of the unit quaternion w + xi + yj + zk (Hamilton convention, as TUM and EuRoC write them).
cv::Matx33d rotation_of(double w, double x, double y, double z) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

}  // namespace

void PoseCsv::Params::declare(ParamBinder<Params>& b) {
  b.field("file", &Params::file, "the trajectory file").path().required();
  b.field("format", &Params::format,
          "tum: 't[s] tx ty tz qx qy qz qw'; asl: 't[ns], px, py, pz, qw, qx, qy, qz, ...' (EuRoC)")
      .choices({"tum", "asl"});
  b.field("body_frame", &Params::body_frame, "frame whose pose the file gives (from_frame)").check(checks::non_empty());
  b.field("world_frame", &Params::world_frame, "frame the poses are expressed in (to_frame)").check(checks::non_empty());
  b.field("quaternion_tolerance", &Params::quaternion_tolerance,
          "largest |norm - 1| of a quaternion accepted (then normalised); beyond it the row is refused")
      .range(0, 0.5);
}

void PoseCsv::open(const OpenContext&) {
  table_ = std::make_unique<TextTableReader>(params_.file);
  increasing_ = {};
  pending_.reset();
  loaded_ = false;
  emitted_ = 0;
}

void PoseCsv::read_next() {
  pending_.reset();
  if (!table_->next(fields_)) return;
  const bool tum = params_.format == "tum";
  if (tum ? fields_.size() != 8 : fields_.size() < 8)
    table_->fail(std::string("expected ") + (tum ? "8 fields (timestamp tx ty tz qx qy qz qw)"
                                                 : "at least 8 fields (timestamp, p_x, p_y, p_z, q_w, q_x, q_y, q_z)") +
                 ", got " + std::to_string(fields_.size()));
  TimedPose row;
  row.timestamp_ns =
      timestamp_field(*table_, fields_, 0, tum ? TimeUnit::kSeconds : TimeUnit::kNanoseconds, "timestamp");
  increasing_.check(*table_, row.timestamp_ns);
  for (int axis = 0; axis < 3; ++axis)
    row.pose.translation[axis] = number_field(*table_, fields_, 1 + static_cast<size_t>(axis), "position");
  // TUM writes x y z w, ASL w x y z.
  const size_t w_column = tum ? 7 : 4, x_column = tum ? 4 : 5;
  const double w = number_field(*table_, fields_, w_column, "q_w");
  const double x = number_field(*table_, fields_, x_column, "q_x");
  const double y = number_field(*table_, fields_, x_column + 1, "q_y");
  const double z = number_field(*table_, fields_, x_column + 2, "q_z");
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(std::abs(norm - 1.0) <= params_.quaternion_tolerance))
    table_->fail("the quaternion (w, x, y, z) = (" + std::string(fields_[w_column]) + ", " +
                 std::string(fields_[x_column]) + ", " + std::string(fields_[x_column + 1]) + ", " +
                 std::string(fields_[x_column + 2]) + ") has norm " + std::to_string(norm) +
                 ", not 1 within quaternion_tolerance = " + std::to_string(params_.quaternion_tolerance) +
                 (tum ? " (TUM order: tx ty tz qx qy qz qw)" : " (ASL order: p_x p_y p_z q_w q_x q_y q_z)"));
  row.pose.rotation = rotation_of(w / norm, x / norm, y / norm, z / norm);
  row.pose.from_frame = params_.body_frame;
  row.pose.to_frame = params_.world_frame;
  pending_ = std::move(row);
}

std::optional<std::int64_t> PoseCsv::next_timestamp_ns() {
  if (!loaded_) {
    read_next();
    loaded_ = true;
  }
  if (!pending_) return std::nullopt;
  return pending_->timestamp_ns;
}

void PoseCsv::process(ProcessContext& ctx) {
  if (!next_timestamp_ns()) {
    ctx.end_of_stream();
    return;
  }
  ctx.set_timestamp_ns(pending_->timestamp_ns);
  ctx.put(kPose, std::move(pending_->pose));
  loaded_ = false;
  ++emitted_;
}

Metrics PoseCsv::metrics() const { return {{{"poses_count", static_cast<double>(emitted_)}}}; }

}  // namespace visionpipe::io
