// Streams in time: timed sources replayed in timestamp order, each input matched by its policy
// (exact, nearest, interpolate, between, latest, once), port arrays, bounded queues, and what the
// validator says about policies. Hand-made streams (jitter, gaps, a branch that delays packets, a
// source that ends early) run at 1, 2 and 4 threads and must give the same calls every time.
//
// Every pipeline is YAML, validated and run as `visionpipe run` does, over stages registered by
// this program: timed sources whose timestamps the test chooses, and a recorder that writes down
// what each call received.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <tuple>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/pipeline.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/core/validate.hpp>
#include <visionpipe/visionpipe.hpp>

#include "host_stage.hpp"

namespace {

namespace core = visionpipe::core;
using visionpipe::Contract;
using visionpipe::ImuSample;
using visionpipe::InputPolicy;
using visionpipe::Packet;
using visionpipe::ProcessContext;
using visionpipe::RigidTransform;
using vp_test::host_stage;

constexpr std::int64_t kMs = 1'000'000;

// Packets alive right now (payloads made by the test sources), and the most ever alive at once.
std::atomic<long> g_live{0};
std::atomic<long> g_most_live{0};

// A timed source emitting one ImuSample per timestamp; angular_velocity[0] carries the timestamp
// in ms so that receivers can tell packets apart (and interpolation is checkable).
class ListSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<ImuSample> kOut{"out", "one sample per timestamp"};
  static constexpr visionpipe::OutputPort<RigidTransform> kPose{"pose", "x = timestamp in ms"};
  explicit ListSource(std::vector<std::int64_t> stamps) : stamps_(std::move(stamps)) {}
  std::optional<std::int64_t> next_timestamp_ns() override {
    if (next_ >= stamps_.size()) return std::nullopt;
    return stamps_[next_];
  }
  void process(ProcessContext& ctx) override {
    const std::int64_t t = stamps_[next_++];
    ctx.set_timestamp_ns(t);
    const double ms = static_cast<double>(t) / kMs;
    auto* sample = new ImuSample;
    sample->angular_velocity = {ms, 0, 0};
    const long live = ++g_live;
    for (long most = g_most_live.load(); live > most && !g_most_live.compare_exchange_weak(most, live);) {
    }
    ctx.put_shared(kOut, std::shared_ptr<const ImuSample>(sample, [](const ImuSample* s) {
                     --g_live;
                     delete s;
                   }));
    RigidTransform pose;
    pose.translation = {ms, 0, 0};
    ctx.put(kPose, pose);
  }

 private:
  std::vector<std::int64_t> stamps_;
  size_t next_ = 0;
};

// A source that breaks the timing rules in the way its name says.
class BadClock final : public visionpipe::Stage {
 public:
  explicit BadClock(std::string how) : how_(std::move(how)) {}
  std::optional<std::int64_t> next_timestamp_ns() override {
    if (calls_ >= 3) return std::nullopt;
    if (how_ == "backwards") return calls_ == 2 ? 5 * kMs : (calls_ + 1) * 10 * kMs;
    return (calls_ + 1) * 10 * kMs;
  }
  void process(ProcessContext& ctx) override {
    ++calls_;
    ctx.set_timestamp_ns(how_ == "misstamp" ? 7 : calls_ * 10 * kMs);
    ctx.put(ListSource::kOut, ImuSample{});
  }

 private:
  std::string how_;
  std::int64_t calls_ = 0;
};

// Lockstep source: frames 0..4.
class FrameSource final : public visionpipe::Stage {
 public:
  void process(ProcessContext& ctx) override {
    if (ctx.frame_index() >= 5) return ctx.end_of_stream();
    ctx.put(ListSource::kOut, ImuSample{});
  }
};

// A timed source with an output array: element k of call t carries t + 1000 k (ms). `size` < 0:
// open() never says the size; `emit_beyond` emits one element past it.
class RigSource final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::OutputPort<ImuSample> kView{"view", "one per camera", true, true};
  RigSource(int size, bool emit_beyond) : size_(size), emit_beyond_(emit_beyond) {}
  void open(const visionpipe::OpenContext& ctx) override {
    if (size_ >= 0) ctx.set_output_size(kView.name, static_cast<size_t>(size_));
  }
  std::optional<std::int64_t> next_timestamp_ns() override {
    return calls_ < 3 ? std::optional<std::int64_t>(calls_ * 10 * kMs) : std::nullopt;
  }
  void process(ProcessContext& ctx) override {
    const std::int64_t t = calls_++ * 10 * kMs;
    ctx.set_timestamp_ns(t);
    for (int k = 0; k < size_ + (emit_beyond_ ? 1 : 0); ++k) {
      ImuSample sample;
      sample.angular_velocity = {static_cast<double>(t / kMs + 1000 * k), 0, 0};
      ctx.put_at(kView, static_cast<size_t>(k), sample);
    }
  }

 private:
  int size_;
  bool emit_beyond_;
  std::int64_t calls_ = 0;
};

