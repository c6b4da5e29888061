// The panoramic paper's four stereo pairs as one pipeline (pipelines/panoramic/pairs.yaml, one
// subgraph instance per pair of the rig: rectification, SGBM in the target's region, triangulation
// of the target, its error), at 640 x 480 per camera (tests/bench/panoramic_pairs/: the panoramic
// rig at that size), timed with --threads 1 and 2, each with the rig's distortion-free views passed
// through stereo.rectify and with them resampled as behind a real lens (Google Benchmark, target
// visionpipe_panoramic_pairs_bench).
//
// The pipeline runs as written (parsed, validated, run by the executor) except its `scene` node:
// the scene's two frames are rendered ONCE and a host stage replays them (image, boxes, positions
// as sim.scene's arrays, positions_body) for VISIONPIPE_PAIRS_BENCH_FRAMES frames (default 40), so ray casting is
// not timed. The pairs are independent, so two threads can run two pairs' SGBM at once (and
// OpenCV gets as many threads as the executor: --threads caps both).
// Counters: frames_per_s (wall), frame_ms, cpu_ms (process CPU per frame), mean_error_mm (pair0).
// After the runs: the speed-up threads 2 / threads 1 (the goal: >= 1.8x).
//
// Run: <build>/bin/visionpipe_panoramic_pairs_bench
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/pipeline.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/core/validate.hpp>
#include <visionpipe/visionpipe.hpp>

#include "pipeline_bench_support.hpp"
#include "scene.hpp"
#include "simulator.hpp"

namespace {

namespace fs = std::filesystem;
namespace core = visionpipe::core;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Points3D;
using visionpipe::ProcessContext;
using Clock = std::chrono::steady_clock;

struct RenderedFrame {
  std::vector<std::shared_ptr<const Image>> images;
  std::vector<std::shared_ptr<const Detections>> boxes;
  std::vector<std::shared_ptr<const Points3D>> positions;
  std::shared_ptr<const Points3D> positions_body;
};
std::vector<RenderedFrame> g_rendered;
double g_fps = 10;
std::uint64_t g_frames = 40;

class Replay final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<Image> kImage{"image", "camera k's image", true};
  static constexpr visionpipe::OutputPort<Detections> kBoxes{"boxes", "camera k's target boxes", true};
  static constexpr visionpipe::OutputPort<Points3D> kPositions{"positions", "targets in camera k's frame", true};
  static constexpr visionpipe::OutputPort<Points3D> kPositionsBody{"positions_body", "targets in the body frame"};
  void open(const visionpipe::OpenContext& ctx) override {
    const size_t cameras = g_rendered.front().images.size();
    ctx.set_output_size(kImage.name, cameras);
    ctx.set_output_size(kBoxes.name, cameras);
    ctx.set_output_size(kPositions.name, cameras);
  }
  // A timed source, as sim.scene is (the pipeline is timed): frame k at k / fps.
  std::optional<std::int64_t> next_timestamp_ns() override {
    if (next_ >= g_frames) return std::nullopt;
    return static_cast<std::int64_t>(static_cast<double>(next_) * 1e9 / g_fps);
  }
  void process(ProcessContext& ctx) override {
    if (next_ >= g_frames) return ctx.end_of_stream();
    const RenderedFrame& f = g_rendered[next_++ % g_rendered.size()];
    for (size_t c = 0; c < f.images.size(); ++c) {
      ctx.emit_at(kImage.name, c, visionpipe::Packet::share(f.images[c]));
      ctx.emit_at(kBoxes.name, c, visionpipe::Packet::share(f.boxes[c]));
      ctx.emit_at(kPositions.name, c, visionpipe::Packet::share(f.positions[c]));
    }
    ctx.emit(kPositionsBody.name, visionpipe::Packet::share(f.positions_body));
  }

 private:
  std::uint64_t next_ = 0;
};

core::Registry& registry() {
  static core::Registry* r = [] {
    auto* reg = new core::Registry();
    reg->load_directory(VISIONPIPE_PLUGIN_DIR);
    visionpipe::StageInfo info;
    info.name = "bench.replay";
    info.summary = "replays pre-rendered panoramic frames";
    info.contract =
        visionpipe::Contract{}.output(Replay::kImage).output(Replay::kBoxes).output(Replay::kPositions).output(Replay::kPositionsBody).timed_source();
    info.create = [](const visionpipe::ParamValues&) { return std::make_unique<Replay>(); };
    reg->add_stage(std::move(info));
    for (const auto& e : reg->errors()) std::cerr << "plugin load error: " << e.message << "\n";
    return reg;
  }();
  return *r;
}

