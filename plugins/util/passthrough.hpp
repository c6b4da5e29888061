// util.passthrough — forwards its input image unchanged (the same shared packet, no copy).
//
// Purpose: measure framework overhead (bench/executor_bench) and splice graphs while developing.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe util.passthrough`.
//
//   - id: pass
//     stage: util.passthrough
//     inputs: {image: camera.image}
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::util {

class Passthrough final : public Stage {
 public:
  static constexpr std::string_view kName = "util.passthrough";
  static constexpr std::string_view kSummary = "forwards its input image unchanged, without a copy";
  static constexpr InputPort<Image> kIn{"image", "any image"};
  static constexpr OutputPort<Image> kOut{"image", "the same image packet"};

  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };

  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Passthrough(const Params&) {}
  void process(ProcessContext& ctx) override;
};

}  // namespace visionpipe::util
