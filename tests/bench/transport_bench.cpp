// Packets between two processes over DDS against a direct in-process edge: positions (points3d,
// one target) at 100 Hz and 640x480 BGR images at 30 Hz.
//
// BM_DdsTwoProcesses: this process publishes through the transport plugin's DDS link (codec +
//   Cyclone DDS, reliable, keep all: what transport.publish does), a second process (this program
//   started again with --subscriber) takes each sample and decodes it (transport.subscribe's
//   work). Each packet is stamped with CLOCK_MONOTONIC (steady_clock, one clock for every process
//   on the machine) just before it is encoded; the subscriber's latency is decode-done minus that.
// BM_InProcessEdge: the same packets, stamped the same way, from a source to a sink of one
//   pipeline run by the executor (2 threads): the edge the transport replaces.
// Both pace the packets at the rate (sleep until each slot), so a latency is one packet's, not a queue's.
//
// Counters:
//   latency_us_p50, latency_us_p99  stamp -> received and decoded
//   cpu_us_per_msg                  CPU time (user + system, all threads) of the processes
//                                   involved, per packet; for DDS also split: pub_, sub_cpu_us_per_msg
//   messages                        packets received (must equal those sent)
//
// DDS traffic stays on 127.0.0.1 (share/transport/loopback.xml, set as CYCLONEDDS_URI unless set).
// Run: build/bin/visionpipe_transport_bench
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>
#include <visionpipe/core/executor.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/visionpipe.hpp>

#include "dds_link.hpp"
#include "host_stage.hpp"
#include "pipeline_builder.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using visionpipe::Packet;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// CPU time of this process (every thread), in microseconds.
double process_cpu_us() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e6 +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Load {
  const char* type;
  double rate_hz;
  int count;
};
constexpr Load kPositions{"points3d", 100, 300};
constexpr Load kImages{"image", 30, 150};

// The packet of one load; the same every time (its content does not change the cost).
Packet make_packet(const Load& load) {
  if (std::string(load.type) == "image") {
    static const cv::Mat pixels = [] {
      cv::Mat m(480, 640, CV_8UC3);
      cv::randu(m, 0, 255);
      return m;
    }();
    return Packet::make(visionpipe::Image{pixels, "left"});
  }
  visionpipe::Points3D p;
  p.points = {{0.41, -0.12, 2.3}};
  p.ids = {1};
  p.covariance = {cv::Matx33d::eye() * 1e-4};
  p.frame = "world";
  return Packet::make(p);
}

const visionpipe::core::Registry& sdk_types() {
  static const visionpipe::core::Registry registry;
  return registry;
}

// --- the subscriber process ---------------------------------------------------------------

// Takes and decodes until the end-of-stream sample; prints "latencies_us... cpu_us" on stdout.
int run_subscriber(const std::string& topic) {
  visionpipe::transport::DdsReader reader(0, topic, {});
  std::vector<double> latencies;
  const double cpu0 = process_cpu_us();
  while (true) {
    auto sample = reader.take(std::chrono::seconds(30));
    if (!sample) {
      std::cerr << "subscriber: no sample for 30 s\n";
      return 1;
    }
    if (sample->header.end_of_stream) break;
    const Packet p = sdk_types().packet_type(sample->header.type_name)->decode(sample->payload);
    latencies.push_back(static_cast<double>(now_ns() - p.timestamp_ns()) * 1e-3);
  }
  const double cpu = process_cpu_us() - cpu0;
  std::cout << cpu << " " << latencies.size();
  for (double l : latencies) std::cout << " " << l;
  std::cout << "\n";
  return 0;
}

// --- the benchmarks -------------------------------------------------------------------------

