// Benchmark of the sim.scene renderer (Google Benchmark, target visionpipe_sim_bench).
//
// Measures whole frames as the stage renders them (all cameras, disparity, ground truth):
//   BM_StereoPair640   a textured 640x480 stereo scene (floor, walls, a ball, a box, a cup) — the
//                      issue's goal is >= 30 pairs/s on a 2-core machine
//   BM_StereoPair2448  shipped scenario 1 (static target, 2448x2048 pair)
// items_per_second = stereo pairs per second (wall clock, all threads); CPU = process CPU time.
//   <build>/bin/visionpipe_sim_bench   (threads:1 runs show the single-core cost)
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include <opencv2/core/utility.hpp>

#include "scene.hpp"
#include "simulator.hpp"

namespace {

using namespace visionpipe::sim;

const char* kStereo640 = R"(
name: bench-stereo-640
fps: 30
frames: 300
rig:
  trajectory: {type: circle, center: [0, 0, 0.5], radius: 0.2, period_s: 10, facing: fixed}
  cameras:
    - {name: left, intrinsics: {fx: 500, fy: 500, cx: 319.5, cy: 239.5, width: 640, height: 480}, pose: {position: [0, 0.06, 0]}}
    - {name: right, intrinsics: {fx: 500, fy: 500, cx: 319.5, cy: 239.5, width: 640, height: 480}, pose: {position: [0, -0.06, 0]}}
  stereo_pairs: [{left: left, right: right}]
objects:
  - {name: ball, type: sphere, radius: 0.1, pose: {position: [1.5, 0.2, 0.5]},
     material: {color: orange, texture: {type: noise, color2: [120, 60, 10], scale: 0.02, octaves: 2}}}
  - {name: crate, type: box, size: [0.3, 0.3, 0.3], pose: {position: [2.2, -0.4, 0.15], yaw_deg: 25},
     material: {color: [150, 110, 60], texture: {type: checker_noise, size: 0.05, color2: [100, 70, 40], scale: 0.01}}}
  - {name: cup, type: cylinder, radius: 0.05, height: 0.12, pose: {position: [1.2, -0.15, 0.06]},
     material: {color: white, texture: {type: noise, color2: [150, 150, 170], scale: 0.01}}}
  - {name: floor, type: plane,
     material: {color: [170, 160, 140], texture: {type: checker_noise, size: 0.2, color2: [120, 110, 95], scale: 0.02, amount: 0.4}}}
  - {name: wall, type: plane, pose: {position: [3, 0, 0], pitch_deg: -90},
     material: {color: [210, 205, 195], texture: {type: noise, color2: [70, 75, 90], scale: 0.03, octaves: 3}}}
)";

void render_frames(benchmark::State& state, const Simulator& sim) {
  int frame = 0;
  for (auto _ : state) {
    SimFrame f = sim.render(frame);
    benchmark::DoNotOptimize(f.views[0].image.data);
    frame = (frame + 1) % sim.scene().frames;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["threads"] = cv::getNumThreads();
}

// Args: antialias (0 off, 1 edges = the default, 2 all), threads (0 = OpenCV's default).
void BM_StereoPair640(benchmark::State& state) {
  RenderSettings settings;
  settings.antialias = static_cast<RenderSettings::Antialias>(state.range(0));
  const int threads_before = cv::getNumThreads();
  if (state.range(1) > 0) cv::setNumThreads(static_cast<int>(state.range(1)));
  const Simulator sim(parse_scene(kStereo640, "bench-stereo-640.yaml"), settings);
  render_frames(state, sim);
  cv::setNumThreads(threads_before);
}
BENCHMARK(BM_StereoPair640)
    ->ArgNames({"antialias", "threads"})
    ->Args({1, 0})->Args({0, 0})->Args({2, 0})->Args({1, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_StereoPair2448(benchmark::State& state) {
  const Simulator sim(load_scene(VISIONPIPE_SOURCE_DIR "/share/scenes/static_target.yaml"), RenderSettings{});
  render_frames(state, sim);
}
BENCHMARK(BM_StereoPair2448)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
