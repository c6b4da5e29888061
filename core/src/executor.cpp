// The executor: a validated pipeline becomes a oneTBB flow graph that frames stream through.
//
// Graph shape, for N stages:
//
//   ticker (input_node) -> limiter (limiter_node, frames in flight) -> sequencer[s] -> stage[s]
//   stage[p] -> (gate[c] when c has several producers) -> sequencer[c] -> stage[c]
//
// A frame is one FrameState* travelling through every node, even nodes that skip it, so that every
// sequencer sees the contiguous frame indices 0, 1, 2, ... it needs. The frame state holds one
// packet slot per (node, output port) and, per node, the number of producers that have not yet
// finished the frame: the gate of a node with several producers forwards the frame only when the
// last producer is done, so a stage always reads the inputs of one frame. The sequencer in front of
// each stage releases frames in index order and the stage node is serial: a stage sees frames in
// increasing order and never runs twice at once, whatever the thread count and arrival order. When
// the last node is done with a frame, its packets are released and the limiter lets the next frame
// in, so memory is bounded by the frames in flight.
//
// Failure: the first failure (or stop request) sets `stopping_`; the ticker starts no new frames
// and the frames in flight drain through the graph without process() calls.

#include "visionpipe/core/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "executor_context.hpp"
#include "executor_timing.hpp"
#include "executor_trace.hpp"
#include "stage_failure.hpp"
#include "visionpipe/core/metrics.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::core {

std::string RunFailure::str() const {
  std::ostringstream os;
  if (phase == "interrupt") {
    os << "interrupted: " << message;
    return os.str();
  }
  if (node_id.empty()) {
    os << "run";
  } else {
    os << "node '" << node_id << "'";
    if (!stage.empty()) {
      os << " (stage " << stage;
      if (!plugin.empty()) os << ", plugin " << plugin;
      os << ")";
    }
  }
  os << " failed";
  if (!phase.empty()) os << " in " << phase;
  if (frame_index) os << " at frame " << *frame_index;
  os << ": " << message;
  return os.str();
}

namespace {

namespace flow = tbb::flow;
using Clock = std::chrono::steady_clock;
using internal::CaughtError;
using internal::describe_current_exception;
using internal::LatencyHistogram;
using internal::StageOpenContext;
using internal::StageProcessContext;
using internal::TraceWriter;

double to_ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct FrameState {
  std::uint64_t index = 0;
  std::vector<Packet> slots;                          // node_output_offset[node] + output port
  std::unique_ptr<std::atomic<int>[]> pending_producers;  // per node
  std::atomic<int> nodes_remaining{0};
  std::atomic<bool> produced{false};  // some source emitted a packet
  std::atomic<bool> dropped{false};   // a node did not process it because the run was stopping
};

// Frame states are recycled: the pool holds about `frames in flight` of them, so a long run
// allocates no per-frame bookkeeping.
class FramePool {
 public:
  FramePool(size_t slot_count, std::vector<int> producer_counts)
      : slot_count_(slot_count), producer_counts_(std::move(producer_counts)) {}

  FrameState* acquire(std::uint64_t index) {
    FrameState* f = nullptr;
    {
      std::lock_guard lock(mutex_);
      if (!free_.empty()) {
        f = free_.back();
        free_.pop_back();
      } else {
        all_.push_back(std::make_unique<FrameState>());
        f = all_.back().get();
        f->slots.resize(slot_count_);
        f->pending_producers = std::make_unique<std::atomic<int>[]>(producer_counts_.size());
      }
    }
    f->index = index;
    for (size_t i = 0; i < producer_counts_.size(); ++i)
      f->pending_producers[i].store(producer_counts_[i], std::memory_order_relaxed);
    f->nodes_remaining.store(static_cast<int>(producer_counts_.size()), std::memory_order_relaxed);
    f->produced.store(false, std::memory_order_relaxed);
    f->dropped.store(false, std::memory_order_relaxed);
    return f;
  }

  // The frame's packets must already be released.
  void release(FrameState* f) {
    std::lock_guard lock(mutex_);
    free_.push_back(f);
  }

