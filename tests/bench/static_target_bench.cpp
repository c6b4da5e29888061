// The static-target paper's three localisation methods, timed per frame on the synthetic scenario
// (Google Benchmark, target visionpipe_static_target_bench).
//
// Each benchmark runs one of pipelines/static-target/{traditional, roi, pixel-offset,
// pixel-offset-rectified}.yaml exactly as
// written — parsed, validated and run by the executor — except its `scene` node: the frames of
// share/scenes/static_target.yaml are rendered ONCE (with the scene node's own antialias and
// samples) and a host stage replays them (image[0], image[1], positions[0], as sim.scene's arrays), so
// the ~3 s of ray casting per frame is not timed. One frame in flight at a time, so the wall time
// per frame is the latency of one localisation.
// Counters (per frame):
//   frame_ms     wall time of the run / frames (setup and close included)
//   stages_ms    sum of the executor's mean process() times of every node but the source: the work
//                of one localisation, as if its stages ran one after another
//   cpu_ms       process CPU time (all threads) / frames: less sensitive to other load on the machine
//   mean_error_mm, max_error_mm   eval.position's final metrics against the scene's ground truth
// After the runs, tables list the per-position errors, the per-stage times and the ratios the issue sets goals for
// (traditional / roi >= 5, pixel-offset mean error <= 2 mm, pixel-offset <= 100 ms per frame).
//
// Run: <build>/bin/visionpipe_static_target_bench [--benchmark_filter=pixel]
//      VISIONPIPE_STATIC_TARGET_FRAMES=n limits the frames (default: all 10 positions).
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
using visionpipe::Image;
using visionpipe::Points3D;
using visionpipe::ProcessContext;
using Clock = std::chrono::steady_clock;

const char* const kMethods[] = {"traditional", "roi", "pixel-offset", "pixel-offset-rectified"};

// ---- the rendered frames and the stage that replays them -----------------------------------------

struct Rendered {
  std::vector<std::shared_ptr<const Image>> left, right;
  std::vector<std::shared_ptr<const Points3D>> truth;
  double fps = 10;
};
Rendered g_frames;

class Replay final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<Image> kImage{"image", "left and right image", true};
  static constexpr visionpipe::OutputPort<Points3D> kTruth{"positions", "target positions, left camera", true};
  void open(const visionpipe::OpenContext& ctx) override {
    ctx.set_output_size(kImage.name, 2);
    ctx.set_output_size(kTruth.name, 1);
  }
  // A timed source, as sim.scene is (the pipeline is timed): frame k at k / fps.
  std::optional<std::int64_t> next_timestamp_ns() override {
    if (next_ >= g_frames.left.size()) return std::nullopt;
    return static_cast<std::int64_t>(static_cast<double>(next_) * 1e9 / g_frames.fps);
  }
  void process(ProcessContext& ctx) override {
    if (next_ >= g_frames.left.size()) return ctx.end_of_stream();
    const size_t k = next_++;
    ctx.emit_at(kImage.name, 0, visionpipe::Packet::share(g_frames.left[k]));
    ctx.emit_at(kImage.name, 1, visionpipe::Packet::share(g_frames.right[k]));
    ctx.emit_at(kTruth.name, 0, visionpipe::Packet::share(g_frames.truth[k]));
  }

 private:
  size_t next_ = 0;
};

core::Registry& registry() {
  static core::Registry* r = [] {
    auto* reg = new core::Registry();
    reg->load_directory(VISIONPIPE_PLUGIN_DIR);
    visionpipe::StageInfo info;
    info.name = "bench.replay";
    info.summary = "replays pre-rendered static-target frames";
    info.contract = visionpipe::Contract{}.output(Replay::kImage).output(Replay::kTruth).timed_source();
    info.create = [](const visionpipe::ParamValues&) { return std::make_unique<Replay>(); };
    reg->add_stage(std::move(info));
    for (const auto& e : reg->errors()) std::cerr << "plugin load error: " << e.message << "\n";
    return reg;
  }();
  return *r;
}

// Render the scene node's scenario once (the same for all three pipelines).
void render_once(const core::ResolvedNode& scene_node) {
  if (!g_frames.left.empty()) return;
  using namespace visionpipe::sim;
  const auto& params = scene_node.params;
  const std::string antialias = std::get<std::string>(params.at("antialias"));
  RenderSettings settings;
  settings.antialias = antialias == "off"   ? RenderSettings::Antialias::kOff
                       : antialias == "all" ? RenderSettings::Antialias::kAll
                                            : RenderSettings::Antialias::kEdges;
  settings.samples = static_cast<int>(std::get<std::int64_t>(params.at("samples")));
  Simulator sim(load_scene(std::get<std::string>(params.at("scene"))), settings);
  int frames = sim.scene().frames;
  if (const char* env = std::getenv("VISIONPIPE_STATIC_TARGET_FRAMES"); env && std::atoi(env) > 0)
    frames = std::min(frames, std::atoi(env));
  g_frames.fps = sim.scene().fps;
  std::cerr << "rendering " << frames << " static-target frames (not timed)...\n";
  for (int k = 0; k < frames; ++k) {
    SimFrame f = sim.render(k);
    g_frames.left.push_back(std::make_shared<const Image>(Image{f.views[0].image, sim.scene().cameras[0].name}));
    g_frames.right.push_back(std::make_shared<const Image>(Image{f.views[1].image, sim.scene().cameras[1].name}));
    auto truth = std::make_shared<Points3D>();
    truth->frame = sim.scene().cameras[0].name;
    for (const ObjectTruth& o : f.truth.objects) {
      truth->points.push_back(o.position_camera[0]);
      truth->ids.push_back(o.id);
    }
    g_frames.truth.push_back(std::move(truth));
  }
}

