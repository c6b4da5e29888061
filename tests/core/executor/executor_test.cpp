// Executor semantics: parallel branches, pipelining, same-frame inputs, order and determinism
// across thread counts, bounded memory, failures, stop requests, trace and report files, zero-copy.
//
// Pipelines are built by hand (PipelineBuilder) from the test plugin's stages, the real util
// plugin and a few stages registered by this program, so that these tests exercise the executor
// alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/visionpipe.hpp>

#include "host_stage.hpp"
#include "pipeline_builder.hpp"
#include "test_number.hpp"

namespace {

using vp_test::host_stage;

namespace fs = std::filesystem;
using visionpipe::Contract;
using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::ParamValue;
using visionpipe::ProcessContext;
using visionpipe::core::Registry;
using visionpipe::core::RunOptions;
using visionpipe::core::RunResult;
using visionpipe_test::PipelineBuilder;
using visionpipe_test::TestNumber;
using Params = std::map<std::string, ParamValue>;
using Inputs = std::map<std::string, std::string>;

ParamValue i64(std::int64_t v) { return v; }
ParamValue str(const std::string& s) { return s; }

// --- stages registered by this program --------------------------------------------------------

// What the host stages saw; reset by each test that uses them.
struct HostLog {
  std::mutex mutex;
  std::vector<const void*> image_data;      // cv::Mat data pointer per frame, at the sink
  std::vector<const void*> image_payloads;  // Packet::payload_address per frame, at the sink
  std::vector<std::uint64_t> even_frames;   // frames the "every other frame" stage forwarded
  int optional_calls = 0;                   // process() calls of host.optional_pair
  int optional_present = 0;                 // ... in which its optional input was present
  void clear() {
    std::lock_guard lock(mutex);
    image_data.clear();
    image_payloads.clear();
    even_frames.clear();
    optional_calls = optional_present = 0;
  }
};
HostLog g_host_log;

// One shared 64x48 image, emitted every frame without a copy.
std::shared_ptr<const Image> g_fixed_image;

// Source: emits g_fixed_image for 5 frames.
class FixedImageSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<Image> kOut{"image", "the shared image"};
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() >= 5) return ctx.end_of_stream();
    ctx.put_shared(kOut, g_fixed_image);
  }
};

// Sink: logs the image data pointer and payload address it received.
class ImageProbe final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<Image> kIn{"image", "an image"};
  void process(ProcessContext& ctx) override {
    const Packet* p = ctx.input(kIn.name);
    std::lock_guard lock(g_host_log.mutex);
    g_host_log.image_data.push_back(p->as<Image>()->mat.data);
    g_host_log.image_payloads.push_back(p->payload_address());
  }
};

// Forwards a test.number on even frames only: downstream required inputs are absent on odd ones.
class EvenFramesOnly final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr visionpipe::OutputPort<TestNumber> kOut{"out", "the number, even frames only"};
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() % 2) return;
    {
      std::lock_guard lock(g_host_log.mutex);
      g_host_log.even_frames.push_back(ctx.frame_index());
    }
    ctx.emit(kOut.name, *ctx.input(kIn.name));
  }
};

// A required input `a` and an optional input `b`.
class OptionalPair final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<TestNumber> kA{"a", "required", true};
  static constexpr visionpipe::InputPort<TestNumber> kB{"b", "optional", false};
  void process(ProcessContext& ctx) override {
    std::lock_guard lock(g_host_log.mutex);
    ++g_host_log.optional_calls;
    if (ctx.input(kB.name)) ++g_host_log.optional_present;
  }
};

// Breaks the emit rules in the way chosen by its name.
class BadEmitter final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<TestNumber> kIn{"in", "a number"};
  static constexpr visionpipe::OutputPort<TestNumber> kOut{"out", "a number"};
  explicit BadEmitter(std::string how) : how_(std::move(how)) {}
  void process(ProcessContext& ctx) override {
    if (how_ == "undeclared_port") ctx.emit("nope", *ctx.input(kIn.name));
    if (how_ == "wrong_type") ctx.put_shared(visionpipe::OutputPort<Image>{"out", ""}, g_fixed_image);
    if (how_ == "twice") {
      ctx.emit(kOut.name, *ctx.input(kIn.name));
      ctx.emit(kOut.name, *ctx.input(kIn.name));
    }
  }

 private:
  std::string how_;
};

class ExecutorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = std::make_unique<Registry>();
    registry_->load_file(fs::path(VISIONPIPE_TEST_PLUGIN_DIR) / "visionpipe-test.so");
    registry_->load_file(fs::path(VISIONPIPE_PLUGIN_DIR) / "visionpipe-util.so");
    g_fixed_image = std::make_shared<const Image>(Image{cv::Mat(48, 64, CV_8UC1, cv::Scalar(7)), "fixed"});
    using visionpipe::StageInfo;
    registry_->add_stage(host_stage("host.fixed_image", Contract{}.output(FixedImageSource::kOut),
                                    [] { return std::make_unique<FixedImageSource>(); }));
    registry_->add_stage(host_stage("host.image_probe", Contract{}.input(ImageProbe::kIn),
                                    [] { return std::make_unique<ImageProbe>(); }));
    registry_->add_stage(host_stage("host.even_only",
                                    Contract{}.input(EvenFramesOnly::kIn).output(EvenFramesOnly::kOut),
                                    [] { return std::make_unique<EvenFramesOnly>(); }));
    registry_->add_stage(host_stage("host.optional_pair",
                                    Contract{}.input(OptionalPair::kA).input(OptionalPair::kB),
                                    [] { return std::make_unique<OptionalPair>(); }));
    registry_->add_stage(host_stage("host.optional_only", Contract{}.input(OptionalPair::kB),
                                    [] { return std::make_unique<OptionalPair>(); }));
    for (const char* how : {"undeclared_port", "wrong_type", "twice"}) {
      registry_->add_stage(host_stage(std::string("host.bad_emit_") + how,
                                      Contract{}.input(BadEmitter::kIn).output(BadEmitter::kOut),
                                      [how] { return std::make_unique<BadEmitter>(how); }));
    }
    registry_->add_stage(host_stage("host.throw_on_construct", Contract{}.input(BadEmitter::kIn),
                                    []() -> std::unique_ptr<visionpipe::Stage> {
                                      VP_THROW("cannot construct: planned");
                                    }));
  }
  static void TearDownTestSuite() {
    registry_.reset();
    g_fixed_image.reset();
  }

  void SetUp() override {
    ASSERT_TRUE(registry_->errors().empty()) << registry_->errors().front().message;
    g_host_log.clear();
    scratch_ = fs::temp_directory_path() /
               ("vp_executor_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  PipelineBuilder builder() const { return PipelineBuilder(*registry_); }

  static RunResult run(const PipelineBuilder& b, RunOptions options = {}) {
    return visionpipe::core::run_pipeline(b.pipeline(), *registry_, options);
  }
  static RunOptions threads(int n) {
    RunOptions o;
    o.threads = n;
    return o;
  }

  static double metric(const RunResult& r, const std::string& node, const std::string& name) {
    auto n = r.metrics.find(node);
    if (n == r.metrics.end()) {
      ADD_FAILURE() << "no metrics for node '" << node << "'";
      return std::nan("");
    }
    auto m = n->second.find(name);
    if (m == n->second.end()) {
      ADD_FAILURE() << "node '" << node << "' has no metric '" << name << "'";
      return std::nan("");
    }
    return m->second;
  }

  static std::string read_file(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  static inline std::unique_ptr<Registry> registry_;
  fs::path scratch_;
};

std::string failure_text(const RunResult& r) { return r.failure ? r.failure->str() : "(no failure)"; }

// --- parallelism ----------------------------------------------------------------------------

// Parallelism is tested by stages that wait for each other inside process() (test.meet), not by
// wall time: on a busy machine a timing comparison says more about the other processes than about
// the executor. Run serially, every meeting would time out.
TEST_F(ExecutorTest, IndependentBranchesRunInParallel) {
  constexpr int kFrames = 4;
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(kFrames)}})
      .node("a", "test.meet", {{"group", str("branches")}}, {{"in", "src.value"}})
      .node("b", "test.meet", {{"group", str("branches")}}, {{"in", "src.value"}})
      .node("sum", "test.add", {}, {{"a", "a.out"}, {"b", "b.out"}})
      .node("sink", "test.record", {}, {{"in", "sum.sum"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, static_cast<std::uint64_t>(kFrames));
  // On every frame, branches a and b were in process() at the same time.
  for (const char* node : {"a", "b"}) {
    EXPECT_EQ(metric(r, node, "met"), kFrames) << node;
    EXPECT_EQ(metric(r, node, "missed"), 0) << node;
  }
}

TEST_F(ExecutorTest, ConsecutiveStagesArePipelined) {
  constexpr int kFrames = 6;
  // b works on frame k while a already works on frame k+1: a meets on key k+1 at frame k+1, b on
  // key k+1 at frame k (a's frame 0 and b's last frame have no partner and pass straight through).
  auto chain = builder();
  chain.node("src", "test.counter", {{"count", i64(kFrames)}})
      .node("a", "test.meet", {{"group", str("pipeline")}, {"from_frame", i64(1)}}, {{"in", "src.value"}})
      .node("b", "test.meet",
            {{"group", str("pipeline")}, {"key_offset", i64(1)}, {"to_frame", i64(kFrames - 2)}},
            {{"in", "a.out"}})
      .node("sink", "test.record", {}, {{"in", "b.out"}});
  const RunResult r = run(chain, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(metric(r, "sink", "frames_count"), kFrames);
  EXPECT_EQ(metric(r, "sink", "order_violations"), 0);
  for (const char* node : {"a", "b"}) {
    EXPECT_EQ(metric(r, node, "met"), kFrames - 1) << node;
    EXPECT_EQ(metric(r, node, "missed"), 0) << node;
  }
}

// --- frames, order, determinism ---------------------------------------------------------------

TEST_F(ExecutorTest, MultiInputStageReceivesOneFramesPackets) {
  // The branch through `slow` lags behind by a random amount per frame; `sum` must still pair
  // packets of one frame (test.add throws otherwise) and the values prove it: 2k + k = 3k.
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(60)}})
      .node("slow", "test.sleep", {{"ms", 0.0}, {"jitter_ms", 2.0}}, {{"in", "src.value"}})
      .node("double", "test.scale", {{"factor", 2.0}}, {{"in", "slow.out"}})
      .node("sum", "test.add", {}, {{"a", "double.out"}, {"b", "src.value"}})
      .node("sink", "test.record", {{"write_file", true}, {"file", str((scratch_ / "r.txt").string())}},
            {{"in", "sum.sum"}});
  const RunResult r = run(b, threads(4));
  ASSERT_TRUE(r.ok) << failure_text(r);
  std::istringstream lines(read_file(scratch_ / "r.txt"));
  std::uint64_t frame = 0, expected_frame = 0;
  double value = 0;
  while (lines >> frame >> value) {
    EXPECT_EQ(frame, expected_frame);
    EXPECT_DOUBLE_EQ(value, 3.0 * static_cast<double>(frame));
    ++expected_frame;
  }
  EXPECT_EQ(expected_frame, 60u);
}