 private:
  size_t slot_count_;
  std::vector<int> producer_counts_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<FrameState>> all_;
  std::vector<FrameState*> free_;
};

struct NodeRuntime {
  const ResolvedNode* decl = nullptr;
  const StageEntry* entry = nullptr;
  std::shared_ptr<Stage> stage;
  bool opened = false;
  bool is_source = false;
  std::vector<int> input_slots;          // per contract input: slot index, -1 when not connected
  std::vector<std::span<const Packet>> input_ptrs;  // per contract input, this frame's packets
  size_t output_offset = 0;
  std::vector<size_t> consumers;  // distinct nodes reading this node's outputs
  int producer_count = 0;         // distinct nodes this node reads from
  std::unique_ptr<StageProcessContext> context;
  std::unique_ptr<StageOpenContext> open_context;  // kept until close(): stages log through it there
  LatencyHistogram timing;
  std::uint64_t next_frame = 0;  // the frame index this node must see next
  bool source_done = false;
};

class PipelineRun {
 public:
  PipelineRun(const ValidatedPipeline& pipeline, const Registry& registry, const RunOptions& options)
      : pipeline_(pipeline), registry_(registry), options_(options) {}

  RunResult run() {
    const auto started = Clock::now();
    origin_ = started;
    if (prepare() && start_trace() && construct_stages() && open_stages()) stream_frames();
    close_stages();
    collect_metrics();
    finish_trace();
    return make_result(started);
  }

 private:
  using Sequencer = flow::sequencer_node<FrameState*>;
  using StageNode = flow::multifunction_node<FrameState*, std::tuple<FrameState*>, flow::rejecting>;
  using GateNode = flow::multifunction_node<FrameState*, std::tuple<FrameState*>>;

  // --- setup -----------------------------------------------------------------------------------

  void fail_run(const std::string& message) {
    RunFailure f;
    f.phase = "run";
    f.message = message;
    record_failure(std::move(f));
  }

  RunFailure node_failure(size_t i, std::string phase, std::optional<std::uint64_t> frame,
                          CaughtError error) const {
    RunFailure f;
    const NodeRuntime& n = nodes_[i];
    f.node_id = n.decl->id;
    if (n.entry) {
      f.stage = n.entry->info.name;
      f.plugin = n.entry->plugin_name;
    }
    f.frame_index = frame;
    f.phase = std::move(phase);
    f.message = std::move(error.message);
    f.detail = std::move(error.detail);
    return f;
  }