struct MethodResult {
  double frame_ms = 0, stages_ms = 0, cpu_ms = 0;
  std::vector<core::StageTiming> timing;     // the executor's per-node timing
  std::map<std::string, double> evaluation;  // eval.position's final metrics
  bool ok = false;
};
std::map<std::string, MethodResult> g_results;

void BM_StaticTarget(benchmark::State& state) {
  const std::string method = kMethods[state.range(0)];
  state.SetLabel(method);
  const fs::path file = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "static-target" / (method + ".yaml");
  const fs::path out = fs::temp_directory_path() / ("vp-static-target-bench-" + std::to_string(::getpid()));
  const std::optional<core::ValidatedPipeline> replayed = visionpipe::bench::pipeline_with_replayed_scene(
      state, file, out, registry(), "bench.replay", [](const core::ResolvedNode& node) { render_once(node); });
  if (!replayed) return;
  const core::ValidatedPipeline& pipeline = *replayed;
  core::RunOptions options;
  options.output_dir = out;
  options.max_frames_in_flight = 1;  // latency of one localisation, not throughput
  MethodResult result;
  double frames = 0, wall_s = 0, cpu_s = 0, stages = 0;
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
    for (const auto& t : run.timing)
      if (t.node_id != "scene") stages += t.total_ms;
    if (auto it = run.metrics.find("evaluate"); it != run.metrics.end()) result.evaluation = it->second;
    result.timing = run.timing;
  }
  std::error_code ec;
  fs::remove_all(out, ec);
  result.frame_ms = 1e3 * wall_s / frames;
  result.stages_ms = stages / frames;
  result.cpu_ms = 1e3 * cpu_s / frames;
  result.ok = true;
  state.counters["frame_ms"] = result.frame_ms;
  state.counters["stages_ms"] = result.stages_ms;
  state.counters["cpu_ms"] = result.cpu_ms;
  for (const char* name : {"mean_error_mm", "max_error_mm"})
    if (result.evaluation.count(name)) state.counters[name] = result.evaluation.at(name);
  g_results[method] = result;
}

BENCHMARK(BM_StaticTarget)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void print_summary() {
  if (g_results.empty()) return;
  std::printf("\nstatic-target, %zu frames; errors in mm, times in ms per frame\n", g_frames.left.size());
  std::printf("%-22s %9s %9s %9s %9s %9s %9s\n", "method", "mean_err", "rmse", "max_err", "frame_ms", "stages_ms",
              "cpu_ms");
  for (const char* method : kMethods) {
    auto it = g_results.find(method);
    if (it == g_results.end() || !it->second.ok) continue;
    const auto& r = it->second;
    const auto value = [&](const char* name) { return r.evaluation.count(name) ? r.evaluation.at(name) : -1.0; };
    std::printf("%-22s %9.3f %9.3f %9.3f %9.1f %9.1f %9.1f\n", method, value("mean_error_mm"), value("rmse_mm"),
                value("max_error_mm"), r.frame_ms, r.stages_ms, r.cpu_ms);
  }
  std::printf("\nerror per position (mm):\n%-22s", "method");
  for (size_t k = 0; k < g_frames.left.size(); ++k) std::printf(" %7zu", k + 1);
  std::printf("\n");
  for (const char* method : kMethods) {
    auto it = g_results.find(method);
    if (it == g_results.end() || !it->second.ok) continue;
    std::printf("%-22s", method);
    for (size_t k = 0; k < g_frames.left.size(); ++k) {
      const auto e = it->second.evaluation.find("frame" + std::to_string(k) + "_error_mm");
      if (e == it->second.evaluation.end()) std::printf(" %7s", "miss");
      else std::printf(" %7.3f", e->second);
    }
    std::printf("\n");
  }
  std::printf("\nmean process() time per frame (ms), stages over 0.05 ms:\n");
  for (const char* method : kMethods) {
    auto it = g_results.find(method);
    if (it == g_results.end() || !it->second.ok) continue;
    std::printf("%-22s", method);
    for (const auto& t : it->second.timing)
      if (t.node_id != "scene" && t.mean_ms >= 0.05) std::printf(" %s %.1f", t.node_id.c_str(), t.mean_ms);
    std::printf("\n");
  }
  if (g_results.count("traditional") && g_results.count("roi"))
    std::printf("\ntraditional / roi: %.1fx (frame_ms), %.1fx (stages_ms); goal >= 5x\n",
                g_results["traditional"].frame_ms / g_results["roi"].frame_ms,
                g_results["traditional"].stages_ms / g_results["roi"].stages_ms);
  if (g_results.count("traditional") && g_results.count("pixel-offset"))
    std::printf("traditional / pixel-offset: %.1fx (frame_ms)\n",
                g_results["traditional"].frame_ms / g_results["pixel-offset"].frame_ms);
  std::printf("paper (real rig): mean error 8.63 / 8.36 / 3.62 mm, 6.91 / 6.61 / 4.66 s per localisation\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
