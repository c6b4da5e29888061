// The "test_crash" plugin: crash.on_frame, a sink for any packet that crashes the process at frame
// at_frame (a segfault or an abort): for compare's crash isolation. Built into its own folder
// (<build>/test-plugins-crash-in-process), never among the real plugins, never installed.
//
//   - id: crash
//     stage: crash.on_frame
//     params: {at_frame: 0, how: segv}
//     inputs: {in: source.image}
#include <visionpipe/visionpipe.hpp>

#include "crash.hpp"

namespace {

using namespace visionpipe;

class CrashOnFrame final : public Stage {
 public:
  static constexpr std::string_view kName = "crash.on_frame";
  static constexpr std::string_view kSummary = "crashes the process at a frame (segfault or abort)";
  static constexpr AnyInputPort kIn{"in", "any packet"};
  struct Params {
    int at_frame = 0;
    std::string how = "segv";
    static void declare(ParamBinder<Params>& b) {
      b.field("at_frame", &Params::at_frame, "frame whose process() crashes").min(0);
      b.field("how", &Params::how, "a segfault or an abort").choices({"segv", "abort"});
    }
  };
  static Contract contract() { return Contract{}.input(kIn); }
  explicit CrashOnFrame(const Params& p) : p_(p) {}
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() == static_cast<std::uint64_t>(p_.at_frame)) visionpipe_test::crash(p_.how);
  }

 private:
  Params p_;
};

}  // namespace

VISIONPIPE_PLUGIN("test_crash", "0.1.0", "a stage that crashes the process, for crash-isolation tests") {
  registrar.add<CrashOnFrame>();
}
