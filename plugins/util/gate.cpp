#include "gate.hpp"

namespace visionpipe::util {

void Gate::Params::declare(ParamBinder<Params>& b) {
  b.field("type", &Params::type, "the packet type routed (e.g. image, points3d): both ports' type, checked at validate")
      .check(checks::non_empty());
  b.field("open", &Params::open, "pass the packets on (true) or hold them back (false); a profile may set it")
      .reconfigurable();
}

Contract Gate::contract() {
  return Contract{}
      .input(kIn)
      .output(kOut)
      .metric("passed_count", "count", MetricGoal::kNone, "packets passed on (the gate open)")
      .metric("held_count", "count", MetricGoal::kNone, "packets held back (the gate closed)")
      .metric("opened_count", "count", MetricGoal::kNone, "times a profile opened the gate")
      .metric("closed_count", "count", MetricGoal::kNone, "times a profile closed the gate");
}

void Gate::reconfigure(const OpenContext& ctx, const Params& params) {
  if (params.open != params_.open) {
    ++(params.open ? opened_ : closed_);
    ctx.log(LogLevel::kInfo, params.open ? "gate opened" : "gate closed");
  }
  params_ = params;
}

void Gate::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  if (!in) return;
  if (!params_.open) {
    ++held_;
    return;
  }
  ++passed_;
  ctx.emit(kOut.name, *in);
}

Metrics Gate::metrics() const {
  Metrics m;
  m.values["passed_count"] = static_cast<double>(passed_);
  m.values["held_count"] = static_cast<double>(held_);
  m.values["opened_count"] = static_cast<double>(opened_);
  m.values["closed_count"] = static_cast<double>(closed_);
  return m;
}

}  // namespace visionpipe::util