// Two jittered branches joined, a stateful running sum and an order checker.
PipelineBuilder order_pipeline(PipelineBuilder b, const fs::path& file) {
  b.node("src", "test.counter", {{"count", i64(40)}, {"start", 1.0}, {"step", 0.5}})
      .node("j1", "test.sleep", {{"ms", 0.0}, {"jitter_ms", 1.5}}, {{"in", "src.value"}})
      .node("j2", "test.sleep", {{"ms", 0.0}, {"jitter_ms", 1.5}}, {{"in", "src.value"}})
      .node("sum", "test.add", {}, {{"a", "j1.out"}, {"b", "j2.out"}})
      .node("running", "test.scale", {{"factor", 0.5}, {"accumulate", true}}, {{"in", "sum.sum"}})
      .node("check", "test.order_check", {}, {{"in", "running.out"}})
      .node("sink", "test.record", {{"write_file", true}, {"file", str(file.string())}},
            {{"in", "running.out"}});
  return b;
}

class ExecutorThreadsTest : public ExecutorTest, public ::testing::WithParamInterface<int> {};

TEST_P(ExecutorThreadsTest, StagesSeeFramesInIncreasingOrder) {
  const RunResult r = run(order_pipeline(builder(), scratch_ / "r.txt"), threads(GetParam()));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, 40u);
  EXPECT_EQ(metric(r, "sink", "frames_count"), 40);
  EXPECT_EQ(metric(r, "sink", "order_violations"), 0);
  EXPECT_EQ(metric(r, "check", "process_calls"), 40);
  for (const auto& t : r.timing) EXPECT_EQ(t.frames, 40u) << t.node_id;  // not the end-of-stream call
}

INSTANTIATE_TEST_SUITE_P(Threads, ExecutorThreadsTest, ::testing::Values(1, 2, 4),
                         [](const auto& info) { return "threads_" + std::to_string(info.param); });

TEST_F(ExecutorTest, ResultsAreIdenticalForAnyThreadCount) {
  std::vector<std::string> files;
  std::vector<double> hashes;
  for (int n : {1, 2, 4}) {
    const fs::path file = scratch_ / ("r" + std::to_string(n) + ".txt");
    const RunResult r = run(order_pipeline(builder(), file), threads(n));
    ASSERT_TRUE(r.ok) << failure_text(r);
    files.push_back(read_file(file));
    hashes.push_back(metric(r, "sink", "sequence_hash"));
  }
  ASSERT_FALSE(files[0].empty());
  EXPECT_EQ(files[0], files[1]);
  EXPECT_EQ(files[0], files[2]);
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
  // The running sum of (start + step k) * 2 * 0.5 over 40 frames: the last line holds it.
  double expected = 0;
  for (int k = 0; k < 40; ++k) expected += 1.0 + 0.5 * k;
  EXPECT_NE(files[0].find("39 " + std::to_string(static_cast<int>(expected))), std::string::npos) << files[0];
}

TEST_F(ExecutorTest, RunEndsWhenEverySourceEndsAndCountsOnlyProducingFrames) {
  auto b = builder();
  b.node("short", "test.counter", {{"count", i64(3)}})
      .node("long", "test.counter", {{"count", i64(7)}})
      .node("s1", "test.record", {}, {{"in", "short.value"}})
      .node("s2", "test.record", {}, {{"in", "long.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, 7u);  // frames after both ended produced nothing and are not counted
  EXPECT_EQ(metric(r, "s1", "frames_count"), 3);
  EXPECT_EQ(metric(r, "s2", "frames_count"), 7);
  EXPECT_EQ(metric(r, "short", "process_calls"), 4);  // 3 values, then end of stream once
}

TEST_F(ExecutorTest, MaxFramesStopsTheRun) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(1000)}}).node("sink", "test.record", {}, {{"in", "src.value"}});
  RunOptions options = threads(2);
  options.max_frames = 12;
  const RunResult r = run(b, options);
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, 12u);
  EXPECT_EQ(metric(r, "sink", "frames_count"), 12);
  EXPECT_EQ(metric(r, "sink", "last_frame"), 11);
}

