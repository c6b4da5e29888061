#include "positions_writer.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

namespace visionpipe::io {

namespace {

nlohmann::ordered_json json_number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;  // JSON has no NaN or infinity
}

}  // namespace

void PositionsWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("path", &Params::path, "file the positions are written to").output_path().required();
  b.field("format", &Params::format, "file format").choices({"csv", "json"});
  b.field("unit", &Params::unit, "unit of the coordinates written").choices({"m", "mm"});
}

void PositionsWriter::open(const OpenContext& ctx) {
  refuse_run_report_path(params_.path, ctx.output_dir());
  rows_.clear();
}

void PositionsWriter::process(ProcessContext& ctx) {
  const Points3D& points = ctx.require(kPoints);
  if (!points.ids.empty() && points.ids.size() != points.points.size())
    VP_THROW("frame " << ctx.frame_index() << ": " << points.points.size() << " points but " << points.ids.size()
                      << " ids (a producer must give one id per point, or none)");
  rows_.push_back({ctx.frame_index(), ctx.timestamp_ns(), points});
}

std::string PositionsWriter::to_csv(const std::vector<Row>& rows, const std::string& unit, double scale) {
  std::string out = "frame_index,timestamp_ns,id,x_" + unit + ",y_" + unit + ",z_" + unit + ",frame\n";
  for (const Row& row : rows) {
    for (size_t i = 0; i < row.points.points.size(); ++i) {
      const cv::Point3d& p = row.points.points[i];
      out += std::to_string(row.frame_index) + ',' + std::to_string(row.timestamp_ns) + ',';
      if (i < row.points.ids.size()) out += std::to_string(row.points.ids[i]);
      out += ',' + format_number(p.x * scale) + ',' + format_number(p.y * scale) + ',' +
             format_number(p.z * scale) + ',' + csv_field(row.points.frame) + '\n';
    }
  }
  return out;
}

std::string PositionsWriter::to_json(const std::vector<Row>& rows, const std::string& unit, double scale) {
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const Row& row : rows) {
    nlohmann::ordered_json f;
    f["frame_index"] = row.frame_index;
    f["timestamp_ns"] = row.timestamp_ns;
    f["frame"] = row.points.frame;
    f["points"] = nlohmann::ordered_json::array();
    for (size_t i = 0; i < row.points.points.size(); ++i) {
      const cv::Point3d& p = row.points.points[i];
      nlohmann::ordered_json point;
      if (i < row.points.ids.size()) point["id"] = row.points.ids[i];
      point["x"] = json_number(p.x * scale);
      point["y"] = json_number(p.y * scale);
      point["z"] = json_number(p.z * scale);
      f["points"].push_back(std::move(point));
    }
    frames.push_back(std::move(f));
  }
  nlohmann::ordered_json out;
  out["unit"] = unit;
  out["frames"] = std::move(frames);
  return out.dump(2) + "\n";
}

void PositionsWriter::close() {
  const double scale = params_.unit == "mm" ? 1000.0 : 1.0;
  write_file_atomically(params_.path, params_.format == "json" ? to_json(rows_, params_.unit, scale)
                                                               : to_csv(rows_, params_.unit, scale));
}

Metrics PositionsWriter::metrics() const {
  double points = 0;
  for (const Row& row : rows_) points += static_cast<double>(row.points.points.size());
  return {{{"rows_count", points}, {"frames_count", static_cast<double>(rows_.size())}}};
}

}  // namespace visionpipe::io