// Sleeps on every call: a consumer slower than its source.
class SlowSink final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<ImuSample> kIn{"in", "anything"};
  void process(ProcessContext& ctx) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::lock_guard lock(mutex);
    stamps.push_back(ctx.timestamp_ns());
  }
  static inline std::mutex mutex;
  static inline std::vector<std::int64_t> stamps;
};

// Writes down every call: "t=<ms> trigger=[..] follow=[..]" with the ms carried by each packet.
struct CallLog {
  std::mutex mutex;
  std::map<std::string, std::vector<std::string>> lines;  // per node id
};
CallLog g_calls;

std::string describe_packets(std::span<const Packet> packets) {
  std::ostringstream os;
  os << '[';
  for (size_t k = 0; k < packets.size(); ++k) {
    if (k) os << ' ';
    if (packets[k].empty()) {
      os << '-';
    } else if (packets[k].holds<ImuSample>()) {
      os << packets[k].as<ImuSample>()->angular_velocity[0];
    } else {
      os << packets[k].as<RigidTransform>()->translation[0];
    }
  }
  os << ']';
  return os.str();
}

class Recorder final : public visionpipe::Stage {
 public:
  explicit Recorder(std::string id, std::vector<std::string> ports) : id_(std::move(id)), ports_(std::move(ports)) {}
  void process(ProcessContext& ctx) override {
    std::ostringstream os;
    os << "t=" << static_cast<double>(ctx.timestamp_ns()) / kMs;
    for (const std::string& port : ports_) os << ' ' << port << '=' << describe_packets(ctx.packets(port));
    std::lock_guard lock(g_calls.mutex);
    g_calls.lines[id_].push_back(os.str());
    // Forward the trigger, so that a recorder can feed another.
    if (const Packet* p = ctx.input(ports_.front()); p && p->holds<ImuSample>())
      ctx.emit("out", *p);
  }

 private:
  std::string id_;
  std::vector<std::string> ports_;
};

std::vector<std::int64_t> every(std::int64_t period_ms, std::int64_t from_ms, std::int64_t to_ms) {
  std::vector<std::int64_t> out;
  for (std::int64_t t = from_ms; t <= to_ms; t += period_ms) out.push_back(t * kMs);
  return out;
}

class StreamsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::lock_guard lock(g_calls.mutex);
    g_calls.lines.clear();
  }

  // A timed source named `name` emitting at `stamps` (ns).
  void source(const std::string& name, std::vector<std::int64_t> stamps) {
    registry_.add_stage(host_stage(name, Contract{}.output(ListSource::kOut).output(ListSource::kPose).timed_source(),
                                   [stamps] { return std::make_unique<ListSource>(stamps); }));
  }

  // A recorder stage `name` with the given inputs (all ImuSample unless `type` says "transform").
  void recorder(const std::string& name, const std::string& node_id, std::vector<visionpipe::PortSpec> inputs) {
    Contract c;
    std::vector<std::string> ports;
    for (auto& in : inputs) {
      ports.push_back(in.name);
      c.inputs.push_back(std::move(in));
    }
    c.output(ListSource::kOut);
    registry_.add_stage(host_stage(name, c, [node_id, ports] { return std::make_unique<Recorder>(node_id, ports); }));
  }

  static visionpipe::PortSpec port(std::string name, InputPolicy policy = {}, bool required = true,
                                   std::string type = "imu") {
    visionpipe::PortSpec p;
    p.name = std::move(name);
    p.type = std::move(type);
    p.required = required;
    p.doc = "recorded";
    p.policy = policy;
    return p;
  }

  core::ValidationResult validate(const std::string& yaml) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, "streams.yaml"), registry_);
  }

  core::RunResult run(const std::string& yaml, int threads = 2, core::RunOptions options = {}) {
    const core::ValidationResult v = validate(yaml);
    EXPECT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
    options.threads = threads;
    {
      std::lock_guard lock(g_calls.mutex);
      g_calls.lines.clear();
    }
    return core::run_pipeline(v.pipeline, registry_, options);
  }

  static std::vector<std::string> calls(const std::string& node) {
    std::lock_guard lock(g_calls.mutex);
    return g_calls.lines[node];
  }

  // The same calls at 1, 2 and 4 threads; returns them.
  std::vector<std::string> run_deterministic(const std::string& yaml, const std::string& node) {
    std::vector<std::string> first;
    for (int threads : {1, 2, 4}) {
      const core::RunResult r = run(yaml, threads);
      EXPECT_TRUE(r.ok) << (r.failure ? r.failure->str() : "");
      if (threads == 1) first = calls(node);
      else EXPECT_EQ(calls(node), first) << "at " << threads << " threads";
    }
    return first;
  }

  static double metric(const core::RunResult& r, const std::string& node, const std::string& name) {
    const auto n = r.metrics.find(node);
    if (n == r.metrics.end() || !n->second.count(name)) {
      ADD_FAILURE() << "no metric " << node << "." << name;
      return std::nan("");
    }
    return n->second.at(name);
  }

  static bool has_diagnostic(const core::ValidationResult& v, const std::string& kind, const std::string& text) {
    for (const auto& d : v.diagnostics)
      if (d.kind == kind && d.message.find(text) != std::string::npos) return true;
    return false;
  }

  core::Registry registry_;
};