TEST_F(ExecutorTest, AStageEndingTheRunFinishesTheFramesInFlightAndTheRunSucceeds) {
  for (int n : {1, 2, 4}) {
    auto b = builder();
    b.node("src", "test.counter", {{"count", i64(1000)}})
        .node("sink", "test.record", {{"end_run_at", i64(5)}}, {{"in", "src.value"}});
    const RunResult r = run(b, threads(n));
    ASSERT_TRUE(r.ok) << failure_text(r);
    EXPECT_FALSE(r.interrupted);
    // No new frame after the request; those already started are processed, none dropped.
    const double seen = metric(r, "sink", "frames_count");
    EXPECT_GE(seen, 6) << n << " threads";
    EXPECT_LT(seen, 1000) << n << " threads";
    EXPECT_EQ(metric(r, "sink", "last_frame"), seen - 1);
    EXPECT_EQ(static_cast<double>(r.frames), seen);
    EXPECT_EQ(metric(r, "sink", "close_calls"), 1);
  }
}

TEST_F(ExecutorTest, AbsentRequiredInputSkipsTheStageForThatFrame) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(10)}})
      .node("even", "host.even_only", {}, {{"in", "src.value"}})
      .node("sum", "test.add", {}, {{"a", "even.out"}, {"b", "src.value"}})
      .node("sink", "test.record", {}, {{"in", "sum.sum"}})
      .node("all", "test.record", {}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, 10u);
  EXPECT_EQ(metric(r, "sum", "process_calls"), 5);  // odd frames: input a absent, not called
  EXPECT_EQ(metric(r, "sink", "frames_count"), 5);
  EXPECT_EQ(metric(r, "all", "frames_count"), 10);
  EXPECT_EQ(metric(r, "sink", "value_sum"), 2 * (0 + 2 + 4 + 6 + 8));
}

TEST_F(ExecutorTest, AbsentOptionalInputStillCallsTheStage) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(10)}})
      .node("even", "host.even_only", {}, {{"in", "src.value"}})
      .node("pair", "host.optional_pair", {}, {{"a", "src.value"}, {"b", "even.out"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(g_host_log.optional_calls, 10);
  EXPECT_EQ(g_host_log.optional_present, 5);
}

TEST_F(ExecutorTest, NodeWithNoConnectedInputIsNeverCalled) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(6)}})
      .node("lonely", "host.optional_only")
      .node("sink", "test.record", {}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(r.frames, 6u);
  EXPECT_EQ(g_host_log.optional_calls, 0);
  EXPECT_EQ(metric(r, "sink", "frames_count"), 6);
}

TEST_F(ExecutorTest, ProgressCallbackCountsFinishedFrames) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(25)}}).node("sink", "test.record", {}, {{"in", "src.value"}});
  std::atomic<std::uint64_t> calls{0}, largest{0};
  RunOptions options = threads(2);
  options.on_frame_done = [&](std::uint64_t done) {
    ++calls;
    std::uint64_t prev = largest.load();
    while (done > prev && !largest.compare_exchange_weak(prev, done)) {
    }
  };
  const RunResult r = run(b, options);
  ASSERT_TRUE(r.ok) << failure_text(r);
  EXPECT_EQ(calls.load(), 25u);
  EXPECT_EQ(largest.load(), 25u);
}

// --- memory -----------------------------------------------------------------------------------

TEST_F(ExecutorTest, MemoryStaysBoundedOnALongStream) {
  // 2000 images of 1 MB through a slow sink: without back-pressure the source would run ahead
  // and hold hundreds of them.
  auto b = builder();
  b.node("camera", "test.image_source",
         {{"width", i64(1024)}, {"height", i64(1024)}, {"count", i64(2000)}, {"count_live", true}})
      .node("sink", "test.record", {{"sleep_ms", 0.2}}, {{"in", "camera.image"}});
  for (size_t in_flight : {size_t{0}, size_t{3}}) {
    RunOptions options = threads(2);
    options.max_frames_in_flight = in_flight;
    const RunResult r = run(b, options);
    ASSERT_TRUE(r.ok) << failure_text(r);
    EXPECT_EQ(r.frames, 2000u);
    const double limit = in_flight ? static_cast<double>(in_flight) : 2.0 * 2;  // default: 2 x threads
    EXPECT_LE(metric(r, "camera", "max_live_images"), limit) << "frames in flight " << limit;
    EXPECT_GE(metric(r, "camera", "max_live_images"), 1);
    EXPECT_EQ(metric(r, "camera", "live_images"), 0) << "the executor kept images after the run";
  }
}

// --- zero copy --------------------------------------------------------------------------------

