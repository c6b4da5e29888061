// io.positions_writer — writes the 3-D positions a stage produced, frame by frame, to CSV or JSON.
//
// Purpose: the localisation results of a run as a table people and scripts can read (the paper's
//          Table 3). Collected in memory and written atomically at close(), so a failed or
//          interrupted run leaves a complete file of the frames so far, never half a file.
// Ports:   in points (points3d)
// Params:  path    output_path  file to write, relative to the run's --output folder (required; not
//                               the run's own metrics.json / timing.json)
//          format  enum         csv | json                                        default csv
//          unit    enum         m | mm: unit of the coordinates written           default mm
// Formats: csv   header "frame_index,timestamp_ns,id,x_<unit>,y_<unit>,z_<unit>,frame"; one row per
//                point; id empty when the points carry no ids; numbers in shortest round-trip form.
//          json  {"unit": "mm", "frames": [{"frame_index": 0, "timestamp_ns": 0, "frame": "...",
//                 "points": [{"id": 0, "x": ..., "y": ..., "z": ...}]}]}; a frame without points has
//                an empty list; non-finite coordinates are null.
// Errors:  open: the path is the run's metrics.json or timing.json; close: the file cannot be
//          written (names it); process: ids and points of different lengths.
// Metrics: rows_count (points written), frames_count.
//
//   - id: positions
//     stage: io.positions_writer
//     params: {path: positions.csv, unit: mm}
//     inputs: {points: triangulate.points}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class PositionsWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.positions_writer";
  static constexpr std::string_view kSummary = "writes 3-D positions per frame to a CSV or JSON file at the end of the run";
  static constexpr InputPort<Points3D> kPoints{"points", "this frame's positions"};

  struct Params {
    std::string path;
    std::string format = "csv";
    std::string unit = "mm";
    static void declare(ParamBinder<Params>& b);
  };

  struct Row {
    std::uint64_t frame_index = 0;
    std::int64_t timestamp_ns = 0;
    Points3D points;
  };

  static Contract contract() { return Contract{}.input(kPoints); }
  explicit PositionsWriter(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

  // Formatting, exposed for tests. `scale` multiplies metres (1000 for mm).
  static std::string to_csv(const std::vector<Row>& rows, const std::string& unit, double scale);
  static std::string to_json(const std::vector<Row>& rows, const std::string& unit, double scale);

 private:
  Params params_;
  std::vector<Row> rows_;
};

}  // namespace visionpipe::io