// 200 Hz IMU beside 20 Hz images: every image gets the samples since the previous image.
TEST_F(StreamsTest, BetweenDeliversTheSamplesSinceThePreviousTrigger) {
  source("host.cam", every(50, 0, 200));
  source("host.imu", every(5, 0, 200));
  recorder("host.rec", "rec", {port("image"), port("imu", InputPolicy::between())});
  const std::string yaml = R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: imu, stage: host.imu}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: imu.out}}
)";
  const auto lines = run_deterministic(yaml, "rec");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t=0 image=[0] imu=[0]");
  EXPECT_EQ(lines[1], "t=50 image=[50] imu=[5 10 15 20 25 30 35 40 45 50]");
  EXPECT_EQ(lines[4], "t=200 image=[200] imu=[155 160 165 170 175 180 185 190 195 200]");
  const core::RunResult r = run(yaml);
  EXPECT_EQ(metric(r, "rec", "imu_matched_count"), 5);
  EXPECT_EQ(metric(r, "rec", "imu_unmatched_count"), 0);
  EXPECT_TRUE(r.stream_warnings.empty());
}

// A gap in the IMU and an IMU that ends early: empty batches, counted and reported.
TEST_F(StreamsTest, GapsAndAnEarlyEndAreCountedNotHidden) {
  std::vector<std::int64_t> imu = every(5, 0, 40);                  // nothing in (40, 100]: a gap
  for (std::int64_t t : every(5, 105, 140)) imu.push_back(t);         // then it ends at 140
  source("host.cam", every(50, 0, 250));
  source("host.imu", imu);
  recorder("host.rec", "rec", {port("image"), port("imu", InputPolicy::between(), false)});
  const std::string yaml = R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: imu, stage: host.imu}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: imu.out}}
)";
  const auto lines = run_deterministic(yaml, "rec");
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[2], "t=100 image=[100] imu=[]");
  EXPECT_EQ(lines[3], "t=150 image=[150] imu=[105 110 115 120 125 130 135 140]");
  EXPECT_EQ(lines[5], "t=250 image=[250] imu=[]");
  const core::RunResult r = run(yaml);
  EXPECT_EQ(metric(r, "rec", "imu_matched_count"), 3);
  EXPECT_EQ(metric(r, "rec", "imu_unmatched_count"), 3);
  ASSERT_EQ(r.stream_warnings.size(), 1u);
  EXPECT_NE(r.stream_warnings[0].find("input 'imu' (between): 3 calls found no packet"), std::string::npos)
      << r.stream_warnings[0];
}

// Jittered images matched to 200 Hz truth: the nearest within the tolerance, or none.
TEST_F(StreamsTest, NearestTakesTheClosestWithinTheTolerance) {
  source("host.cam", {1 * kMs, 48 * kMs, 103 * kMs, 152 * kMs + kMs / 2});
  std::vector<std::int64_t> truth = every(5, 0, 100);
  truth.push_back(160 * kMs);  // nothing within 3 ms of 152.5
  source("host.truth", truth);
  recorder("host.rec", "rec", {port("image"), port("truth", InputPolicy::nearest(3 * kMs), false)});
  const std::string yaml = R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: truth, stage: host.truth}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, truth: truth.out}}
)";
  const auto lines = run_deterministic(yaml, "rec");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t=1 image=[1] truth=[0]");
  EXPECT_EQ(lines[1], "t=48 image=[48] truth=[50]");
  EXPECT_EQ(lines[2], "t=103 image=[103] truth=[100]");  // 105 never came; 100 is 3 ms off
  EXPECT_EQ(lines[3], "t=152.5 image=[152.5] truth=[]");
  const core::RunResult r = run(yaml);
  EXPECT_EQ(metric(r, "rec", "truth_matched_count"), 3);
  EXPECT_EQ(metric(r, "rec", "truth_unmatched_count"), 1);
}