void render_once(const std::string& scene_file) {
  if (!g_rendered.empty()) return;
  using namespace visionpipe::sim;
  Simulator sim(load_scene(scene_file), RenderSettings{});
  g_fps = sim.scene().fps;
  if (const char* env = std::getenv("VISIONPIPE_PAIRS_BENCH_FRAMES"); env && std::atoi(env) > 0)
    g_frames = static_cast<std::uint64_t>(std::atoi(env));
  std::cerr << "rendering " << sim.scene().frames << " frames of " << sim.scene().cameras.size()
            << " cameras (not timed)...\n";
  for (int k = 0; k < sim.scene().frames; ++k) {
    SimFrame f = sim.render(k);
    RenderedFrame out;
    for (size_t c = 0; c < f.views.size(); ++c) {
      const std::string& camera = sim.scene().cameras[c].name;
      out.images.push_back(std::make_shared<const Image>(Image{f.views[c].image, camera}));
      auto boxes = std::make_shared<Detections>();
      boxes->camera = camera;
      boxes->image_size = f.views[c].image.size();
      auto positions = std::make_shared<Points3D>();
      positions->frame = camera;
      for (const ObjectTruth& o : f.truth.objects) {
        positions->points.push_back(o.position_camera[c]);
        positions->ids.push_back(o.id);
        if (o.box[c]) boxes->items.push_back({*o.box[c], 1.0, o.id, o.name});
      }
      out.boxes.push_back(std::move(boxes));
      out.positions.push_back(std::move(positions));
    }
    auto body = std::make_shared<Points3D>();
    body->frame = "body";
    for (const ObjectTruth& o : f.truth.objects) {
      body->points.push_back(o.position_body);
      body->ids.push_back(o.id);
    }
    out.positions_body = std::move(body);
    g_rendered.push_back(std::move(out));
  }
}

std::map<int, double> g_frames_per_s;

void BM_PanoramicPairs(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const fs::path file = fs::path(VISIONPIPE_SOURCE_DIR) / "tests" / "bench" / "panoramic_pairs" / "pipeline.yaml";
  const fs::path out = fs::temp_directory_path() / ("vp-pairs-bench-" + std::to_string(::getpid()));
  const std::optional<core::ValidatedPipeline> replayed = visionpipe::bench::pipeline_with_replayed_scene(
      state, file, out, registry(), "bench.replay", [](const core::ResolvedNode& node) { render_once(std::get<std::string>(node.params.at("scene"))); });
  if (!replayed) return;
  core::ValidatedPipeline pipeline = *replayed;
  // resample = 1: every pair's rectified focal length one pixel longer (321 px), so that
  // stereo.rectify resamples both views as it must behind a real lens, instead of passing the
  // rig's already rectified pinhole views through.
  const bool resample = state.range(1) == 1;
  if (resample)
    for (auto& node : pipeline.nodes)
      if (node.id.size() > 8 && node.id.compare(node.id.size() - 8, 8, "/rectify") == 0)
        node.params.set("rectified_focal_px", 321.0);
  core::RunOptions options;
  options.output_dir = out;
  options.threads = threads;
  double frames = 0, wall_s = 0, cpu_s = 0, error_mm = -1;
  for (auto _ : state) {
    const double cpu0 = visionpipe::bench::cpu_seconds();
    const auto t0 = Clock::now();
    const core::RunResult run = core::run_pipeline(pipeline, registry(), options);
    wall_s += std::chrono::duration<double>(Clock::now() - t0).count();
    cpu_s += visionpipe::bench::cpu_seconds() - cpu0;
    if (!run.ok) {
      state.SkipWithError(run.failure->str().c_str());
      return;
    }
    frames += static_cast<double>(run.frames);
    if (auto it = run.metrics.find("pair0/evaluate"); it != run.metrics.end() && it->second.count("mean_error_mm"))
      error_mm = it->second.at("mean_error_mm");
  }
  std::error_code ec;
  fs::remove_all(out, ec);
  state.counters["frames_per_s"] = frames / wall_s;
  state.counters["frame_ms"] = 1e3 * wall_s / frames;
  state.counters["cpu_ms"] = 1e3 * cpu_s / frames;
  state.counters["mean_error_mm"] = error_mm;
  g_frames_per_s[threads + 10 * state.range(1)] = frames / wall_s;
}

// Args: threads, resample (0: the rig's pinhole views pass through stereo.rectify; 1: resampled).
BENCHMARK(BM_PanoramicPairs)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const int resample : {0, 1})
    if (g_frames_per_s.count(1 + 10 * resample) && g_frames_per_s.count(2 + 10 * resample))
      std::printf("\nfour pairs at 640x480, SGBM in the target's region, views %s: %.2f frames/s with 1 thread, "
                  "%.2f with 2: speed-up %.2fx (goal >= 1.8x)\n",
                  resample ? "resampled" : "passed through", g_frames_per_s[1 + 10 * resample],
                  g_frames_per_s[2 + 10 * resample], g_frames_per_s[2 + 10 * resample] / g_frames_per_s[1 + 10 * resample]);
  return 0;
}
