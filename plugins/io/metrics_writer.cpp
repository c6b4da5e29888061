#include "metrics_writer.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

namespace visionpipe::io {

namespace {

constexpr std::string_view kFrameColumn = "frame_index";
constexpr std::string_view kTimestampColumn = "timestamp_ns";

}  // namespace

void MetricsWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("path", &Params::path, "file the per-frame table is written to").output_path().required();
  b.field("format", &Params::format, "file format").choices({"csv", "json"});
}

void MetricsWriter::open(const OpenContext& ctx) {
  refuse_run_report_path(params_.path, ctx.output_dir());
  const auto folder = std::filesystem::path(params_.path).parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) VP_THROW("cannot create folder '" << folder.string() << "': " << ec.message());
  columns_.clear();
  column_of_.clear();
  rows_.clear();
}

void MetricsWriter::process(ProcessContext& ctx) {
  const Metrics& metrics = ctx.require(kMetrics);
  Row row;
  row.frame_index = ctx.frame_index();
  row.timestamp_ns = ctx.timestamp_ns();
  for (const auto& [name, value] : metrics.values) {
    if (name == kFrameColumn || name == kTimestampColumn)
      VP_THROW("frame " << row.frame_index << ": a metric is named '" << name
                        << "', which is the name of a column this writer adds itself");
    auto [it, added] = column_of_.try_emplace(name, columns_.size());
    if (added) columns_.push_back(name);
    if (row.values.size() <= it->second) {
      row.values.resize(it->second + 1, 0.0);
      row.present.resize(it->second + 1, false);
    }
    row.values[it->second] = value;
    row.present[it->second] = true;
  }
  rows_.push_back(std::move(row));
}

std::string MetricsWriter::to_csv(const std::vector<std::string>& columns, const std::vector<Row>& rows) {
  std::string out;
  out += kFrameColumn;
  out += ',';
  out += kTimestampColumn;
  for (const auto& c : columns) {
    out += ',';
    out += csv_field(c);
  }
  out += '\n';
  for (const Row& row : rows) {
    out += std::to_string(row.frame_index);
    out += ',';
    out += std::to_string(row.timestamp_ns);
    for (size_t c = 0; c < columns.size(); ++c) {
      out += ',';
      if (c < row.present.size() && row.present[c]) out += format_number(row.values[c]);
    }
    out += '\n';
  }
  return out;
}

std::string MetricsWriter::to_json(const std::vector<std::string>& columns, const std::vector<Row>& rows) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Row& row : rows) {
    nlohmann::ordered_json object;
    object[std::string(kFrameColumn)] = row.frame_index;
    object[std::string(kTimestampColumn)] = row.timestamp_ns;
    for (size_t c = 0; c < columns.size(); ++c) {
      if (c < row.present.size() && row.present[c]) {
        const double v = row.values[c];
        if (std::isfinite(v)) object[columns[c]] = v;
        else object[columns[c]] = nullptr;  // JSON has no NaN or infinity
      }
    }
    out.push_back(std::move(object));
  }
  return out.dump(2) + "\n";
}

void MetricsWriter::close() {
  write_file_atomically(params_.path, params_.format == "json" ? to_json(columns_, rows_) : to_csv(columns_, rows_));
}

Metrics MetricsWriter::metrics() const {
  return {{{"rows_count", static_cast<double>(rows_.size())}}};
}

}  // namespace visionpipe::io