// The pipeline overrides the contract's policy, and its tolerance.
TEST_F(StreamsTest, APipelineOverridesThePolicyPerNode) {
  source("host.cam", {1 * kMs, 48 * kMs});
  source("host.truth", every(5, 0, 60));
  recorder("host.rec", "rec", {port("image"), port("truth", InputPolicy::nearest(1 * kMs), false)});
  const auto lines = run_deterministic(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: truth, stage: host.truth}
  - id: rec
    stage: host.rec
    inputs: {image: cam.out, truth: {from: truth.out, policy: latest}}
)", "rec");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "t=1 image=[1] truth=[0]");
  EXPECT_EQ(lines[1], "t=48 image=[48] truth=[45]");
}

// Poses at 10 ms blended to the images' timestamps; beyond the data, no extrapolation.
TEST_F(StreamsTest, InterpolateBlendsTheNeighbours) {
  source("host.cam", {5 * kMs, 12 * kMs, 20 * kMs, 35 * kMs});
  source("host.truth", every(10, 0, 30));
  recorder("host.rec", "rec",
           {port("image"), port("pose", InputPolicy::interpolate(10 * kMs), false, "transform")});
  const auto lines = run_deterministic(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: truth, stage: host.truth}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, pose: truth.pose}}
)", "rec");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t=5 image=[5] pose=[5]");
  EXPECT_EQ(lines[1], "t=12 image=[12] pose=[12]");
  EXPECT_EQ(lines[2], "t=20 image=[20] pose=[20]");
  EXPECT_EQ(lines[3], "t=35 image=[35] pose=[]");
}

// A rotation half-way between two poses is the geodesic mid-point.
TEST(Interpolation, TransformsBlendAlongTheGeodesic) {
  RigidTransform a, b;
  const double angle = 1.2;
  b.rotation = cv::Matx33d(std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1);
  b.translation = {2, 0, 0};
  const RigidTransform mid = visionpipe::Interpolation<RigidTransform>::blend(a, b, 0.5);
  EXPECT_NEAR(mid.rotation(0, 0), std::cos(angle / 2), 1e-12);
  EXPECT_NEAR(mid.rotation(1, 0), std::sin(angle / 2), 1e-12);
  EXPECT_NEAR(mid.translation[0], 1.0, 1e-12);
  ImuSample s, t;
  s.yaw = 3.1;
  t.yaw = -3.1;  // the short way round crosses pi
  EXPECT_NEAR(std::abs(visionpipe::Interpolation<ImuSample>::blend(s, t, 0.5).yaw), M_PI, 1e-12);
}

// latest: the newest at or before the call; once: the first, for the whole run.
TEST_F(StreamsTest, LatestAndOnceFollowTheirRules) {
  source("host.cam", every(50, 0, 150));
  source("host.pressure", {10 * kMs, 60 * kMs, 70 * kMs, 200 * kMs});
  recorder("host.rec", "rec",
           {port("image"), port("pressure", InputPolicy::latest(), false), port("first", InputPolicy::once(), false)});
  const auto lines = run_deterministic(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: pressure, stage: host.pressure}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, pressure: pressure.out, first: pressure.out}}
)", "rec");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t=0 image=[0] pressure=[] first=[10]");  // once waits for its value
  EXPECT_EQ(lines[1], "t=50 image=[50] pressure=[10] first=[10]");
  EXPECT_EQ(lines[2], "t=100 image=[100] pressure=[70] first=[10]");
  EXPECT_EQ(lines[3], "t=150 image=[150] pressure=[70] first=[10]");
}

// A branch that waits (nearest looks ahead) joined with one that does not: the join pairs packets
// by timestamp although they reach it in different steps.
TEST_F(StreamsTest, ExactJoinsPairByTimestampWhateverTheArrivalOrder) {
  source("host.cam", every(50, 0, 300));
  source("host.truth", every(5, 0, 400));
  recorder("host.slow", "slow", {port("image"), port("truth", InputPolicy::nearest(20 * kMs))});
  recorder("host.join", "join", {port("a"), port("b")});
  const auto lines = run_deterministic(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: truth, stage: host.truth}
  - {id: slow, stage: host.slow, inputs: {image: cam.out, truth: truth.out}}
  - {id: join, stage: host.join, inputs: {a: slow.out, b: cam.out}}
)", "join");
  ASSERT_EQ(lines.size(), 7u);
  for (size_t k = 0; k < lines.size(); ++k) {
    const std::string t = std::to_string(50 * k);
    EXPECT_EQ(lines[k], "t=" + t + " a=[" + t + "] b=[" + t + "]");
  }
}

