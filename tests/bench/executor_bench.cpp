// Framework overhead: a chain of 20 util.passthrough stages (the real plugin) moving one 1920x1080
// image per frame, against the same forwarding done directly, without the framework.
//
// Counters (per benchmark):
//   stage_us_p50  median per-frame latency from the source's emit to the sink, divided by the 21
//                 hops of the chain: the framework's cost per stage per frame (goal <= 20 us)
//   stage_us_p95  the same at the 95th percentile
//   frame_us      wall time per frame over the whole run (includes setup, open and close)
//   copies        frames whose image reached the sink with another data pointer (must be 0)
//
// BM_TimedReplay: a 20 Hz image source and a 200 Hz IMU source, both timed, replayed as fast as
// possible into a trivial stage that takes each image with the IMU samples since the previous one
// (policy between), on one thread.
//   realtime_factor  recorded seconds replayed per wall-clock second (goal >= 50)
//   step_us          wall time per step of the replay clock (one step per distinct timestamp)
//
// Run: build/bin/visionpipe_executor_bench [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/visionpipe.hpp>

#include "host_stage.hpp"
#include "pipeline_builder.hpp"

namespace {

using vp_test::host_stage;

using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::ProcessContext;
using Clock = std::chrono::steady_clock;

constexpr int kPassthroughStages = 20;
constexpr int kHops = kPassthroughStages + 1;  // source -> 20 stages -> sink
constexpr std::uint64_t kFramesPerRun = 300;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// What the sink measured in one run.
struct SinkLog {
  std::shared_ptr<const Image> image;  // the one image every frame carries
  std::vector<double> latency_us;      // per frame, source emit -> sink
  std::uint64_t copies = 0;
};
SinkLog g_log;

// Emits the shared image, stamped with the time of emission, for kFramesPerRun frames.
class BenchSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<Image> kOut{"image", "the shared 1080p image"};
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() >= kFramesPerRun) return ctx.end_of_stream();
    ctx.set_timestamp_ns(now_ns());
    ctx.put_shared(kOut, g_log.image);
  }
};

class BenchSink final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<Image> kIn{"image", "the image"};
  void process(ProcessContext& ctx) override {
    const Packet* p = ctx.input(kIn.name);
    g_log.latency_us.push_back(static_cast<double>(now_ns() - p->timestamp_ns()) * 1e-3);
    if (p->as<Image>()->mat.data != g_log.image->mat.data) ++g_log.copies;
  }
};

// Timed sources for the replay benchmark: `period_ns` apart over kReplaySeconds of recording.
constexpr std::int64_t kReplaySeconds = 60;
class PeriodicSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<visionpipe::ImuSample> kOut{"out", "one sample per period"};
  explicit PeriodicSource(std::int64_t period_ns) : period_ns_(period_ns) {}
  std::optional<std::int64_t> next_timestamp_ns() override {
    if (next_ > kReplaySeconds * 1'000'000'000) return std::nullopt;
    return next_;
  }
  void process(ProcessContext& ctx) override {
    ctx.set_timestamp_ns(next_);
    next_ += period_ns_;
    ctx.put(kOut, visionpipe::ImuSample{});
  }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ = 0;
};

// Takes an image and the IMU batch since the previous image; counts what it got.
std::uint64_t g_replay_samples = 0;
class BatchConsumer final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<visionpipe::ImuSample> kImage{"image", "the 20 Hz trigger"};
  static constexpr visionpipe::InputPort<visionpipe::ImuSample> kImu{
      .name = "imu", .doc = "samples since the previous image", .required = false,
      .policy = visionpipe::InputPolicy::between()};
  void process(ProcessContext& ctx) override { g_replay_samples += ctx.packets(kImu.name).size(); }
};