  // Maps every connection to a packet slot. The validator guarantees all of this; the checks keep
  // a hand-built or stale pipeline from reading out of bounds.
  bool prepare() {
    if (options_.threads < 0) {
      fail_run("threads must be 0 (all cores) or more, got " + std::to_string(options_.threads));
      return false;
    }
    threads_ = options_.threads > 0 ? options_.threads : std::max(1, tbb::info::default_concurrency());
    frames_in_flight_ = options_.max_frames_in_flight > 0
                            ? options_.max_frames_in_flight
                            : std::max<size_t>(2, 2 * static_cast<size_t>(threads_));
    if (pipeline_.nodes.empty()) {
      fail_run("the pipeline has no nodes");
      return false;
    }
    nodes_.resize(pipeline_.nodes.size());
    for (size_t i = 0; i < nodes_.size(); ++i) {
      nodes_[i].decl = &pipeline_.nodes[i];
      nodes_[i].entry = nodes_[i].decl->stage;
    }
    size_t slots = 0;
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      if (!n.entry) {
        record_failure(node_failure(i, "construct", std::nullopt, {"the node has no resolved stage", ""}));
        return false;
      }
      n.output_offset = slots;
      slots += n.entry->info.contract.outputs.size();
    }
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      const Contract& contract = n.entry->info.contract;
      n.is_source = contract.is_source();
      n.input_slots.assign(contract.inputs.size(), -1);
      n.input_ptrs.assign(contract.inputs.size(), {});
      std::vector<size_t> producers;
      for (const ResolvedInput& in : n.decl->inputs) {
        auto bad = [&](const std::string& why) {
          record_failure(node_failure(i, "construct", std::nullopt,
                                      {"input '" + in.port + "': " + why + " (was the pipeline validated?)", ""}));
          return false;
        };
        if (in.from_node >= i) return bad("its producer does not come before it in topological order");
        const NodeRuntime& producer = nodes_[in.from_node];
        const auto& outputs = producer.entry->info.contract.outputs;
        const auto out = std::find_if(outputs.begin(), outputs.end(),
                                      [&](const PortSpec& p) { return p.name == in.from_port; });
        if (out == outputs.end())
          return bad("node '" + producer.decl->id + "' has no output port '" + in.from_port + "'");
        const auto port = std::find_if(contract.inputs.begin(), contract.inputs.end(),
                                       [&](const PortSpec& p) { return p.name == in.port; });
        if (port == contract.inputs.end()) return bad("the stage has no such input port");
        n.input_slots[static_cast<size_t>(port - contract.inputs.begin())] =
            static_cast<int>(producer.output_offset + static_cast<size_t>(out - outputs.begin()));
        if (std::find(producers.begin(), producers.end(), in.from_node) == producers.end())
          producers.push_back(in.from_node);
      }
      // Only optional inputs, none connected: the node never has anything to process. The frames
      // still pass through it (fed by the ticker), so that the graph's bookkeeping stays uniform.
      if (!n.is_source && producers.empty())
        spdlog::warn("[{}] none of its (optional) inputs is connected: {} will never be called",
                     n.decl->id, n.entry->info.name);
      n.producer_count = static_cast<int>(producers.size());
      for (size_t p : producers) nodes_[p].consumers.push_back(i);
      if (n.is_source) ++sources_remaining_;
      n.context = std::make_unique<StageProcessContext>(
          n.decl->id, contract, std::vector<const std::atomic<bool>*>{&stopping_, options_.stop});
    }
    std::vector<int> producer_counts;
    for (const NodeRuntime& n : nodes_) producer_counts.push_back(n.producer_count);
    pool_ = std::make_unique<FramePool>(slots, std::move(producer_counts));
    return true;
  }

  bool start_trace() {
    if (!options_.trace_file) return true;
    try {
      trace_ = std::make_unique<TraceWriter>(*options_.trace_file, origin_,
                                             pipeline_.name.empty() ? "visionpipe" : pipeline_.name);
      return true;
    } catch (...) {
      fail_run(describe_current_exception().message);
      return false;
    }
  }

  bool construct_stages() {
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      try {
        n.stage = registry_.create_stage(*n.entry, n.decl->params);
        if (!n.stage) throw Error("the stage factory returned no stage");
      } catch (...) {
        record_failure(node_failure(i, "construct", std::nullopt, describe_current_exception()));
        return false;
      }
    }
    return true;
  }

  bool open_stages() {
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      n.open_context = std::make_unique<StageOpenContext>(n.decl->id, options_.output_dir);
      const auto t0 = Clock::now();
      try {
        n.stage->open(*n.open_context);
        n.opened = true;
      } catch (...) {
        trace_event(i, t0, Clock::now(), std::nullopt, "open");
        record_failure(node_failure(i, "open", std::nullopt, describe_current_exception()));
        return false;
      }
      trace_event(i, t0, Clock::now(), std::nullopt, "open");
    }
    return true;
  }

  // --- streaming -------------------------------------------------------------------------------

  void stream_frames() {
    // Results must not depend on the thread count, and --threads must mean what it says, also for
    // OpenCV's own parallel loops inside stages.
    tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(threads_));
    struct OpenCvThreads {
      int previous = cv::getNumThreads();
      explicit OpenCvThreads(int n) { cv::setNumThreads(n); }
      ~OpenCvThreads() { cv::setNumThreads(previous); }
    } opencv_threads(threads_);
    tbb::task_arena arena(threads_);
    arena.execute([this] { run_graph(); });
  }

  void run_graph() {
    flow::graph g;
    flow::input_node<FrameState*> ticker(g, [this](tbb::flow_control& fc) { return next_frame(fc); });
    flow::limiter_node<FrameState*, int> limiter(g, frames_in_flight_);
    limiter_decrement_ = &limiter.decrementer();

    std::vector<std::unique_ptr<Sequencer>> sequencers;
    std::vector<std::unique_ptr<StageNode>> stage_nodes;
    std::vector<std::unique_ptr<GateNode>> gates(nodes_.size());
    for (size_t i = 0; i < nodes_.size(); ++i) {
      sequencers.push_back(std::make_unique<Sequencer>(
          g, [](FrameState* const& f) -> size_t { return static_cast<size_t>(f->index); }));
      stage_nodes.push_back(std::make_unique<StageNode>(
          g, flow::serial,
          [this, i](FrameState* const& f, StageNode::output_ports_type& ports) {
            run_node(i, *f);
            std::get<0>(ports).try_put(f);
            node_finished(*f);  // last: `f` may be recycled once every node is done with it
          }));
      flow::make_edge(*sequencers[i], *stage_nodes[i]);
      if (nodes_[i].producer_count > 1) {
        gates[i] = std::make_unique<GateNode>(
            g, flow::unlimited, [this, i](FrameState* const& f, GateNode::output_ports_type& ports) {
              if (f->pending_producers[i].fetch_sub(1, std::memory_order_acq_rel) == 1)
                std::get<0>(ports).try_put(f);
            });
        flow::make_edge(flow::output_port<0>(*gates[i]), *sequencers[i]);
      }
    }
    for (size_t i = 0; i < nodes_.size(); ++i) {
      for (size_t c : nodes_[i].consumers) {
        if (gates[c])
          flow::make_edge(flow::output_port<0>(*stage_nodes[i]), *gates[c]);
        else
          flow::make_edge(flow::output_port<0>(*stage_nodes[i]), *sequencers[c]);
      }
      if (nodes_[i].producer_count == 0) flow::make_edge(limiter, *sequencers[i]);
    }
    flow::make_edge(ticker, limiter);
    ticker.activate();
    g.wait_for_all();
    limiter_decrement_ = nullptr;
  }

  // The ticker: called by the input node, one frame at a time.
  FrameState* next_frame(tbb::flow_control& fc) {
    const bool stop_requested = options_.stop && options_.stop->load(std::memory_order_relaxed);
    if (stop_requested) request_interrupt();
    if (stop_requested || stopping_.load(std::memory_order_acquire) ||
        sources_remaining_.load(std::memory_order_acquire) == 0 ||
        (options_.max_frames && next_index_ >= *options_.max_frames)) {
      fc.stop();
      return nullptr;
    }
    return pool_->acquire(next_index_++);
  }

  void run_node(size_t i, FrameState& f) {
    NodeRuntime& n = nodes_[i];
    try {
      if (f.index != n.next_frame) {
        // The sequencer makes this impossible; checked because a stateful stage would silently
        // compute garbage if it ever happened.
        record_failure(node_failure(i, "process", f.index,
                                    {"internal error: frame " + std::to_string(f.index) +
                                         " arrived while frame " + std::to_string(n.next_frame) +
                                         " was expected",
                                     ""}));
      }
      n.next_frame = f.index + 1;
      if (options_.stop && options_.stop->load(std::memory_order_relaxed)) request_interrupt();
      if (stopping_.load(std::memory_order_acquire)) {  // draining: no more process() calls
        f.dropped.store(true, std::memory_order_relaxed);
        return;
      }

      std::int64_t timestamp_ns = 0;
      if (n.is_source) {
        if (n.source_done) return;
      } else {
        bool any_present = false;
        for (size_t k = 0; k < n.input_slots.size(); ++k) {
          const int slot = n.input_slots[k];
          const Packet* p = slot >= 0 && !f.slots[static_cast<size_t>(slot)].empty()
                                ? &f.slots[static_cast<size_t>(slot)]
                                : nullptr;
          n.input_ptrs[k] = p ? std::span<const Packet>(p, 1) : std::span<const Packet>{};
          if (p) {
            if (!any_present) timestamp_ns = p->timestamp_ns();  // inherited from the first input
            any_present = true;
          } else if (n.entry->info.contract.inputs[k].required) {
            return;  // a required input is absent: the stage skips this frame
          }
        }
        // Nothing at all arrived (e.g. only optional inputs, all absent): nothing to do.
        if (!any_present) return;
      }

      StageProcessContext& ctx = *n.context;
      ctx.begin_frame(f.index, timestamp_ns, n.input_ptrs.data(), &f.slots[n.output_offset]);
      const auto t0 = Clock::now();
      bool threw = false;
      CaughtError error;
      try {
        n.stage->process(ctx);
      } catch (...) {
        threw = true;
        error = describe_current_exception();
      }
      const auto t1 = Clock::now();
      // The call in which a source ends its stream produced no frame: not a frame in the table.
      if (!ctx.ended_stream())
        n.timing.record(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
      trace_event(i, t0, t1, f.index, nullptr);
      if (threw) {
        ctx.abandon_frame();
        f.dropped.store(true, std::memory_order_relaxed);
        record_failure(node_failure(i, "process", f.index, std::move(error)));
        return;
      }
      const bool emitted = ctx.finish_frame();
      if (n.is_source) {
        if (ctx.ended_stream()) {
          n.source_done = true;
          sources_remaining_.fetch_sub(1, std::memory_order_acq_rel);
        } else if (emitted) {
          f.produced.store(true, std::memory_order_relaxed);
        }
      }
    } catch (...) {
      // Only the executor's own bookkeeping can get here (e.g. out of memory while tracing).
      record_failure(node_failure(i, "process", f.index, describe_current_exception()));
    }
  }

  void node_finished(FrameState& f) {
    if (f.nodes_remaining.fetch_sub(1, std::memory_order_acq_rel) != 1) return;
    // Every node is done with the frame: release its packets before the next frame may enter.
    for (Packet& slot : f.slots) slot = Packet{};
    // Counted: frames that some source produced and that every node handled to the end.
    const bool counted = f.produced.load(std::memory_order_relaxed) && !f.dropped.load(std::memory_order_relaxed);
    pool_->release(&f);
    if (counted) {
      const std::uint64_t done = frames_done_.fetch_add(1, std::memory_order_acq_rel) + 1;
      if (options_.on_frame_done) {
        try {
          options_.on_frame_done(done);
        } catch (...) {
          fail_run("the progress callback threw: " + describe_current_exception().message);
        }
      }
    }
    limiter_decrement_->try_put(1);
  }

  // --- failure ---------------------------------------------------------------------------------

  void record_failure(RunFailure f) {
    std::lock_guard lock(failure_mutex_);
    if (!failure_) {
      spdlog::debug("run failure: {}", f.str());
      failure_ = std::move(f);
    } else {
      later_failures_.push_back(std::move(f));
    }
    stopping_.store(true, std::memory_order_release);
  }

  void request_interrupt() {
    std::lock_guard lock(failure_mutex_);
    if (!failure_) {
      RunFailure f;
      f.phase = "interrupt";
      f.message = "the run was stopped on request (e.g. Ctrl-C) after " +
                  std::to_string(frames_done_.load()) +
                  " frames; frames in flight were dropped, every stage was closed";
      failure_ = std::move(f);
      interrupted_ = true;
    }
    stopping_.store(true, std::memory_order_release);
  }

  // --- teardown --------------------------------------------------------------------------------

  void close_stages() {
    for (size_t k = nodes_.size(); k-- > 0;) {
      NodeRuntime& n = nodes_[k];
      if (!n.opened) continue;
      const auto t0 = Clock::now();
      try {
        n.stage->close();
      } catch (...) {
        record_failure(node_failure(k, "close", std::nullopt, describe_current_exception()));
      }
      trace_event(k, t0, Clock::now(), std::nullopt, "close");
    }
  }

  void collect_metrics() {
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      if (!n.opened) continue;
      try {
        Metrics m = n.stage->metrics();
        // A key the contract does not declare fails the run: compare and its report read unit and
        // goal from the declaration, so a drifted name would be shown wrongly or not at all.
        const std::string undeclared = undeclared_metrics_message(n.entry->info.name, n.decl->id,
                                                                  n.entry->info.contract.metrics, m);
        if (!undeclared.empty()) record_failure(node_failure(i, "metrics", std::nullopt, {undeclared, ""}));
        if (!m.values.empty()) metrics_[n.decl->id] = std::move(m.values);
      } catch (...) {
        record_failure(node_failure(i, "metrics", std::nullopt, describe_current_exception()));
      }
    }
  }

  void trace_event(size_t i, Clock::time_point t0, Clock::time_point t1,
                   std::optional<std::uint64_t> frame, const char* phase) {
    if (trace_) trace_->complete_event(nodes_[i].decl->id, nodes_[i].entry->info.name, t0, t1, frame, phase);
  }

  void finish_trace() {
    if (!trace_) return;
    try {
      trace_->finish();
    } catch (...) {
      fail_run(describe_current_exception().message);
    }
    trace_.reset();
  }

  RunResult make_result(Clock::time_point started) {
    RunResult r;
    r.frames = frames_done_.load();
    r.timing.reserve(nodes_.size());
    for (const NodeRuntime& n : nodes_) {
      StageTiming t;
      t.node_id = n.decl->id;
      t.stage = n.entry ? n.entry->info.name : std::string();
      t.frames = n.timing.count();
      t.mean_ms = n.timing.mean_ms();
      t.p50_ms = n.timing.percentile_ms(0.50);
      t.p95_ms = n.timing.percentile_ms(0.95);
      t.max_ms = n.timing.max_ms();
      t.total_ms = n.timing.total_ms();
      r.timing.push_back(std::move(t));
    }
    r.metrics = std::move(metrics_);
    {
      std::lock_guard lock(failure_mutex_);
      r.failure = failure_;
      r.later_failures = later_failures_;
      r.interrupted = interrupted_;
    }
    r.ok = !r.failure.has_value();
    // Stages go before the result is handed out, while their libraries are surely loaded.
    for (NodeRuntime& n : nodes_) n.stage.reset();
    r.wall_ms = to_ms(Clock::now() - started);
    return r;
  }

  const ValidatedPipeline& pipeline_;
  const Registry& registry_;
  const RunOptions& options_;
  Clock::time_point origin_;
  int threads_ = 1;
  size_t frames_in_flight_ = 2;
  std::vector<NodeRuntime> nodes_;
  std::unique_ptr<FramePool> pool_;
  std::unique_ptr<TraceWriter> trace_;
  flow::receiver<int>* limiter_decrement_ = nullptr;

  std::uint64_t next_index_ = 0;  // ticker only
  std::atomic<int> sources_remaining_{0};
  std::atomic<std::uint64_t> frames_done_{0};
  std::atomic<bool> stopping_{false};

  std::mutex failure_mutex_;
  std::optional<RunFailure> failure_;
  std::vector<RunFailure> later_failures_;
  bool interrupted_ = false;

  std::map<std::string, std::map<std::string, double>> metrics_;
};

}  // namespace