TEST_F(ExecutorTest, ImagesPassThroughAChainWithoutACopy) {
  auto b = builder();
  b.node("camera", "host.fixed_image");
  std::string previous = "camera.image";
  for (int k = 0; k < 5; ++k) {
    const std::string id = "pass" + std::to_string(k);
    b.node(id, "util.passthrough", {}, {{"image", previous}});
    previous = id + ".image";
  }
  b.node("probe", "host.image_probe", {}, {{"image", previous}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  ASSERT_EQ(g_host_log.image_data.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(g_host_log.image_data[k], static_cast<const void*>(g_fixed_image->mat.data));
    EXPECT_EQ(g_host_log.image_payloads[k], static_cast<const void*>(g_fixed_image.get()));
  }
}

// --- failures ---------------------------------------------------------------------------------

struct ProcessFailureCase {
  const char* error;
  const char* expected_message;
};

class ExecutorProcessFailureTest : public ExecutorTest,
                                   public ::testing::WithParamInterface<ProcessFailureCase> {};

TEST_P(ExecutorProcessFailureTest, ThrowInProcessStopsTheRunCleanly) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(50)}})
      .node("boom", "test.fail", {{"at_frame", i64(5)}, {"error", str(GetParam().error)}}, {{"in", "src.value"}})
      .node("sink", "test.record", {}, {{"in", "boom.out"}});
  const RunResult r = run(b, threads(2));
  ASSERT_FALSE(r.ok);
  EXPECT_FALSE(r.interrupted);
  ASSERT_TRUE(r.failure);
  const auto& f = *r.failure;
  EXPECT_EQ(f.node_id, "boom");
  EXPECT_EQ(f.stage, "test.fail");
  EXPECT_EQ(f.plugin, "test");
  ASSERT_TRUE(f.frame_index);
  EXPECT_EQ(*f.frame_index, 5u);
  EXPECT_EQ(f.phase, "process");
  EXPECT_NE(f.message.find(GetParam().expected_message), std::string::npos) << f.message;
  const std::string line = f.str();
  for (const char* part : {"boom", "test.fail", "test", "frame 5", GetParam().expected_message})
    EXPECT_NE(line.find(part), std::string::npos) << part << " missing from: " << line;

  EXPECT_EQ(metric(r, "boom", "process_calls"), 6);  // frames 0..5, nothing after the failure
  EXPECT_LT(metric(r, "sink", "last_frame"), 5);
  EXPECT_LE(metric(r, "src", "process_calls"), 6 + 4 + 1);  // at most the frames in flight ahead
  for (const char* node : {"src", "boom", "sink"}) EXPECT_EQ(metric(r, node, "close_calls"), 1) << node;
  EXPECT_TRUE(r.later_failures.empty());
}

INSTANTIATE_TEST_SUITE_P(
    ErrorKinds, ExecutorProcessFailureTest,
    ::testing::Values(ProcessFailureCase{"visionpipe", "planned failure at frame 5"},
                      ProcessFailureCase{"std", "planned failure at frame 5"},
                      ProcessFailureCase{"cv", "check failed: planned failure at frame 5"},
                      ProcessFailureCase{"invalid_argument", "planned failure at frame 5"},
                      ProcessFailureCase{"bad_alloc", "out of memory"},
                      ProcessFailureCase{"other", "unknown exception"}),
    [](const auto& info) { return std::string(info.param.error); });

// One error path: every kind of exception, in every phase, reaches the user as the same
// node/stage/plugin(/frame) line with the stage's own message.
struct PhaseFailureCase {
  const char* phase;      // RunFailure::phase
  const char* parameter;  // the test.fail parameter that makes it throw there
  const char* error;
  const char* expected_message;
};

class ExecutorPhaseFailureTest : public ExecutorTest, public ::testing::WithParamInterface<PhaseFailureCase> {};

TEST_P(ExecutorPhaseFailureTest, EveryKindOfExceptionInEveryPhaseGivesTheSameMessage) {
  const PhaseFailureCase& c = GetParam();
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(3)}})
      .node("boom", "test.fail", {{c.parameter, true}, {"error", str(c.error)}}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_FALSE(r.ok);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, c.phase);
  EXPECT_FALSE(r.failure->frame_index);
  const std::string line = r.failure->str();
  EXPECT_EQ(line.rfind("node 'boom' (stage test.fail, plugin test) failed in " + std::string(c.phase) + ": ", 0), 0u)
      << line;
  EXPECT_NE(line.find(c.expected_message), std::string::npos) << line;
  // cv::Exception: its err text, not OpenCV's multi-line banner; where it was thrown in the detail.
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  if (std::string(c.error) == "cv") {
    EXPECT_EQ(line.find("OpenCV("), std::string::npos) << line;
    EXPECT_NE(r.failure->detail.find("test_stages.cpp:"), std::string::npos) << r.failure->detail;
  }
}

std::vector<PhaseFailureCase> phase_failure_cases() {
  std::vector<PhaseFailureCase> cases;
  const std::pair<const char*, const char*> phases[] = {
      {"construct", "in_construct"}, {"open", "in_open"}, {"close", "in_close"}, {"metrics", "in_metrics"}};
  const std::pair<const char*, const char*> errors[] = {{"visionpipe", "planned failure in "},
                                                        {"std", "planned failure in "},
                                                        {"cv", "check failed: planned failure in "},
                                                        {"invalid_argument", "planned failure in "},
                                                        {"bad_alloc", "out of memory (std::bad_alloc)"},
                                                        {"other", "unknown exception"}};
  static std::vector<std::string> texts;  // the expected messages outlive the cases
  texts.reserve(std::size(phases) * std::size(errors));
  for (const auto& [phase, parameter] : phases)
    for (const auto& [error, message] : errors) {
      std::string expected = message;
      if (expected.back() == ' ') expected += phase;
      texts.push_back(std::move(expected));
      cases.push_back({phase, parameter, error, texts.back().c_str()});
    }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(PhasesAndErrorKinds, ExecutorPhaseFailureTest, ::testing::ValuesIn(phase_failure_cases()),
                         [](const auto& info) { return std::string(info.param.phase) + "_" + info.param.error; });

TEST_F(ExecutorTest, AnUndeclaredMetricFailsTheRunNamingStageNodeAndKey) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(3)}})
      .node("boom", "test.fail", {{"undeclared_metric", true}}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_FALSE(r.ok);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, "metrics");
  EXPECT_EQ(r.failure->node_id, "boom");
  const std::string line = r.failure->str();
  for (const char* part : {"node 'boom'", "stage test.fail", "'undeclared_value'", "does not declare"})
    EXPECT_NE(line.find(part), std::string::npos) << part << " missing from: " << line;
  EXPECT_EQ(r.frames, 3u);                               // the frames ran; the report is what failed
  EXPECT_EQ(metric(r, "src", "close_calls"), 1);         // declared metrics of other nodes are kept
  EXPECT_EQ(metric(r, "boom", "undeclared_value"), 1);   // and what the stage said, on record
}

