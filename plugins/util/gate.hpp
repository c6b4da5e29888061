// util.gate — passes its input's packets on while open, holds them back while closed; a runtime
// profile opens and closes it between frames.
//
// Purpose: route a graph by a reading without a special case in the core. A pipeline's runtime
//          profiles (`profiles:`, a selector with hysteresis on a scalar) set `open`; the stages
//          after a closed gate are skipped for those frames (a required input is absent), so a
//          branch runs only in the mode that needs it: the service robot's head-stereo precise
//          localization runs once the ceiling camera puts the robot near the table, the coarse
//          branch always. The switch itself is the executor's (logged, counted in timing.json);
//          the gate counts what it passed and held. Packets pass as they are (no copy).
// Input:   packets  (the `type` parameter)  the packets to route.
// Output:  packets  the same packets, while open.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe util.gate`.
//
//   - id: gate_left
//     stage: util.gate
//     params: {type: image, open: false}      # profiles: {precise: {gate_left.open: true}}
//     inputs: {packets: scene.image.0}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::util {

class Gate final : public Stage {
 public:
  static constexpr std::string_view kName = "util.gate";
  static constexpr std::string_view kSummary =
      "passes its input's packets while open, holds them while closed (set between frames by runtime profiles)";
  static constexpr AnyInputPort kIn{.name = "packets", .doc = "the packets to route", .type_param = "type"};
  static constexpr TypedByParamOutputPort kOut{"packets", "the same packets, while the gate is open", "type"};

  struct Params {
    std::string type = "image";
    bool open = true;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit Gate(const Params& params) : params_(params) {}
  void reconfigure(const OpenContext& ctx, const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t passed_ = 0;
  std::uint64_t held_ = 0;
  std::uint64_t opened_ = 0;
  std::uint64_t closed_ = 0;
};

}  // namespace visionpipe::util