void BM_DdsTwoProcesses(benchmark::State& state, Load load) {
  for (auto _ : state) {
    const std::string topic = "vp_bench/" + std::to_string(::getpid()) + "/" + load.type;
    int out[2];
    if (::pipe(out) != 0) return state.SkipWithError("pipe");
    const pid_t child = ::fork();
    if (child == 0) {
      ::dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      const char* self = "/proc/self/exe";
      ::execl(self, self, "--subscriber", topic.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(out[1]);
    double pub_cpu = 0;
    {
      visionpipe::transport::DdsWriter writer(0, topic, {});
      while (writer.matched_subscribers() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // both sides discovered each other
      const Packet base = make_packet(load);
      const visionpipe::PacketTypeInfo& type = *sdk_types().packet_type(load.type);
      const double cpu0 = process_cpu_us();
      const auto start = Clock::now();
      const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / load.rate_hz));
      for (int k = 0; k < load.count; ++k) {
        std::this_thread::sleep_until(start + k * period);
        const std::int64_t stamp = now_ns();
        const Packet p = base.with_frame(static_cast<std::uint64_t>(k), stamp);
        writer.write({load.type, type.layout_version, stamp, static_cast<std::uint64_t>(k),
                      static_cast<std::uint64_t>(k), false},
                     type.encode(p));
      }
      writer.write({load.type, type.layout_version, 0, 0, static_cast<std::uint64_t>(load.count), true}, {});
      writer.wait_for_acks(std::chrono::seconds(30));
      pub_cpu = process_cpu_us() - cpu0;
    }
    std::string text;
    char buffer[65536];
    for (ssize_t n; (n = ::read(out[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<size_t>(n));
    ::close(out[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    std::istringstream in(text);
    double sub_cpu = 0;
    size_t n = 0;
    in >> sub_cpu >> n;
    std::vector<double> latencies(n);
    for (double& l : latencies) in >> l;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !in) return state.SkipWithError("the subscriber failed");
    state.counters["latency_us_p50"] = percentile(latencies, 0.50);
    state.counters["latency_us_p99"] = percentile(latencies, 0.99);
    state.counters["pub_cpu_us_per_msg"] = pub_cpu / load.count;
    state.counters["sub_cpu_us_per_msg"] = sub_cpu / load.count;
    state.counters["cpu_us_per_msg"] = (pub_cpu + sub_cpu) / load.count;
    state.counters["messages"] = static_cast<double>(n);
  }
}

// The in-process edge: a paced, stamped source and a sink of one pipeline.
struct EdgeLog {
  Load load{};
  Packet base;
  std::vector<double> latency_us;
  Clock::time_point start;
} g_edge;

class PacedSource final : public visionpipe::Stage {
 public:
  void process(visionpipe::ProcessContext& ctx) override {
    const auto k = static_cast<int>(ctx.frame_index());
    if (k >= g_edge.load.count) return ctx.end_of_stream();
    if (k == 0) g_edge.start = Clock::now();
    std::this_thread::sleep_until(g_edge.start +
                                  k * std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / g_edge.load.rate_hz)));
    ctx.set_timestamp_ns(now_ns());
    ctx.emit("out", g_edge.base);
  }
};

class StampSink final : public visionpipe::Stage {
 public:
  void process(visionpipe::ProcessContext& ctx) override {
    const Packet* p = ctx.input("in");
    g_edge.latency_us.push_back(static_cast<double>(now_ns() - p->timestamp_ns()) * 1e-3);
  }
};

visionpipe::core::Registry& edge_registry(const std::string& type) {
  static std::map<std::string, visionpipe::core::Registry*> registries;
  auto& r = registries[type];
  if (!r) {
    r = new visionpipe::core::Registry();
    visionpipe::Contract source;
    source.outputs.push_back({.name = "out", .type = type, .doc = "the paced packets"});
    visionpipe::Contract sink;
    sink.inputs.push_back({.name = "in", .type = type, .doc = "the packets"});
    r->add_stage(vp_test::host_stage("bench.paced_source", source, [] { return std::make_unique<PacedSource>(); }));
    r->add_stage(vp_test::host_stage("bench.stamp_sink", sink, [] { return std::make_unique<StampSink>(); }));
  }
  return *r;
}

void BM_InProcessEdge(benchmark::State& state, Load load) {
  auto& registry = edge_registry(load.type);
  visionpipe_test::PipelineBuilder b(registry, "edge");
  b.node("source", "bench.paced_source");
  b.node("sink", "bench.stamp_sink", {}, {{"in", "source.out"}});
  for (auto _ : state) {
    g_edge.load = load;
    g_edge.base = make_packet(load);
    g_edge.latency_us.clear();
    visionpipe::core::RunOptions options;
    options.threads = 2;
    const double cpu0 = process_cpu_us();
    const auto result = visionpipe::core::run_pipeline(b.pipeline(), registry, options);
    const double cpu = process_cpu_us() - cpu0;
    if (!result.ok) return state.SkipWithError(result.failure->str().c_str());
    state.counters["latency_us_p50"] = percentile(g_edge.latency_us, 0.50);
    state.counters["latency_us_p99"] = percentile(g_edge.latency_us, 0.99);
    state.counters["cpu_us_per_msg"] = cpu / load.count;
    state.counters["messages"] = static_cast<double>(g_edge.latency_us.size());
  }
}

BENCHMARK_CAPTURE(BM_DdsTwoProcesses, positions_100hz, kPositions)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_InProcessEdge, positions_100hz, kPositions)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_DdsTwoProcesses, images_640x480_30hz, kImages)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_InProcessEdge, images_640x480_30hz, kImages)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (!std::getenv("CYCLONEDDS_URI")) {
    const std::string uri = "file://" + std::string(VISIONPIPE_SOURCE_DIR) + "/share/transport/loopback.xml";
    ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
  if (argc == 3 && std::strcmp(argv[1], "--subscriber") == 0) return run_subscriber(argv[2]);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