// An array input takes N connections, in the order written.
TEST_F(StreamsTest, ArrayInputsTakeEveryConnectionInOrder) {
  source("host.cam", every(50, 0, 100));
  source("host.imu", every(25, 0, 100));
  visionpipe::PortSpec views = port("views");
  views.array = true;
  recorder("host.fuse", "fuse", {views});
  const auto lines = run_deterministic(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: imu, stage: host.imu}
  - {id: fuse, stage: host.fuse, inputs: {views: [imu.out, cam.out, imu.out]}}
)", "fuse");
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "t=0 views=[0 0 0]");
  EXPECT_EQ(lines[1], "t=25 views=[25 - 25]");
  EXPECT_EQ(lines[2], "t=50 views=[50 50 50]");
}

// 100 000 IMU samples through a 20 Hz consumer: what is alive at once stays small.
TEST_F(StreamsTest, MemoryStaysBoundedOverALongImuStream) {
  source("host.cam", every(50, 0, 500'000));
  source("host.imu", every(5, 0, 500'000 - 5));
  recorder("host.rec", "rec", {port("image"), port("imu", InputPolicy::between(), false)});
  g_most_live = 0;
  const core::RunResult r = run(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: imu, stage: host.imu}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: imu.out}}
)");
  ASSERT_TRUE(r.ok) << r.failure->str();
  EXPECT_EQ(metric(r, "rec", "imu_matched_count"), 10'001);
  // The steps in flight (2 x threads) and one batch of ten: a few dozen packets, never thousands.
  EXPECT_LT(g_most_live.load(), 200) << "packets alive at once";
  EXPECT_EQ(g_live.load(), 0);
}

// A queue smaller than a batch drops the oldest, and says so.
TEST_F(StreamsTest, AnOverflowingQueueDropsAndSaysSo) {
  source("host.cam", every(50, 0, 100));
  source("host.imu", every(5, 0, 100));
  recorder("host.rec", "rec", {port("image"), port("imu", InputPolicy::between(), false)});
  const core::RunResult r = run(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: imu, stage: host.imu}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: {from: imu.out, queue: 4}}}
)");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(calls("rec")[1], "t=50 image=[50] imu=[35 40 45 50]");
  EXPECT_EQ(metric(r, "rec", "imu_dropped_count"), 12);
  ASSERT_FALSE(r.stream_warnings.empty());
  EXPECT_NE(r.stream_warnings.back().find("12 packets dropped"), std::string::npos) << r.stream_warnings.back();
}

// Truth that outlasts the images by far: what no call can use any more is let go, not "dropped",
// and nothing waits in a queue for a call that cannot come.
TEST_F(StreamsTest, PacketsNoCallCanUseAreLetGoQuietly) {
  source("host.cam", every(50, 0, 100));
  source("host.truth", every(5, 0, 5000));
  recorder("host.rec", "rec",
           {port("image"), port("truth", InputPolicy::interpolate(10 * kMs), false, "transform"),
            port("near", InputPolicy::nearest(10 * kMs), false), port("last", InputPolicy::latest(), false)});
  g_most_live = 0;
  const core::RunResult r = run(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: truth, stage: host.truth}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, truth: truth.pose, near: truth.out, last: truth.out}}
)");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(calls("rec").back(), "t=100 image=[100] truth=[100] near=[100] last=[100]");
  EXPECT_TRUE(r.stream_warnings.empty()) << r.stream_warnings.front();
  EXPECT_LT(g_most_live.load(), 50) << "samples alive at once";
}

// Two exact inputs from sources that never share a timestamp: nothing pairs, and the run says so.
TEST_F(StreamsTest, ExactInputsThatNeverMeetAreReported) {
  source("host.left", every(50, 0, 100));
  source("host.right", every(50, 1, 101));
  recorder("host.join", "join", {port("a"), port("b"), port("c", InputPolicy::latest(), false)});
  const core::RunResult r = run(R"(
nodes:
  - {id: left, stage: host.left}
  - {id: right, stage: host.right}
  - {id: join, stage: host.join, inputs: {a: left.out, b: right.out, c: left.out}}
)");
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(calls("join").empty());
  EXPECT_EQ(metric(r, "join", "a_unmatched_count"), 3);
  EXPECT_EQ(metric(r, "join", "b_unmatched_count"), 3);
  // No call could happen, so the follower neither matched nor missed anything.
  EXPECT_EQ(metric(r, "join", "c_matched_count"), 0);
  EXPECT_EQ(metric(r, "join", "c_unmatched_count"), 0);
  EXPECT_EQ(r.stream_warnings.size(), 2u);
}

