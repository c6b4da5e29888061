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
