// The "describe_fixture" plugin: one stage whose contract has everything the stage reference
// prints (a declared metric of each goal, a pattern name, an enum, a '|' that markdown must escape)
// and a packet type of its own. Built into its own folder, never installed, loaded by
// cli_test with --plugin-path.
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace describe_fixture {

using namespace visionpipe;

struct Tally {
  double value = 0.0;
};

}  // namespace describe_fixture

VISIONPIPE_PACKET_TYPE(describe_fixture::Tally, "describe_fixture.tally", "a running total, for the describe tests");

namespace describe_fixture {

class Probe final : public Stage {
 public:
  static constexpr std::string_view kName = "describe_fixture.probe";
  static constexpr std::string_view kSummary = "counts the frames it sees (describe tests)";
  static constexpr AnyInputPort kIn{"in", "anything"};
  static constexpr OutputPort<Tally> kTally{"tally", "frames seen so far"};

  struct Params {
    std::string mode = "a";
    int window = 3;
    static void declare(ParamBinder<Params>& b) {
      b.field("mode", &Params::mode, "a | b: which tally").choices({"a", "b"});
      b.field("window", &Params::window, "frames per window").range(1, 9).unit("frames");
    }
  };

  static Contract contract() {
    return Contract{}
        .input(kIn)
        .output(kTally)
        .metric("frames_count", "count", MetricGoal::kNone, "frames seen")
        .metric("frame{frame}_error_px", "px", MetricGoal::kLower, "error of one frame")
        .metric("recall_pct", "pct", MetricGoal::kHigher, "share of frames found");
  }
  explicit Probe(const Params&) {}

  void process(ProcessContext& ctx) override {
    ++frames_;
    ctx.put(kTally, Tally{static_cast<double>(frames_)});
  }
  Metrics metrics() const override {
    Metrics m;
    m.values["frames_count"] = static_cast<double>(frames_);
    return m;
  }

 private:
  int frames_ = 0;
};

}  // namespace describe_fixture

VISIONPIPE_PLUGIN("describe_fixture", "0.2.0", "fixture for the describe tests") {
  registrar.add_packet_type<describe_fixture::Tally>();
  registrar.add<describe_fixture::Probe>();
}