TEST_F(ExecutorTest, FailureDetailCarriesTheSourceLocation) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(5)}})
      .node("boom", "test.fail", {{"at_frame", i64(0)}}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(1));
  ASSERT_TRUE(r.failure);
  EXPECT_NE(r.failure->detail.find("test_stages.cpp:"), std::string::npos) << r.failure->detail;
}

TEST_F(ExecutorTest, ThrowInOpenRunsNothingAndClosesWhatWasOpened) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(5)}})
      .node("boom", "test.fail", {{"in_open", true}}, {{"in", "src.value"}})
      .node("sink", "test.record", {}, {{"in", "boom.out"}});
  const RunResult r = run(b, threads(2));
  ASSERT_FALSE(r.ok);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->node_id, "boom");
  EXPECT_EQ(r.failure->phase, "open");
  EXPECT_FALSE(r.failure->frame_index);
  EXPECT_NE(r.failure->message.find("planned failure in open"), std::string::npos);
  EXPECT_EQ(r.frames, 0u);
  EXPECT_EQ(metric(r, "src", "process_calls"), 0);
  EXPECT_EQ(metric(r, "src", "close_calls"), 1);  // opened before the failure
  EXPECT_FALSE(r.metrics.count("boom"));           // its open failed: not closed
  EXPECT_FALSE(r.metrics.count("sink"));           // never opened
}

TEST_F(ExecutorTest, ThrowInConstructionOpensNothing) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(5)}})
      .node("bad", "host.throw_on_construct", {}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->node_id, "bad");
  EXPECT_EQ(r.failure->phase, "construct");
  EXPECT_EQ(r.failure->plugin, "<host>");
  EXPECT_NE(r.failure->message.find("cannot construct: planned"), std::string::npos) << r.failure->message;
  EXPECT_TRUE(r.metrics.empty());  // nothing was opened
}

TEST_F(ExecutorTest, ThrowInCloseIsReportedAndOtherStagesStillClose) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(5)}})
      .node("boom", "test.fail", {{"in_close", true}}, {{"in", "src.value"}})
      .node("sink", "test.record", {}, {{"in", "boom.out"}});
  const RunResult r = run(b, threads(2));
  ASSERT_FALSE(r.ok);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, "close");
  EXPECT_EQ(r.failure->node_id, "boom");
  EXPECT_EQ(r.frames, 5u);
  EXPECT_EQ(metric(r, "sink", "frames_count"), 5);
  EXPECT_EQ(metric(r, "sink", "close_calls"), 1);
  EXPECT_EQ(metric(r, "src", "close_calls"), 1);  // closed after the failing close
}

TEST_F(ExecutorTest, CloseErrorsAfterTheFirstFailureAreReportedToo) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(20)}})
      .node("boom", "test.fail", {{"at_frame", i64(2)}, {"in_close", true}}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, "process");
  ASSERT_EQ(r.later_failures.size(), 1u);
  EXPECT_EQ(r.later_failures[0].phase, "close");
  EXPECT_EQ(r.later_failures[0].node_id, "boom");
}

TEST_F(ExecutorTest, EmitRulesAreEnforced) {
  const std::map<std::string, std::string> expected = {
      {"host.bad_emit_undeclared_port", "output port 'nope', which its contract does not declare"},
      {"host.bad_emit_wrong_type", "emitted a 'image' packet on output port 'out', which is declared as 'test.number'"},
      {"host.bad_emit_twice", "emitted twice on output port 'out' in frame 0"}};
  for (const auto& [stage, message] : expected) {
    auto b = builder();
    b.node("src", "test.counter", {{"count", i64(3)}}).node("bad", stage, {}, {{"in", "src.value"}});
    const RunResult r = run(b, threads(1));
    ASSERT_TRUE(r.failure) << stage;
    EXPECT_EQ(r.failure->phase, "process");
    EXPECT_NE(r.failure->message.find(message), std::string::npos) << r.failure->message;
  }
}