TEST_F(StreamsTest, SourcesThatBreakTheClockFailTheRun) {
  for (const std::string how : {"backwards", "misstamp"}) {
    registry_.add_stage(host_stage("host." + how, Contract{}.output(ListSource::kOut).timed_source(),
                                   [how] { return std::make_unique<BadClock>(how); }));
    const core::RunResult r = run("nodes:\n  - {id: src, stage: host." + how + "}\n");
    ASSERT_FALSE(r.ok) << how;
    EXPECT_EQ(r.failure->node_id, "src");
    EXPECT_NE(r.failure->message.find(how == "backwards" ? "strictly increase" : "announced"), std::string::npos)
        << r.failure->message;
  }
}

// --- validate ------------------------------------------------------------------------------------

TEST_F(StreamsTest, ValidateChecksPoliciesWhereTheyAreWritten) {
  source("host.cam", every(50, 0, 100));
  recorder("host.rec", "rec", {port("image"), port("imu", InputPolicy::between(), false)});
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - id: rec
    stage: host.rec
    inputs: {image: cam.out, imu: {from: cam.out, policy: nearst}}
)");
    ASSERT_TRUE(has_diagnostic(v, "bad_policy", "unknown policy 'nearst'")) << core::format_diagnostics(v.diagnostics);
    EXPECT_NE(core::format_diagnostics(v.diagnostics).find("streams.yaml:6:"), std::string::npos);
    EXPECT_NE(core::format_diagnostics(v.diagnostics).find("did you mean nearest?"), std::string::npos);
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: {from: cam.out, tolerance_ms: 5}}}
)");
    EXPECT_TRUE(has_diagnostic(v, "bad_policy", "tolerance_ms applies to the nearest and interpolate"));
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: {from: cam.out, policy: nearest}}}
)");
    EXPECT_TRUE(has_diagnostic(v, "bad_policy", "needs a tolerance"));
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: {from: cam.out, policy: interpolate, tolerance_ms: 5}}}
)");
    EXPECT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);  // imu samples can be blended
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: [cam.out, cam.out]}}
)");
    EXPECT_TRUE(has_diagnostic(v, "bad_policy", "takes one connection, not a list"));
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: {from: cam.out, policy: latest}, imu: cam.out}}
)");
    EXPECT_TRUE(has_diagnostic(v, "bad_policy", "triggers calls"));
  }
  {
    const auto v = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, imu: {from: cam.out, queue: 0}}}
)");
    EXPECT_TRUE(has_diagnostic(v, "bad_policy", "queue must be 1 to 1000000"));
  }
}

TEST_F(StreamsTest, ValidateRefusesTimedAndFrameByFrameSourcesTogether) {
  source("host.cam", every(50, 0, 100));
  registry_.add_stage(host_stage("host.frames", Contract{}.output(ListSource::kOut),
                                 [] { return std::make_unique<FrameSource>(); }));
  recorder("host.rec", "rec", {port("image"), port("truth", InputPolicy::nearest(kMs), false)});
  const auto mixed = validate(R"(
nodes:
  - {id: cam, stage: host.cam}
  - {id: frames, stage: host.frames}
  - {id: rec, stage: host.rec, inputs: {image: cam.out, truth: frames.out}}
)");
  EXPECT_TRUE(has_diagnostic(mixed, "mixed_timing", "source 'frames' (host.frames) has no timestamps of its own"))
      << core::format_diagnostics(mixed.diagnostics);
  const auto lockstep = validate(R"(
nodes:
  - {id: frames, stage: host.frames}
  - {id: rec, stage: host.rec, inputs: {image: frames.out, truth: frames.out}}
)");
  EXPECT_TRUE(has_diagnostic(lockstep, "bad_policy", "no source of this pipeline is timed"))
      << core::format_diagnostics(lockstep.diagnostics);
}

// Lockstep pipelines keep their frame-by-frame behaviour, and policies that need no timestamps
// work there on frame indices.
TEST_F(StreamsTest, LockstepPipelinesMatchByFrame) {
  registry_.add_stage(host_stage("host.frames", Contract{}.output(ListSource::kOut),
                                 [] { return std::make_unique<FrameSource>(); }));
  recorder("host.rec", "rec", {port("image"), port("first", InputPolicy::once(), false)});
  const core::RunResult r = run(R"(
nodes:
  - {id: frames, stage: host.frames}
  - {id: rec, stage: host.rec, inputs: {image: frames.out, first: frames.out}}
)");
  ASSERT_TRUE(r.ok) << r.failure->str();
  EXPECT_EQ(r.frames, 5u);
  EXPECT_EQ(calls("rec").size(), 5u);
  EXPECT_EQ(metric(r, "rec", "first_matched_count"), 5);
}

