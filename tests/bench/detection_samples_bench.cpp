// sim.detection_samples rendering speed: one 64x64 crop and one 640x480 frame per iteration, per
// water condition, through the generator directly (what the stage adds is one packet per port).
// There is no OpenCV equivalent to compare with.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "detection_samples.hpp"

namespace {

using namespace visionpipe::sim::detection;

void render(benchmark::State& state, bool frames) {
  GeneratorConfig c;
  c.frames = frames;
  c.waters = {static_cast<Water>(state.range(0))};
  const DetectionSampleGenerator g(c);
  std::uint64_t index = 0;
  for (auto _ : state) benchmark::DoNotOptimize(g.render(index++).image.data);
  const int pixels = frames ? c.width * c.height : c.crop_size * c.crop_size;
  state.SetItemsProcessed(state.iterations());
  state.counters["Mpixel/s"] =
      benchmark::Counter(static_cast<double>(pixels) * static_cast<double>(state.iterations()) / 1e6, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(name_of(c.waters[0])));
}

void BM_Crop64(benchmark::State& state) { render(state, false); }
void BM_Frame640x480(benchmark::State& state) { render(state, true); }

BENCHMARK(BM_Crop64)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Frame640x480)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