TEST_F(ExecutorTest, MalformedHandBuiltPipelinesAreRefusedNotCrashed) {
  {
    auto b = builder();
    b.node("src", "test.counter").node("sink", "test.record", {}, {{"in", "src.value"}});
    auto pipeline = b.pipeline();
    pipeline.nodes[0].stage = nullptr;
    const RunResult r = visionpipe::core::run_pipeline(pipeline, *registry_, threads(1));
    ASSERT_TRUE(r.failure);
    EXPECT_EQ(r.failure->node_id, "src");
    EXPECT_EQ(r.timing.size(), 2u);
  }
  {
    auto b = builder();
    b.node("src", "test.counter").node("sink", "test.record", {}, {{"in", "src.nope"}});
    const RunResult r = run(b, threads(1));
    ASSERT_TRUE(r.failure);
    EXPECT_EQ(r.failure->node_id, "sink");
    EXPECT_NE(r.failure->message.find("no output port 'nope'"), std::string::npos) << r.failure->message;
  }
  {
    auto b = builder();
    b.node("src", "test.counter").node("sink", "test.record", {}, {{"in", "src.value"}});
    auto pipeline = b.pipeline();
    std::swap(pipeline.nodes[0], pipeline.nodes[1]);  // consumer before producer
    pipeline.nodes[0].inputs[0].from_node = 1;
    const RunResult r = visionpipe::core::run_pipeline(pipeline, *registry_, threads(1));
    ASSERT_TRUE(r.failure);
    EXPECT_NE(r.failure->message.find("topological order"), std::string::npos) << r.failure->message;
  }
}

TEST_F(ExecutorTest, NegativeThreadCountIsRefused) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(3)}});
  const RunResult r = run(b, threads(-2));
  ASSERT_TRUE(r.failure);
  EXPECT_NE(r.failure->message.find("threads"), std::string::npos);
}

// --- stop requests ----------------------------------------------------------------------------

TEST_F(ExecutorTest, StopFlagEndsTheRunAsInterrupted) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(1000000)}, {"sleep_ms", 1.0}})
      .node("sink", "test.record", {}, {{"in", "src.value"}});
  std::atomic<bool> stop{false};
  RunOptions options = threads(2);
  options.stop = &stop;
  options.on_frame_done = [&](std::uint64_t done) {
    if (done >= 10) stop = true;
  };
  const RunResult r = run(b, options);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.interrupted);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, "interrupt");
  EXPECT_NE(r.failure->str().find("interrupted"), std::string::npos) << r.failure->str();
  EXPECT_GE(r.frames, 10u);
  EXPECT_LE(r.frames, 10u + 4u + 1u);  // at most the frames already in flight finish
  EXPECT_EQ(metric(r, "sink", "close_calls"), 1);
  EXPECT_EQ(metric(r, "src", "close_calls"), 1);
}

TEST_F(ExecutorTest, StopFlagSetBeforeTheRunProcessesNothing) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(10)}}).node("sink", "test.record", {}, {{"in", "src.value"}});
  std::atomic<bool> stop{true};
  RunOptions options = threads(2);
  options.stop = &stop;
  const RunResult r = run(b, options);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.frames, 0u);
  EXPECT_EQ(metric(r, "src", "process_calls"), 0);
  EXPECT_EQ(metric(r, "src", "close_calls"), 1);
}

// --- timing, trace, reports -------------------------------------------------------------------

TEST_F(ExecutorTest, TimingMeasuresEachProcessCall) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(10)}})
      .node("nap", "test.sleep", {{"ms", 5.0}}, {{"in", "src.value"}})
      .node("sink", "test.record", {}, {{"in", "nap.out"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  ASSERT_EQ(r.timing.size(), 3u);
  const auto& nap = r.timing[1];
  EXPECT_EQ(nap.node_id, "nap");
  EXPECT_EQ(nap.stage, "test.sleep");
  EXPECT_EQ(nap.frames, 10u);
  EXPECT_GE(nap.mean_ms, 5.0);
  EXPECT_GE(nap.p50_ms, 5.0 * 0.99);  // histogram resolution is 1 %
  EXPECT_GE(nap.p95_ms, nap.p50_ms);
  EXPECT_GE(nap.max_ms, nap.p95_ms * 0.99);
  EXPECT_NEAR(nap.total_ms, nap.mean_ms * 10, 1e-6);
  EXPECT_GE(r.wall_ms, 50.0);
}

TEST_F(ExecutorTest, TraceIsValidChromeTraceJson) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(8)}})
      .node("sink", "test.record", {}, {{"in", "src.value"}});
  RunOptions options = threads(2);
  options.trace_file = scratch_ / "sub" / "trace.json";
  const RunResult r = run(b, options);
  ASSERT_TRUE(r.ok) << failure_text(r);
  const auto trace = nlohmann::json::parse(read_file(*options.trace_file));
  std::map<std::string, int> process_events;
  for (const auto& e : trace.at("traceEvents")) {
    ASSERT_TRUE(e.contains("ph"));
    if (e["ph"] != "X") continue;
    EXPECT_EQ(e.at("pid"), 1);
    EXPECT_GE(e.at("tid").get<int>(), 1);
    EXPECT_GE(e.at("dur").get<double>(), 0.0);
    EXPECT_GE(e.at("ts").get<double>(), 0.0);
    if (e.at("args").contains("frame")) {
      ++process_events[e.at("name").get<std::string>()];
      EXPECT_EQ(e.at("cat"), e.at("name") == "src" ? "test.counter" : "test.record");
    }
  }
  EXPECT_EQ(process_events["src"], 9);  // 8 values and the end of stream
  EXPECT_EQ(process_events["sink"], 8);
  // Only the trace itself is left: the temporary was renamed into place.
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch_ / "sub"), fs::directory_iterator{}), 1);
}