// Output arrays: `node.port[k]` reads element k; sizes come from open(), checked when the run
// starts; the former numbered names still work, with a warning.
TEST_F(StreamsTest, OutputArrayElementsReachTheirConsumers) {
  registry_.add_stage(host_stage("host.rig", Contract{}.output(RigSource::kView).timed_source(),
                                 [] { return std::make_unique<RigSource>(3, false); }));
  recorder("host.rec", "rec", {port("first"), port("last")});
  recorder("host.rec2", "rec2", {port("views")});
  const std::string yaml = R"(
nodes:
  - {id: rig, stage: host.rig}
  - {id: rec, stage: host.rec, inputs: {first: rig.view.0, last: rig.view.2}}
  - {id: rec2, stage: host.rec2, inputs: {views: rig.view1}}
)";
  const auto v = validate(yaml);
  EXPECT_TRUE(has_diagnostic(v, "deprecated", "output 'rig.view1' is deprecated: use 'rig.view.1'"))
      << core::format_diagnostics(v.diagnostics);
  const auto lines = run_deterministic(yaml, "rec");
  EXPECT_EQ(lines, (std::vector<std::string>{"t=0 first=[0] last=[2000]", "t=10 first=[10] last=[2010]",
                                             "t=20 first=[20] last=[2020]"}));
  EXPECT_EQ(calls("rec2"), (std::vector<std::string>{"t=0 views=[1000]", "t=10 views=[1010]", "t=20 views=[1020]"}));
}

TEST_F(StreamsTest, OutputArrayMistakesAreClearErrors) {
  for (const auto& [name, size, beyond] : std::vector<std::tuple<std::string, int, bool>>{
           {"host.rig", 3, false}, {"host.unsized", -1, false}, {"host.overflow", 2, true}}) {
    registry_.add_stage(host_stage(name, Contract{}.output(RigSource::kView).output(ListSource::kPose).timed_source(),
                                   [size = size, beyond = beyond] { return std::make_unique<RigSource>(size, beyond); }));
  }
  recorder("host.rec", "rec", {port("in")});
  recorder("host.pose", "pose", {port("in", {}, true, "transform")});
  const auto whole = validate("nodes:\n  - {id: rig, stage: host.rig}\n  - {id: rec, stage: host.rec, inputs: {in: rig.view}}\n");
  EXPECT_TRUE(has_diagnostic(whole, "unknown_port", "output 'rig.view' is an array (its size is known when the run starts): connect one element, e.g. 'rig.view.0'"))
      << core::format_diagnostics(whole.diagnostics);
  const auto plain = validate("nodes:\n  - {id: rig, stage: host.rig}\n  - {id: pose, stage: host.pose, inputs: {in: rig.pose.0}}\n");
  EXPECT_TRUE(has_diagnostic(plain, "unknown_port", "output 'rig.pose' is not an array: write 'rig.pose' without .0"))
      << core::format_diagnostics(plain.diagnostics);
  const auto syntax = validate("nodes:\n  - {id: rig, stage: host.rig}\n  - {id: rec, stage: host.rec, inputs: {in: rig.view.one}}\n");
  EXPECT_TRUE(has_diagnostic(syntax, "bad_structure", "'node.port.k' for element k of an array output (e.g. 'scene.image.0'), a list of them, or {from: node.port, policy: ...}; got 'rig.view.one'"))
      << core::format_diagnostics(syntax.diagnostics);
  EXPECT_EQ(syntax.diagnostics.front().loc.line, 3) << "the line of the reference";

  core::RunResult r = run("nodes:\n  - {id: rig, stage: host.rig}\n  - {id: rec, stage: host.rec, inputs: {in: rig.view.3}}\n");
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.failure->node_id, "rec");
  EXPECT_NE(r.failure->message.find("input 'in' reads rig.view.3, but 'rig' has 3 elements on 'view' (0..2) in this run"),
            std::string::npos) << r.failure->str();
  EXPECT_TRUE(calls("rec").empty()) << "stopped before any call";
  r = run("nodes:\n  - {id: rig, stage: host.unsized}\n  - {id: rec, stage: host.rec, inputs: {in: rig.view.0}}\n");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.failure->message.find("did not say how many elements its array output 'view' has"), std::string::npos)
      << r.failure->str();
  r = run("nodes:\n  - {id: rig, stage: host.overflow}\n  - {id: rec, stage: host.rec, inputs: {in: rig.view.0}}\n");
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.failure->message.find("emitted on element 2 of output 'view', which has 2 elements"), std::string::npos)
      << r.failure->str();
}