RunResult run_pipeline(const ValidatedPipeline& pipeline, const Registry& registry,
                       const RunOptions& options) {
  PipelineRun run(pipeline, registry, options);
  return run.run();
}

void write_run_reports(const RunResult& result, const std::filesystem::path& dir) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [node, values] : result.metrics) {
    nlohmann::json per_node = nlohmann::json::object();
    for (const auto& [name, value] : values)
      per_node[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
    metrics[node] = std::move(per_node);
  }

  nlohmann::json stages = nlohmann::json::array();
  for (const StageTiming& t : result.timing) {
    stages.push_back({{"node", t.node_id},
                      {"stage", t.stage},
                      {"frames", t.frames},
                      {"mean_ms", t.mean_ms},
                      {"p50_ms", t.p50_ms},
                      {"p95_ms", t.p95_ms},
                      {"max_ms", t.max_ms},
                      {"total_ms", t.total_ms}});
  }
  nlohmann::json timing = {
      {"ok", result.ok},
      {"interrupted", result.interrupted},
      {"failure", result.failure ? nlohmann::json(result.failure->str()) : nlohmann::json(nullptr)},
      {"frames", result.frames},
      {"wall_ms", result.wall_ms},
      {"frames_per_second",
       result.wall_ms > 0 ? static_cast<double>(result.frames) * 1000.0 / result.wall_ms : 0.0},
      {"stages", std::move(stages)}};

  const auto dump = [](const nlohmann::json& j) {
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  };
  write_file_atomically(dir / "metrics.json", dump(metrics));
  write_file_atomically(dir / "timing.json", dump(timing));
}