TEST_F(ExecutorTest, TraceIsValidJsonAfterAFailure) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(20)}})
      .node("boom", "test.fail", {{"at_frame", i64(3)}}, {{"in", "src.value"}});
  RunOptions options = threads(2);
  options.trace_file = scratch_ / "trace.json";
  const RunResult r = run(b, options);
  ASSERT_FALSE(r.ok);
  const auto trace = nlohmann::json::parse(read_file(*options.trace_file));
  EXPECT_GT(trace.at("traceEvents").size(), 4u);
}

TEST_F(ExecutorTest, UnwritableTraceFileFailsBeforeAnythingOpens) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(3)}});
  std::ofstream(scratch_ / "file") << "x";
  RunOptions options = threads(1);
  options.trace_file = scratch_ / "file" / "trace.json";  // a folder that is a file
  const RunResult r = run(b, options);
  ASSERT_TRUE(r.failure);
  EXPECT_EQ(r.failure->phase, "run");
  EXPECT_NE(r.failure->message.find("trace"), std::string::npos) << r.failure->message;
  EXPECT_TRUE(r.metrics.empty());
}

TEST_F(ExecutorTest, RunReportsAreWrittenAsJson) {
  auto b = builder();
  b.node("src", "test.counter", {{"count", i64(6)}})
      .node("sink", "test.record", {}, {{"in", "src.value"}});
  const RunResult r = run(b, threads(2));
  ASSERT_TRUE(r.ok) << failure_text(r);
  visionpipe::core::write_run_reports(r, scratch_ / "out");
  const auto metrics = nlohmann::json::parse(read_file(scratch_ / "out" / "metrics.json"));
  EXPECT_EQ(metrics.at("sink").at("frames_count"), 6);
  EXPECT_EQ(metrics.at("sink").at("value_sum"), 15);
  EXPECT_EQ(metrics.at("src").at("close_calls"), 1);
  const auto timing = nlohmann::json::parse(read_file(scratch_ / "out" / "timing.json"));
  EXPECT_EQ(timing.at("frames"), 6);
  EXPECT_TRUE(timing.at("ok").get<bool>());
  EXPECT_GT(timing.at("wall_ms").get<double>(), 0.0);
  ASSERT_EQ(timing.at("stages").size(), 2u);
  EXPECT_EQ(timing["stages"][1].at("node"), "sink");
  EXPECT_EQ(timing["stages"][1].at("stage"), "test.record");
  EXPECT_EQ(timing["stages"][1].at("frames"), 6);
  for (const char* key : {"mean_ms", "p50_ms", "p95_ms", "max_ms", "total_ms"})
    EXPECT_TRUE(timing["stages"][1].at(key).is_number()) << key;
}

// An evaluator that scored nothing reports NaN: metrics.json holds null for it, never a number
// that reads as a score, and run lists it as a warning without knowing what the metric means.
TEST_F(ExecutorTest, MetricsWithoutValueAreNullAndListed) {
  RunResult r;
  r.ok = true;
  r.metrics["evaluate"]["bad_1px_pct"] = std::numeric_limits<double>::quiet_NaN();
  r.metrics["evaluate"]["evaluated_count"] = 0;
  r.metrics["source"]["frames_count"] = 3;
  visionpipe::core::write_run_reports(r, scratch_ / "out");
  const auto metrics = nlohmann::json::parse(read_file(scratch_ / "out" / "metrics.json"));
  EXPECT_TRUE(metrics.at("evaluate").at("bad_1px_pct").is_null()) << metrics.dump();
  EXPECT_EQ(metrics.at("evaluate").at("evaluated_count"), 0);
  EXPECT_EQ(metrics.at("source").at("frames_count"), 3);
  EXPECT_EQ(visionpipe::core::metrics_without_value(r),
            std::vector<std::string>{"node 'evaluate': metric 'bad_1px_pct' has no value: nothing was scored"});
}

TEST_F(ExecutorTest, TimingTableListsEveryStage) {
  auto b = builder();
  b.node("numbers", "test.counter", {{"count", i64(4)}})
      .node("a_much_longer_node_id", "test.record", {}, {{"in", "numbers.value"}});
  const RunResult r = run(b, threads(1));
  ASSERT_TRUE(r.ok) << failure_text(r);
  const std::string table = visionpipe::core::format_timing_table(r);
  std::istringstream lines(table);
  std::string header, row1, row2, summary;
  std::getline(lines, header);
  std::getline(lines, row1);
  std::getline(lines, row2);
  std::getline(lines, summary);
  for (const char* column : {"node", "stage", "frames", "mean ms", "p50 ms", "p95 ms", "total ms"})
    EXPECT_NE(header.find(column), std::string::npos) << column;
  EXPECT_EQ(row1.rfind("numbers ", 0), 0u) << row1;
  EXPECT_EQ(row2.rfind("a_much_longer_node_id", 0), 0u) << row2;
  // Aligned: the stage column starts at the same place in every row.
  EXPECT_EQ(header.find("stage"), row1.find("test.counter"));
  EXPECT_EQ(header.find("stage"), row2.find("test.record"));
  EXPECT_EQ(header.size(), row1.size());
  EXPECT_NE(summary.find("4 frames"), std::string::npos) << summary;
}

}  // namespace
