// io.metrics_writer — collects per-frame metrics into one CSV or JSON file.
//
// Purpose: a per-frame table of what metric stages measured (the run's metrics.json holds only
//          each stage's final figures). One row per frame that delivered a metrics packet:
//          frame_index, timestamp_ns, then one column per metric name, in the order the names
//          were first seen; a metric a frame did not report is an empty CSV cell, or absent from
//          that frame's JSON object. The file is written atomically at close(), so a run that
//          fails or is interrupted leaves a complete file of the frames so far, never half a file.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.metrics_writer`.
// Formats: csv   header "frame_index,timestamp_ns,<name>...", numbers in shortest round-trip form,
//                names quoted as RFC 4180 requires; NaN and infinities as nan, inf, -inf.
//          json  an array of objects, one per row: {"frame_index": 0, "timestamp_ns": 0,
//                "<name>": value, ...}; NaN and infinities as null.
// Errors:  open: the path is the run's metrics.json or timing.json; close: the file cannot be
//          written (names it). A metric named frame_index or timestamp_ns is refused.
//
//   - id: table
//     stage: io.metrics_writer
//     params: {path: per_frame.csv}
//     inputs: {metrics: stats.metrics}
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class MetricsWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.metrics_writer";
  static constexpr std::string_view kSummary = "writes per-frame metrics to a CSV or JSON file at the end of the run";
  static constexpr InputPort<Metrics> kMetrics{"metrics", "this frame's measurements"};

  struct Params {
    std::string path;
    std::string format = "csv";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kMetrics)
        .metric("rows_count", "count", MetricGoal::kNone, "rows written");
  }
  explicit MetricsWriter(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

  struct Row {
    std::uint64_t frame_index = 0;
    std::int64_t timestamp_ns = 0;
    std::vector<double> values;  // by column index (columns first seen later may be missing)
    std::vector<bool> present;   // whether this frame reported the column
  };
  // Formatting, exposed for tests.
  static std::string to_csv(const std::vector<std::string>& columns, const std::vector<Row>& rows);
  static std::string to_json(const std::vector<std::string>& columns, const std::vector<Row>& rows);

 private:
  Params params_;
  std::vector<std::string> columns_;          // metric names in first-seen order
  std::map<std::string, size_t> column_of_;   // name -> index in columns_
  std::vector<Row> rows_;
};

}  // namespace visionpipe::io