visionpipe::core::Registry& registry() {
  static visionpipe::core::Registry* r = [] {
    auto* reg = new visionpipe::core::Registry();
    reg->load_file(std::filesystem::path(VISIONPIPE_PLUGIN_DIR) / "visionpipe-util.so");
    reg->add_stage(host_stage("bench.source", visionpipe::Contract{}.output(BenchSource::kOut),
                              [] { return std::make_unique<BenchSource>(); }));
    reg->add_stage(host_stage("bench.sink", visionpipe::Contract{}.input(BenchSink::kIn),
                              [] { return std::make_unique<BenchSink>(); }));
    reg->add_stage(host_stage("bench.camera_20hz", visionpipe::Contract{}.output(PeriodicSource::kOut).timed_source(),
                              [] { return std::make_unique<PeriodicSource>(50'000'000); }));
    reg->add_stage(host_stage("bench.imu_200hz", visionpipe::Contract{}.output(PeriodicSource::kOut).timed_source(),
                              [] { return std::make_unique<PeriodicSource>(5'000'000); }));
    reg->add_stage(host_stage("bench.batch_consumer",
                              visionpipe::Contract{}.input(BatchConsumer::kImage).input(BatchConsumer::kImu),
                              [] { return std::make_unique<BatchConsumer>(); }));
    for (const auto& e : reg->errors()) std::cerr << "plugin load error: " << e.message << "\n";
    return reg;
  }();
  return *r;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void start_log() {
  if (!g_log.image)
    g_log.image = std::make_shared<const Image>(Image{cv::Mat(1080, 1920, CV_8UC3, cv::Scalar(1, 2, 3)), "bench"});
  g_log.latency_us.clear();
  g_log.latency_us.reserve(kFramesPerRun * 64);
  g_log.copies = 0;
}

void report(benchmark::State& state, std::uint64_t frames, Clock::duration elapsed) {
  state.counters["stage_us_p50"] = percentile(g_log.latency_us, 0.50) / kHops;
  state.counters["stage_us_p95"] = percentile(g_log.latency_us, 0.95) / kHops;
  state.counters["copies"] = static_cast<double>(g_log.copies);
  state.counters["frame_us"] =
      frames ? std::chrono::duration<double, std::micro>(elapsed).count() / static_cast<double>(frames) : 0.0;
}

// Args: threads, frames in flight (0 = default 2 x threads).
void BM_ExecutorPassthroughChain(benchmark::State& state) {
  const auto threads = static_cast<int>(state.range(0));
  const auto in_flight = static_cast<size_t>(state.range(1));
  visionpipe_test::PipelineBuilder b(registry(), "bench");
  b.node("camera", "bench.source");
  std::string previous = "camera.image";
  for (int k = 0; k < kPassthroughStages; ++k) {
    const std::string id = "pass" + std::to_string(k);
    b.node(id, "util.passthrough", {}, {{"image", previous}});
    previous = id + ".image";
  }
  b.node("sink", "bench.sink", {}, {{"image", previous}});

  start_log();
  std::uint64_t frames = 0;
  const auto started = Clock::now();
  for (auto _ : state) {
    visionpipe::core::RunOptions options;
    options.threads = threads;
    options.max_frames_in_flight = in_flight;
    const auto result = visionpipe::core::run_pipeline(b.pipeline(), registry(), options);
    if (!result.ok) {
      state.SkipWithError(result.failure->str().c_str());
      return;
    }
    frames += result.frames;
  }
  report(state, frames, Clock::now() - started);
}
BENCHMARK(BM_ExecutorPassthroughChain)
    ->ArgNames({"threads", "in_flight"})
    ->Args({1, 1})   // pure latency: one frame at a time, no queueing behind other frames
    ->Args({2, 0})   // pipelined on both cores
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_TimedReplay(benchmark::State& state) {
  visionpipe_test::PipelineBuilder b(registry(), "replay");
  b.node("camera", "bench.camera_20hz");
  b.node("imu", "bench.imu_200hz");
  b.node("consume", "bench.batch_consumer", {}, {{"image", "camera.out"}, {"imu", "imu.out"}});
  visionpipe::core::ValidatedPipeline pipeline = b.pipeline();
  pipeline.timed = true;
  for (auto& in : pipeline.nodes.back().inputs)
    if (in.port == "imu") in.policy = visionpipe::InputPolicy::between();
  std::uint64_t steps = 0;
  g_replay_samples = 0;
  const auto started = Clock::now();
  for (auto _ : state) {
    visionpipe::core::RunOptions options;
    options.threads = 1;
    const auto result = visionpipe::core::run_pipeline(pipeline, registry(), options);
    if (!result.ok) {
      state.SkipWithError(result.failure->str().c_str());
      return;
    }
    steps += result.frames;
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  state.counters["realtime_factor"] = static_cast<double>(state.iterations() * kReplaySeconds) / wall_s;
  state.counters["step_us"] = steps ? wall_s * 1e6 / static_cast<double>(steps) : 0.0;
  state.counters["imu_per_image"] =
      static_cast<double>(g_replay_samples) / static_cast<double>(state.iterations() * (kReplaySeconds * 20 + 1));
}
BENCHMARK(BM_TimedReplay)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same work without the framework: forward the packet envelope through 20 calls.
void BM_DirectPassthroughChain(benchmark::State& state) {
  start_log();
  std::uint64_t frames = 0;
  const auto started = Clock::now();
  for (auto _ : state) {
    for (std::uint64_t f = 0; f < kFramesPerRun; ++f) {
      Packet p = Packet::share(g_log.image, f, now_ns());
      for (int k = 0; k < kPassthroughStages; ++k) {
        Packet next = p;  // what util.passthrough does: forward the shared packet
        benchmark::DoNotOptimize(next);
        p = std::move(next);
      }
      g_log.latency_us.push_back(static_cast<double>(now_ns() - p.timestamp_ns()) * 1e-3);
      if (p.as<Image>()->mat.data != g_log.image->mat.data) ++g_log.copies;
    }
    frames += kFramesPerRun;
  }
  report(state, frames, Clock::now() - started);
}
BENCHMARK(BM_DirectPassthroughChain)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