std::vector<std::string> metrics_without_value(const RunResult& result) {
  std::vector<std::string> warnings;
  for (const auto& [node, values] : result.metrics)
    for (const auto& [name, value] : values)
      if (std::isnan(value))
        warnings.push_back("node '" + node + "': metric '" + name + "' has no value: nothing was scored");
  return warnings;
}

std::string format_timing_table(const RunResult& result) {
  const std::vector<std::string> header = {"node", "stage", "frames", "mean ms", "p50 ms", "p95 ms", "total ms"};
  std::vector<std::vector<std::string>> rows;
  const auto number = [](double v) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << v;
    return os.str();
  };
  for (const StageTiming& t : result.timing) {
    rows.push_back({t.node_id, t.stage, std::to_string(t.frames), number(t.mean_ms), number(t.p50_ms),
                    number(t.p95_ms), number(t.total_ms)});
  }
  std::vector<size_t> width(header.size());
  for (size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  std::ostringstream os;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (size_t c = 0; c < cells.size(); ++c) {
      if (c) os << "  ";
      // Names left-aligned, numbers right-aligned.
      if (c < 2)
        os << std::left << std::setw(static_cast<int>(width[c])) << cells[c];
      else
        os << std::right << std::setw(static_cast<int>(width[c])) << cells[c];
    }
    os << '\n';
  };
  line(header);
  for (const auto& row : rows) line(row);
  os << result.frames << " frames in " << number(result.wall_ms) << " ms";
  if (result.wall_ms > 0 && result.frames > 0)
    os << " (" << std::fixed << std::setprecision(1)
       << static_cast<double>(result.frames) * 1000.0 / result.wall_ms << " frames/s)";
  os << '\n';
  return os.str();
}

}  // namespace visionpipe::core