// --live: a 200 Hz source beside a consumer that needs 20 ms a call. The source never waits: what
// the pipeline cannot take is dropped and counted, and every call is either delivered or counted.
TEST_F(StreamsTest, LiveSourcesDropWhatTheConsumerCannotTakeAndCountIt) {
  source("host.imu", every(5, 0, 300));  // 61 calls
  registry_.add_stage(host_stage("host.slow", Contract{}.input(SlowSink::kIn),
                                 [] { return std::make_unique<SlowSink>(); }));
  const std::string yaml = "nodes:\n  - {id: imu, stage: host.imu}\n  - {id: slow, stage: host.slow, inputs: {in: imu.out}}\n";
  for (size_t buffer : {size_t{1}, size_t{1000}}) {
    SlowSink::stamps.clear();
    core::RunOptions options;
    options.live = true;
    options.live_buffer = buffer;
    const core::RunResult r = run(yaml, 2, options);
    ASSERT_TRUE(r.ok) << r.failure->str();
    const double dropped = metric(r, "imu", "live_dropped_count");
    EXPECT_EQ(static_cast<double>(SlowSink::stamps.size()) + dropped, 61) << "delivered + dropped = every call";
    EXPECT_TRUE(std::is_sorted(SlowSink::stamps.begin(), SlowSink::stamps.end()));
    if (buffer == 1) {
      // 300 ms of input; 20 ms a call: at most ~15 calls plus the few steps in flight fit.
      EXPECT_GT(dropped, 20);
      ASSERT_EQ(r.stream_warnings.size(), 1u);
      EXPECT_NE(r.stream_warnings[0].find("node 'imu': "), std::string::npos);
      EXPECT_NE(r.stream_warnings[0].find(" of 61 calls dropped: the pipeline did not keep up with the live source"),
                std::string::npos) << r.stream_warnings[0];
    } else {
      EXPECT_EQ(dropped, 0) << "a step may carry every call: none is dropped";
    }
  }
  // Replay (not live) never drops: the clock waits for the pipeline.
  SlowSink::stamps.clear();
  const core::RunResult replay = run(yaml);
  ASSERT_TRUE(replay.ok);
  EXPECT_EQ(SlowSink::stamps.size(), 61u);
  EXPECT_TRUE(!replay.metrics.count("imu") || !replay.metrics.at("imu").count("live_dropped_count"));
  // Live needs timed sources.
  registry_.add_stage(host_stage("host.frames", Contract{}.output(ListSource::kOut),
                                 [] { return std::make_unique<FrameSource>(); }));
  core::RunOptions live;
  live.live = true;
  const core::RunResult lockstep =
      run("nodes:\n  - {id: frames, stage: host.frames}\n  - {id: slow, stage: host.slow, inputs: {in: frames.out}}\n", 2, live);
  ASSERT_FALSE(lockstep.ok);
  EXPECT_NE(lockstep.failure->message.find("a live run needs timed sources"), std::string::npos) << lockstep.failure->str();
}

// Ends the run (ProcessContext::end_run) at its first call at or after 50 ms; records every stamp.
class EndingSink final : public visionpipe::Stage {
 public:
  static constexpr visionpipe::InputPort<ImuSample> kIn{"in", "samples"};
  static inline std::vector<std::int64_t> stamps;
  void process(ProcessContext& ctx) override {
    stamps.push_back(ctx.timestamp_ns());
    if (ctx.timestamp_ns() >= 50 * kMs) ctx.end_run();
  }
};

TEST_F(StreamsTest, AStageEndingATimedRunStopsTheClockAndTheRunSucceeds) {
  source("host.imu", every(5, 0, 1000));  // 201 calls
  registry_.add_stage(host_stage("host.ending", Contract{}.input(EndingSink::kIn),
                                 [] { return std::make_unique<EndingSink>(); }));
  for (int threads : {1, 2, 4}) {
    EndingSink::stamps.clear();
    const core::RunResult r =
        run("nodes:\n  - {id: imu, stage: host.imu}\n  - {id: ending, stage: host.ending, inputs: {in: imu.out}}\n",
            threads);
    ASSERT_TRUE(r.ok) << r.failure->str();
    EXPECT_FALSE(r.interrupted);
    // Every stamp up to the request and the few steps in flight after it, in order, none skipped.
    ASSERT_GE(EndingSink::stamps.size(), 11u);
    EXPECT_LT(EndingSink::stamps.size(), 201u);
    for (size_t k = 0; k < EndingSink::stamps.size(); ++k) EXPECT_EQ(EndingSink::stamps[k], static_cast<std::int64_t>(5 * k) * kMs);
  }
}

}  // namespace
