#include "signal_stage.hpp"

#include <algorithm>
#include <cmath>

#include "seeded_gaussian.hpp"

namespace visionpipe::sim {

void SignalStage::Params::declare(ParamBinder<Params>& b) {
  b.field("start", &Params::start, "level before change_frame, in `unit`").range(-1e12, 1e12);
  b.field("end", &Params::end, "level from change_frame + ramp_frames on, in `unit`").range(-1e12, 1e12);
  b.field("change_frame", &Params::change_frame, "first reading of the change").unit("frames").range(0, 1e9);
  b.field("ramp_frames", &Params::ramp_frames, "readings the ramp from start to end takes; 0 = a step")
      .unit("frames").range(0, 1e9);
  b.field("noise_sigma", &Params::noise_sigma, "standard deviation of the Gaussian noise, in `unit`; 0 = none")
      .range(0, 1e12);
  b.field("seed", &Params::seed, "seed of the noise: one seed, the same readings").range(0, 2147483647);
  b.field("count", &Params::count, "readings before the end of the stream").unit("frames").range(1, 1e9);
  b.field("rate_hz", &Params::rate_hz, "readings per second: reading k is stamped k / rate_hz").unit("Hz")
      .range(1e-3, 1e6);
  b.field("unit", &Params::unit, "unit of the readings (e.g. bar), carried by each packet");
}

double SignalStage::level(const Params& p, std::uint64_t k) {
  const double frame = static_cast<double>(k);
  if (frame < p.change_frame) return p.start;
  if (p.ramp_frames == 0) return p.end;
  const double t = std::min(1.0, (frame - p.change_frame) / static_cast<double>(p.ramp_frames));
  return p.start + t * (p.end - p.start);
}

std::optional<std::int64_t> SignalStage::next_timestamp_ns() {
  if (frames_ >= static_cast<std::uint64_t>(params_.count)) return std::nullopt;
  return static_cast<std::int64_t>(std::llround(static_cast<double>(frames_) / params_.rate_hz * 1e9));
}

void SignalStage::process(ProcessContext& ctx) {
  const std::optional<std::int64_t> now = next_timestamp_ns();
  if (!now) {
    ctx.end_of_stream();
    return;
  }
  ctx.set_timestamp_ns(*now);
  double value = level(params_, frames_);
  if (params_.noise_sigma > 0) {
    const double noise = seeded_gaussian(random_);
    value += params_.noise_sigma * noise;
  }
  ctx.put(kValue, Scalar{value, params_.unit});
  ++frames_;
}

Metrics SignalStage::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  return m;
}

}  // namespace visionpipe::sim
