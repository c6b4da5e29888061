// The executor: a validated pipeline becomes a oneTBB flow graph that steps stream through.
//
// Graph shape, for N stages:
//
//   ticker (input_node) -> limiter (limiter_node, steps in flight) -> sequencer[s] -> stage[s]
//   stage[p] -> (gate[c] when c has several producers) -> sequencer[c] -> stage[c]
//
// A step is one FrameState* travelling through every node, even nodes that do nothing with it, so
// that every sequencer sees the contiguous step indices 0, 1, 2, ... it needs. The step holds, per
// (node, output port), the packets that node emitted during the step, and per node a watermark: a
// key (timestamp, or frame index in lockstep mode) below which that node will emit nothing more.
// The gate of a node with several producers forwards the step when the last producer is done with
// it, so a node always sees all of a step's packets. The sequencer in front of each stage releases
// steps in index order and the stage node is serial: a stage sees packets in order and never runs
// twice at once, whatever the thread count and arrival order. When the last node is done with a
// step its packets are released and the limiter lets the next step in, so memory is bounded by the
// steps in flight and the input queues' capacities.
//
// Sources. Lockstep: the sources are called in their graph nodes, once per step (frame). Timed:
// the ticker is the replay clock: it calls the sources due at the earliest announced timestamp
// itself (serially, so it knows each one's next timestamp before making the next step), and their
// graph nodes only pass the step on.
//
// Matching. Each node keeps a queue per input connection. A call is due at the smallest key queued
// on an exact (triggering) input; it is made once every input can be resolved at that key, as the
// producers' watermarks tell (an exact input: the packet is there or the producer has passed the
// key; nearest: the producer has passed key + tolerance; ...). In lockstep every packet of a step
// has the step's key and every call resolves in its own step: today's behaviour, unchanged.
//
// Failure: the first failure (or stop request) sets `stopping_`; the ticker starts no new steps
// and the steps in flight drain through the graph without process() calls. A stage's end_run()
// sets `end_requested_`: the ticker starts no new steps (timed: one last flush step), and the steps
// in flight are processed as usual.

#include "visionpipe/core/executor.hpp"

#include <algorithm>
#include <deque>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <span>
#include <thread>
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
#include "visionpipe/core/validate.hpp"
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

// Keys order packets: timestamps (ns) in timed pipelines, frame indices in lockstep ones.
using Key = std::int64_t;
constexpr Key kNoKey = std::numeric_limits<Key>::min();
constexpr Key kForever = std::numeric_limits<Key>::max();  // a watermark: nothing more will come

Key saturating_add(Key a, Key b) { return a > kForever - b ? kForever : a + b; }

struct FrameState {
  std::uint64_t index = 0;                  // step index
  std::vector<std::vector<Packet>> slots;   // node_output_offset[node] + output port
  std::unique_ptr<Key[]> watermarks;        // per node, set when the node is done with the step
  std::unique_ptr<std::atomic<int>[]> pending_producers;  // per node
  std::atomic<int> nodes_remaining{0};
  std::atomic<bool> produced{false};  // some source emitted a packet
  std::atomic<bool> dropped{false};   // a node did not process it because the run was stopping
};

// Steps are recycled: the pool holds about `steps in flight` of them, so a long run allocates no
// per-step bookkeeping (the slots keep their capacity).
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
        f->watermarks = std::make_unique<Key[]>(producer_counts_.size());
        f->pending_producers = std::make_unique<std::atomic<int>[]>(producer_counts_.size());
      }
    }
    f->index = index;
    for (size_t i = 0; i < producer_counts_.size(); ++i) {
      f->pending_producers[i].store(producer_counts_[i], std::memory_order_relaxed);
      f->watermarks[i] = kNoKey;
    }
    f->nodes_remaining.store(static_cast<int>(producer_counts_.size()), std::memory_order_relaxed);
    f->produced.store(false, std::memory_order_relaxed);
    f->dropped.store(false, std::memory_order_relaxed);
    return f;
  }

  // The step's packets must already be released.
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

// Packets received on one connection and not yet used up, oldest first. A vector with a moving
// head: pushing and popping one packet per step allocates nothing once warm.
class PacketQueue {
 public:
  bool empty() const { return head_ == items_.size(); }
  size_t size() const { return items_.size() - head_; }
  const Packet& operator[](size_t k) const { return items_[head_ + k]; }
  const Packet& front() const { return items_[head_]; }
  const Packet& back() const { return items_.back(); }
  void push_back(Packet p) { items_.push_back(std::move(p)); }
  Packet pop_front() {
    Packet p = std::move(items_[head_]);
    ++head_;
    if (head_ == items_.size()) {
      items_.clear();
      head_ = 0;
    } else if (head_ >= 64 && head_ * 2 >= items_.size()) {
      items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    return p;
  }
  void clear() {
    items_.clear();
    head_ = 0;
  }

 private:
  std::vector<Packet> items_;
  size_t head_ = 0;
};

// One connection into a node's input (an array input has several).
struct Connection {
  size_t input = 0;         // contract input index
  size_t element = 0;       // position in an array input
  int slot = -1;            // producer's output slot
  size_t producer = 0;      // node index
  InputPolicy policy;
  size_t capacity = kDefaultInputQueueCapacity;
  PacketQueue queue;
  Key watermark = kNoKey;   // the producer's, as of the current step
  Key last_arrival = kNoKey;
  Packet held;              // latest: the newest packet at or before the last call; once: the first
  bool holds_once = false;
  // Counted for metrics.json and the run's warnings.
  std::uint64_t matched = 0, unmatched = 0, dropped = 0;
};

struct NodeRuntime {
  const ResolvedNode* decl = nullptr;
  const StageEntry* entry = nullptr;
  Contract contract;  // the stage's, ports typed by parameters resolved (node_contract)
  std::shared_ptr<Stage> stage;
  bool opened = false;
  bool is_source = false;
  std::vector<Connection> connections;
  std::vector<std::vector<size_t>> input_connections;  // per contract input: connection indices
  std::vector<std::vector<Packet>> call_inputs;        // per contract input, one call's packets
  std::vector<std::span<const Packet>> call_spans;     // views of call_inputs
  std::vector<Packet> call_outputs;                    // per output slot, one call's packet
  std::vector<char> call_matched;                      // per connection, for one call
  size_t output_offset = 0;
  // Per contract output: how many packet slots it has (1; an array output: the elements read
  // downstream). Where each starts: context->output_first_slot(), from output_offset.
  std::vector<size_t> output_slots;
  bool has_trigger = false;        // some exact input is connected
  std::vector<size_t> consumers;  // distinct nodes reading this node's outputs
  int producer_count = 0;         // distinct nodes this node reads from
  std::unique_ptr<StageProcessContext> context;
  std::unique_ptr<StageOpenContext> open_context;  // kept until close(): stages log through it there
  LatencyHistogram timing;
  std::uint64_t next_step = 0;  // the step index this node must see next
  // Sources.
  bool source_done = false;
  std::uint64_t packets_emitted = 0;       // timed sources: their calls, the frame index they see
  std::vector<std::uint64_t> port_packets; // timed sources: per output slot, the packets it carried
  std::optional<Key> next_timestamp;       // timed sources: what they announced
  // Live runs: the calls made for the step being prepared (slot, packet each), and the counts.
  std::deque<std::vector<std::pair<size_t, Packet>>> live_pending;
  std::uint64_t live_dropped = 0;
  // Runtime profiles, for a node they set: its index in ResolvedProfiles::nodes, the profile its
  // stage has, the next decision to look at, and the selector's node's watermark of this step.
  std::optional<size_t> profile_slot;
  size_t profile = 0;
  size_t next_decision = 0;
  Key selector_watermark = kNoKey;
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
    if (options_.live && !pipeline_.timed) {
      fail_run("a live run needs timed sources (they stamp packets from their own clock); this pipeline runs in lockstep");
      return false;
    }
    if (options_.live_buffer == 0) {
      fail_run("live_buffer must be 1 or more (the calls of a source one step keeps)");
      return false;
    }
    live_buffer_ = options_.live_buffer;
    frames_in_flight_ = options_.max_frames_in_flight > 0
                            ? options_.max_frames_in_flight
                            : std::max<size_t>(2, 2 * static_cast<size_t>(threads_));
    if (pipeline_.nodes.empty()) {
      fail_run("the pipeline has no nodes");
      return false;
    }
    try {
      frames_ = FrameTree(pipeline_.frames);  // validated: only a hand-built pipeline fails here
    } catch (...) {
      fail_run("the frame tree: " + describe_current_exception().message);
      return false;
    }
    nodes_.resize(pipeline_.nodes.size());
    for (size_t i = 0; i < nodes_.size(); ++i) {
      nodes_[i].decl = &pipeline_.nodes[i];
      nodes_[i].entry = nodes_[i].decl->stage;
    }
    for (size_t i = 0; i < nodes_.size(); ++i) {
      if (!nodes_[i].entry) {
        record_failure(node_failure(i, "construct", std::nullopt, {"the node has no resolved stage", ""}));
        return false;
      }
      nodes_[i].contract = node_contract(nodes_[i].entry->info.contract, nodes_[i].decl->params);
      const auto& outputs = nodes_[i].contract.outputs;
      for (const PortSpec& p : outputs) nodes_[i].output_slots.push_back(p.array ? 0 : 1);
    }
    // An array output keeps the elements some consumer reads (up to the highest one connected).
    for (const NodeRuntime& n : nodes_)
      for (const ResolvedInput& in : n.decl->inputs) {
        if (in.from_node >= nodes_.size() || !in.from_element) continue;
        NodeRuntime& producer = nodes_[in.from_node];
        const auto& outputs = producer.contract.outputs;
        for (size_t k = 0; k < outputs.size(); ++k)
          if (outputs[k].name == in.from_port && outputs[k].array)
            producer.output_slots[k] = std::max(producer.output_slots[k], *in.from_element + 1);
      }
    profiles_ = pipeline_.profiles ? &*pipeline_.profiles : nullptr;
    if (profiles_) {
      selector_profile_ = profiles_->default_profile;
      for (size_t k = 0; k < profiles_->nodes.size(); ++k)
        if (profiles_->nodes[k] < nodes_.size()) {
          nodes_[profiles_->nodes[k]].profile_slot = k;
          nodes_[profiles_->nodes[k]].profile = profiles_->default_profile;
        }
      if (profiles_->selector_node && profiles_->selector_element && *profiles_->selector_node < nodes_.size()) {
        NodeRuntime& selector = nodes_[*profiles_->selector_node];
        const auto& outputs = selector.contract.outputs;
        for (size_t k = 0; k < outputs.size(); ++k)
          if (outputs[k].name == profiles_->selector_port && outputs[k].array)
            selector.output_slots[k] = std::max(selector.output_slots[k], *profiles_->selector_element + 1);
      }
    }
    size_t slots = 0;
    for (NodeRuntime& n : nodes_) {
      n.output_offset = slots;
      for (size_t count : n.output_slots) slots += count;
    }
    timed_ = pipeline_.timed;
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      const Contract& contract = n.contract;
      n.is_source = contract.is_source();
      if (timed_ && n.is_source && !contract.timed) {
        record_failure(node_failure(i, "construct", std::nullopt,
                                    {"the pipeline is timed but this source is not (was the pipeline validated?)", ""}));
        return false;
      }
      n.input_connections.assign(contract.inputs.size(), {});
      n.call_inputs.assign(contract.inputs.size(), {});
      n.call_spans.assign(contract.inputs.size(), {});
      n.context = std::make_unique<StageProcessContext>(
          n.decl->id, contract, std::vector<const std::atomic<bool>*>{&stopping_, options_.stop}, &end_requested_);
      n.context->set_output_layout(n.output_slots, std::vector<std::optional<size_t>>(contract.outputs.size()));
      n.call_outputs.assign(n.context->output_slot_count(), Packet{});
      n.port_packets.assign(n.context->output_slot_count(), 0);
      std::vector<size_t> producers;
      for (const ResolvedInput& in : n.decl->inputs) {
        auto bad = [&](const std::string& why) {
          record_failure(node_failure(i, "construct", std::nullopt,
                                      {"input '" + in.port + "': " + why + " (was the pipeline validated?)", ""}));
          return false;
        };
        if (in.from_node >= i) return bad("its producer does not come before it in topological order");
        const NodeRuntime& producer = nodes_[in.from_node];
        const auto& outputs = producer.contract.outputs;
        const auto out = std::find_if(outputs.begin(), outputs.end(),
                                      [&](const PortSpec& p) { return p.name == in.from_port; });
        if (out == outputs.end())
          return bad("node '" + producer.decl->id + "' has no output port '" + in.from_port + "'");
        const size_t out_index = static_cast<size_t>(out - outputs.begin());
        if (out->array != in.from_element.has_value())
          return bad("output '" + in.from_port + "' of node '" + producer.decl->id + "' is " +
                     (out->array ? "an array, connected without an element" : "not an array, connected with an element"));
        const auto port = std::find_if(contract.inputs.begin(), contract.inputs.end(),
                                       [&](const PortSpec& p) { return p.name == in.port; });
        if (port == contract.inputs.end()) return bad("the stage has no such input port");
        const size_t k = static_cast<size_t>(port - contract.inputs.begin());
        if (!port->array && !n.input_connections[k].empty()) return bad("only an array input takes several connections");
        if (!timed_ && in.policy.has_tolerance()) return bad("policy '" + std::string(to_string(in.policy.kind)) + "' needs a timed pipeline");
        Connection c;
        c.input = k;
        c.element = n.input_connections[k].size();
        c.slot = static_cast<int>(producer.output_offset + producer.context->output_first_slot(out_index) +
                                  in.from_element.value_or(0));
        c.producer = in.from_node;
        c.policy = in.policy;
        c.capacity = in.queue_capacity > 0 ? in.queue_capacity : kDefaultInputQueueCapacity;
        if (c.policy.kind == InputPolicy::Kind::kInterpolate) {
          const PacketTypeInfo* type = registry_.packet_type(out->type);
          if (!type || !type->interpolate) return bad("packets of type '" + out->type + "' cannot be interpolated");
          interpolators_.emplace(out->type, type->interpolate);
        }
        if (c.policy.triggers()) n.has_trigger = true;
        n.input_connections[k].push_back(n.connections.size());
        n.connections.push_back(std::move(c));
        if (std::find(producers.begin(), producers.end(), in.from_node) == producers.end())
          producers.push_back(in.from_node);
      }
      // A node the profiles set waits for the selector's node in every step (see executor.hpp).
      if (n.profile_slot && profiles_->selector_node) {
        const size_t selector = *profiles_->selector_node;
        if (selector >= i || n.is_source) {
          record_failure(node_failure(i, "construct", std::nullopt,
                                      {"the profiles' selector must come before the nodes they set, which have inputs "
                                       "(was the pipeline validated?)", ""}));
          return false;
        }
        if (std::find(producers.begin(), producers.end(), selector) == producers.end()) producers.push_back(selector);
      }
      // Only optional inputs, none connected: the node never has anything to process. The steps
      // still pass through it (fed by the ticker), so that the graph's bookkeeping stays uniform.
      if (!n.is_source && !n.has_trigger)
        spdlog::warn("[{}] none of its triggering (exact) inputs is connected: {} will never be called",
                     n.decl->id, n.entry->info.name);
      n.producer_count = static_cast<int>(producers.size());
      for (size_t p : producers) nodes_[p].consumers.push_back(i);
      if (n.is_source) ++sources_remaining_;
    }
    for (NodeRuntime& n : nodes_) n.call_matched.assign(n.connections.size(), 0);
    if (profiles_ && profiles_->selector_node) {
      const NodeRuntime& selector = nodes_[*profiles_->selector_node];
      const auto& outputs = selector.contract.outputs;
      const auto out = std::find_if(outputs.begin(), outputs.end(),
                                    [&](const PortSpec& p) { return p.name == profiles_->selector_port; });
      if (out == outputs.end()) {
        record_failure(node_failure(*profiles_->selector_node, "construct", std::nullopt,
                                    {"the profiles' selector reads no output '" + profiles_->selector_port +
                                         "' (was the pipeline validated?)", ""}));
        return false;
      }
      selector_slot_ = selector.output_offset +
                       selector.context->output_first_slot(static_cast<size_t>(out - outputs.begin())) +
                       profiles_->selector_element.value_or(0);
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
      n.open_context =
          std::make_unique<StageOpenContext>(n.decl->id, options_.output_dir, n.contract, &frames_, &registry_,
                                             std::vector<const std::atomic<bool>*>{&stopping_, options_.stop});
      const auto t0 = Clock::now();
      try {
        n.stage->open(*n.open_context);
        n.opened = true;
        n.context->set_output_layout(n.output_slots, n.open_context->output_sizes());
      } catch (...) {
        trace_event(i, t0, Clock::now(), std::nullopt, "open");
        record_failure(node_failure(i, "open", std::nullopt, describe_current_exception()));
        return false;
      }
      trace_event(i, t0, Clock::now(), std::nullopt, "open");
    }
    if (!check_array_elements()) return false;
    if (timed_)
      for (size_t i = 0; i < nodes_.size(); ++i)
        if (nodes_[i].is_source && !announce(i, std::nullopt)) return false;
    return true;
  }

  // Elements of array outputs exist once their producer is open (a rig's cameras come from its
  // file): every `node.port.k` must name one.
  bool check_array_elements() {
    for (size_t i = 0; i < nodes_.size(); ++i) {
      const NodeRuntime& n = nodes_[i];
      for (const ResolvedInput& in : n.decl->inputs) {
        if (!in.from_element) continue;
        const NodeRuntime& producer = nodes_[in.from_node];
        const auto& outputs = producer.contract.outputs;
        for (size_t k = 0; k < outputs.size(); ++k) {
          if (outputs[k].name != in.from_port) continue;
          const size_t size = producer.context->output_array_size(k);
          if (*in.from_element < size) continue;
          record_failure(node_failure(
              i, "open", std::nullopt,
              {"input '" + in.port + "' reads " + producer.decl->id + "." + in.from_port + "." +
                   std::to_string(*in.from_element) + ", but '" + producer.decl->id + "' has " + std::to_string(size) +
                   " element" + (size == 1 ? "" : "s") + " on '" + in.from_port + "' (" +
                   (size ? "0.." + std::to_string(size - 1) : std::string("none")) + ") in this run",
               ""}));
          return false;
        }
      }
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
            if (profiles_ && profiles_->selector_node == i) select_profiles(*f);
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

  // The ticker: called by the input node, one step at a time.
  FrameState* next_frame(tbb::flow_control& fc) {
    const bool stop_requested = options_.stop && options_.stop->load(std::memory_order_relaxed);
    if (stop_requested) request_interrupt();
    if (stop_requested || stopping_.load(std::memory_order_acquire)) {
      fc.stop();
      return nullptr;
    }
    // A stage's end_run(): as if every source had ended (the frames in flight finish).
    const bool end_requested = end_requested_.load(std::memory_order_acquire);
    if (!timed_) {
      if (end_requested || sources_remaining_.load(std::memory_order_acquire) == 0 ||
          (options_.max_frames && next_index_ >= *options_.max_frames)) {
        fc.stop();
        return nullptr;
      }
      return pool_->acquire(next_index_++);
    }
    return next_timed_step(fc, end_requested);
  }

  // The replay clock: the next step is the earliest timestamp a source announced; the sources due
  // then are called here. When every source has ended (or after max_frames steps) one last step
  // carries the sources' end, so that what waits for later packets resolves.
  FrameState* next_timed_step(tbb::flow_control& fc, bool end_requested) {
    if (flushed_) {
      fc.stop();
      return nullptr;
    }
    const std::optional<Key> now = earliest_announced();
    FrameState* f = pool_->acquire(next_index_++);
    if (!now || end_requested || (options_.max_frames && f->index >= *options_.max_frames)) return flush_step(f);
    if (options_.live) return live_step(f, *now);
    if (options_.realtime) std::this_thread::sleep_until(wall_time_of(*now));
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      if (!n.is_source) continue;
      if (!n.source_done && n.next_timestamp == now) call_source(i, *f);
      f->watermarks[i] = n.source_done || !n.next_timestamp ? kForever : *n.next_timestamp - 1;
    }
    return f;
  }

  // The earliest timestamp a running source announced; nullopt once every source has ended.
  std::optional<Key> earliest_announced() const {
    std::optional<Key> first;
    for (const NodeRuntime& n : nodes_)
      if (n.is_source && !n.source_done && n.next_timestamp && (!first || *n.next_timestamp < *first))
        first = *n.next_timestamp;
    return first;
  }

  // --realtime and --live: when a timestamp is due on the wall clock (the first one asked for: now).
  Clock::time_point wall_time_of(Key key) {
    if (!replay_origin_) replay_origin_ = std::pair{Clock::now(), key};
    return replay_origin_->first + std::chrono::nanoseconds(key - replay_origin_->second);
  }

  // The last step: it carries the sources' end, so that what waits for later packets resolves.
  FrameState* flush_step(FrameState* f) {
    flushed_ = true;
    for (size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].is_source) f->watermarks[i] = kForever;
    return f;
  }

  // Live: the sources keep their own pace on the wall clock and never wait for the graph. The
  // ticker runs when the graph has room for a step (the limiter); every call that came due since
  // the last step is made now, and the step carries the newest `live_buffer` calls of each
  // source: older ones are dropped and counted, as a camera driver overwrites frames nobody read.
  FrameState* live_step(FrameState* f, Key first) {
    const Clock::time_point due = wall_time_of(first);
    const Clock::time_point wall = Clock::now();
    Key now = first;
    if (wall > due) now += std::chrono::duration_cast<std::chrono::nanoseconds>(wall - due).count();
    else std::this_thread::sleep_until(due);
    for (size_t i = 0; i < nodes_.size(); ++i) {
      NodeRuntime& n = nodes_[i];
      if (!n.is_source) continue;
      while (!n.source_done && n.next_timestamp && *n.next_timestamp <= now &&
             !stopping_.load(std::memory_order_acquire))
        call_source(i, *f);
      for (auto& call : n.live_pending)
        for (auto& [slot, packet] : call) {
          f->slots[slot].push_back(std::move(packet));
          f->produced.store(true, std::memory_order_relaxed);
        }
      n.live_pending.clear();
      f->watermarks[i] = n.source_done || !n.next_timestamp ? kForever : *n.next_timestamp - 1;
    }
    return f;
  }

  // Timed sources announce their next timestamp after open() and after every call.
  bool announce(size_t i, std::optional<std::uint64_t> step) {
    NodeRuntime& n = nodes_[i];
    std::optional<Key> next;
    try {
      next = n.stage->next_timestamp_ns();
    } catch (...) {
      record_failure(node_failure(i, "process", step, describe_current_exception()));
      return false;
    }
    if (next && n.next_timestamp && *next <= *n.next_timestamp) {
      record_failure(node_failure(i, "process", step,
                                  {"timestamps must strictly increase: after " + std::to_string(*n.next_timestamp) +
                                       " ns the source announced " + std::to_string(*next) + " ns",
                                   ""}));
      return false;
    }
    n.next_timestamp = next;
    if (!next && !n.source_done) {
      n.source_done = true;
      sources_remaining_.fetch_sub(1, std::memory_order_acq_rel);
    }
    return true;
  }

  // One call of a source: in its graph node (lockstep) or in the ticker (timed).
  void call_source(size_t i, FrameState& f) {
    NodeRuntime& n = nodes_[i];
    StageProcessContext& ctx = *n.context;
    const std::uint64_t frame = timed_ ? n.packets_emitted : f.index;
    const Key announced = timed_ ? *n.next_timestamp : 0;
    for (Packet& p : n.call_outputs) p = Packet{};
    ctx.begin_frame(frame, announced, n.call_spans.data(), n.call_outputs.data());
    if (!invoke(i, f, ctx)) return;
    if (timed_ && !ctx.ended_stream() && ctx.timestamp_ns() != announced) {
      ctx.abandon_frame();
      f.dropped.store(true, std::memory_order_relaxed);
      record_failure(node_failure(i, "process", f.index,
                                  {"the source announced its next packet at " + std::to_string(announced) +
                                       " ns (next_timestamp_ns) but stamped it " + std::to_string(ctx.timestamp_ns()) +
                                       " ns",
                                   ""}));
      return;
    }
    if (timed_ && !ctx.ended_stream()) {
      // A timed source's streams each count their own packets: with a 200 Hz IMU beside 20 Hz
      // images, image k is frame k of the image stream, not the k-th call of the source.
      ctx.finish_frame();
      // Live: held until the step is complete. Frame indices count dropped calls too, so a gap shows.
      std::vector<std::pair<size_t, Packet>>* held = options_.live ? &n.live_pending.emplace_back() : nullptr;
      for (size_t k = 0; k < n.call_outputs.size(); ++k) {
        Packet& p = n.call_outputs[k];
        if (p.empty()) continue;
        Packet stamped = p.with_frame(n.port_packets[k]++, p.timestamp_ns());
        p = Packet{};
        if (held) {
          held->emplace_back(n.output_offset + k, std::move(stamped));
        } else {
          f.slots[n.output_offset + k].push_back(std::move(stamped));
          f.produced.store(true, std::memory_order_relaxed);
        }
      }
      if (held && n.live_pending.size() > live_buffer_) {
        n.live_pending.pop_front();
        ++n.live_dropped;
      }
      ++n.packets_emitted;
      announce(i, f.index);
      return;
    }
    const bool emitted = deliver(n, f);
    if (ctx.ended_stream()) {
      if (!n.source_done) {
        n.source_done = true;
        sources_remaining_.fetch_sub(1, std::memory_order_acq_rel);
      }
      return;
    }
    if (emitted) {
      f.produced.store(true, std::memory_order_relaxed);
      ++n.packets_emitted;
    }
    if (timed_) announce(i, f.index);
  }

  // process() with timing and tracing; false when it threw (the failure is recorded).
  bool invoke(size_t i, FrameState& f, StageProcessContext& ctx) {
    NodeRuntime& n = nodes_[i];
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
    // The call in which a source ends its stream produced nothing: not a call in the table.
    if (!ctx.ended_stream())
      n.timing.record(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    trace_event(i, t0, t1, f.index, nullptr);
    if (threw) {
      ctx.abandon_frame();
      f.dropped.store(true, std::memory_order_relaxed);
      record_failure(node_failure(i, "process", f.index, std::move(error)));
      return false;
    }
    return true;
  }

  // Stamps what the call emitted and appends it to the step's slots. Whether anything was emitted.
  bool deliver(NodeRuntime& n, FrameState& f) {
    const bool any = n.context->finish_frame();
    if (!any) return false;
    for (size_t k = 0; k < n.call_outputs.size(); ++k)
      if (!n.call_outputs[k].empty()) f.slots[n.output_offset + k].push_back(std::move(n.call_outputs[k]));
    return true;
  }

  Key key_of(const Packet& p) const {
    return timed_ ? p.timestamp_ns() : static_cast<Key>(p.frame_index());
  }

  void run_node(size_t i, FrameState& f) {
    NodeRuntime& n = nodes_[i];
    Key watermark = kForever;
    try {
      if (f.index != n.next_step) {
        // The sequencer makes this impossible; checked because a stateful stage would silently
        // compute garbage if it ever happened.
        record_failure(node_failure(i, "process", f.index,
                                    {"internal error: step " + std::to_string(f.index) +
                                         " arrived while step " + std::to_string(n.next_step) +
                                         " was expected",
                                     ""}));
      }
      n.next_step = f.index + 1;
      if (options_.stop && options_.stop->load(std::memory_order_relaxed)) request_interrupt();
      if (stopping_.load(std::memory_order_acquire)) {  // draining: no more process() calls
        f.dropped.store(true, std::memory_order_relaxed);
        f.watermarks[i] = kForever;
        return;
      }
      if (n.is_source) {
        if (timed_) return;  // called by the ticker, which set the watermark
        if (!n.source_done) call_source(i, f);
        f.watermarks[i] = n.source_done ? kForever : static_cast<Key>(f.index);
        return;
      }
      receive(n, f);
      while (!stopping_.load(std::memory_order_acquire) && call_if_due(i, f)) {
      }
      trim(n);
      // Every later call is stamped after the oldest packet still waiting on an exact input, and
      // after what the exact inputs' producers may still send.
      for (const Connection& c : n.connections) {
        if (!c.policy.triggers()) continue;
        watermark = std::min(watermark, c.queue.empty() ? c.watermark : std::min(c.watermark, key_of(c.queue.front()) - 1));
      }
    } catch (...) {
      // Only the executor's own bookkeeping can get here (e.g. out of memory while tracing).
      record_failure(node_failure(i, "process", f.index, describe_current_exception()));
    }
    f.watermarks[i] = watermark;
  }

  // --- runtime profiles ----------------------------------------------------------------------

  // The selector's node is done with the step: its readings, in key order, through the hysteresis.
  void select_profiles(const FrameState& f) {
    if (stopping_.load(std::memory_order_acquire)) return;
    try {
      select_profiles_of(f.slots[selector_slot_]);
    } catch (...) {
      record_failure(node_failure(*profiles_->selector_node, "process", f.index, describe_current_exception()));
    }
  }

  void select_profiles_of(const std::vector<Packet>& readings) {
    for (const Packet& p : readings) {
      ++selector_readings_;
      const auto reading = p.as<Scalar>();
      const double value = reading->value;
      size_t chosen = selector_profile_;
      if (value > profiles_->threshold) chosen = profiles_->above;
      else if (value < profiles_->threshold - profiles_->hysteresis) chosen = profiles_->below;
      if (chosen == selector_profile_) continue;
      ProfileSwitch change{p.frame_index(), p.timestamp_ns(), profiles_->names[selector_profile_],
                           profiles_->names[chosen], value};
      if (timed_)
        spdlog::info("profile '{}' -> '{}': reading {} {} at {} ns (frame {}); from the next call on", change.from,
                     change.to, value, reading->unit, change.timestamp_ns, change.frame);
      else
        spdlog::info("profile '{}' -> '{}': reading {} {} at frame {}; from frame {} on", change.from, change.to,
                     value, reading->unit, change.frame, change.frame + 1);
      selector_profile_ = chosen;
      std::lock_guard lock(decisions_mutex_);
      decisions_.push_back({key_of(p), chosen, std::move(change)});
    }
  }

  // Before a call at `key` of a node the profiles set: the profile the readings before `key`
  // chose, handed to the stage when it is not the one it has. False when reconfigure() threw.
  bool apply_profile(size_t i, FrameState& f, Key key, std::uint64_t frame) {
    NodeRuntime& n = nodes_[i];
    size_t target = n.profile;
    {
      std::lock_guard lock(decisions_mutex_);
      while (n.next_decision < decisions_.size() && decisions_[n.next_decision].key < key)
        target = decisions_[n.next_decision++].profile;
    }
    if (target == n.profile) return true;
    const auto t0 = Clock::now();
    try {
      if (!n.entry->info.reconfigure) throw Error("the stage has no reconfigure() (was the pipeline validated?)");
      n.entry->info.reconfigure(*n.stage, *n.open_context, profiles_->values[target][*n.profile_slot]);
    } catch (...) {
      trace_event(i, t0, Clock::now(), frame, "reconfigure");
      f.dropped.store(true, std::memory_order_relaxed);
      record_failure(node_failure(i, "reconfigure", frame, describe_current_exception()));
      return false;
    }
    trace_event(i, t0, Clock::now(), frame, "reconfigure");
    spdlog::debug("[{}] profile '{}' from frame {}", n.decl->id, profiles_->names[target], frame);
    n.profile = target;
    return true;
  }

  // This step's packets into the node's queues.
  void receive(NodeRuntime& n, const FrameState& f) {
    if (n.profile_slot && profiles_->selector_node) n.selector_watermark = f.watermarks[*profiles_->selector_node];
    for (Connection& c : n.connections) {
      c.watermark = f.watermarks[c.producer];
      for (const Packet& p : f.slots[static_cast<size_t>(c.slot)]) {
        const Key key = key_of(p);
        if (key <= c.last_arrival)  // producers emit in key order; checked, never assumed
          throw Error("internal error: input '" + n.contract.inputs[c.input].name +
                      "' received key " + std::to_string(key) + " after " + std::to_string(c.last_arrival));
        c.last_arrival = key;
        if (c.policy.kind == InputPolicy::Kind::kOnce && (c.holds_once || !c.queue.empty())) continue;
        c.queue.push_back(p);
        if (c.queue.size() > c.capacity) {
          c.queue.pop_front();
          ++c.dropped;
        }
      }
    }
  }

  // Drops what no later call can use: every later call is at or after the earliest key still
  // queued on an exact input, or after what the exact inputs' producers may still send. Once no
  // call can come (the triggers' producers have ended), the following inputs are simply emptied:
  // those packets are unused, not dropped. Keeps queues short whatever the rates.
  void trim(NodeRuntime& n) {
    Key next_call = kForever;
    for (const Connection& c : n.connections)
      if (c.policy.triggers())
        next_call = std::min(next_call, c.queue.empty() ? saturating_add(c.watermark, 1) : key_of(c.queue.front()));
    for (Connection& c : n.connections) {
      if (c.policy.triggers()) continue;
      if (next_call == kForever) {
        c.queue.clear();
        continue;
      }
      switch (c.policy.kind) {
        case InputPolicy::Kind::kNearest:
          while (!c.queue.empty() && key_of(c.queue.front()) < next_call - c.policy.tolerance_ns) c.queue.pop_front();
          break;
        case InputPolicy::Kind::kLatest:
          while (!c.queue.empty() && key_of(c.queue.front()) < next_call) c.held = c.queue.pop_front();
          break;
        case InputPolicy::Kind::kInterpolate:
          while (c.queue.size() >= 2 && key_of(c.queue[1]) <= next_call) c.queue.pop_front();
          break;
        default:  // between: all of it goes to the next call; once: holds its first; exact: triggers
          break;
      }
    }
  }

  // Whether the connection can be matched at `key` now: nothing it may still receive could change
  // the match.
  bool resolvable(const Connection& c, Key key) const {
    switch (c.policy.kind) {
      case InputPolicy::Kind::kExact:
        return (!c.queue.empty() && key_of(c.queue.front()) >= key) || c.watermark >= key;
      case InputPolicy::Kind::kLatest:
      case InputPolicy::Kind::kBetween:
        return c.watermark >= key;
      case InputPolicy::Kind::kOnce:
        return c.holds_once || !c.queue.empty() || c.watermark == kForever;
      case InputPolicy::Kind::kNearest:
        return c.watermark >= saturating_add(key, c.policy.tolerance_ns) ||
               (!c.queue.empty() && key_of(c.queue.back()) >= saturating_add(key, c.policy.tolerance_ns));
      case InputPolicy::Kind::kInterpolate:
        return (!c.queue.empty() && key_of(c.queue.back()) >= key) ||
               c.watermark >= saturating_add(key, c.policy.tolerance_ns);
    }
    return false;
  }

  // The connection's packet(s) for a call at `key`, appended to `out`; false when none matched.
  bool resolve(Connection& c, Key key, const Packet& trigger, std::vector<Packet>& out) {
    switch (c.policy.kind) {
      case InputPolicy::Kind::kExact:
        if (!c.queue.empty() && key_of(c.queue.front()) == key) {
          out.push_back(c.queue.pop_front());
          return true;
        }
        return false;
      case InputPolicy::Kind::kLatest:
        while (!c.queue.empty() && key_of(c.queue.front()) <= key) c.held = c.queue.pop_front();
        if (c.held.empty()) return false;
        out.push_back(c.held);
        return true;
      case InputPolicy::Kind::kBetween: {
        const size_t before = out.size();
        while (!c.queue.empty() && key_of(c.queue.front()) <= key) out.push_back(c.queue.pop_front());
        return out.size() > before;
      }
      case InputPolicy::Kind::kOnce:
        if (!c.holds_once && !c.queue.empty()) {
          c.held = c.queue.pop_front();
          c.holds_once = true;
        }
        if (!c.holds_once) return false;
        out.push_back(c.held);
        return true;
      case InputPolicy::Kind::kNearest: {
        const Key tolerance = c.policy.tolerance_ns;
        // Nothing older than key - tolerance can match this call or a later one.
        while (!c.queue.empty() && key_of(c.queue.front()) < key - tolerance) c.queue.pop_front();
        const Packet* best = nullptr;
        Key best_distance = kForever;
        for (size_t k = 0; k < c.queue.size() && key_of(c.queue[k]) <= saturating_add(key, tolerance); ++k) {
          const Key distance = key_of(c.queue[k]) > key ? key_of(c.queue[k]) - key : key - key_of(c.queue[k]);
          if (distance < best_distance) {  // strict: ties go to the earlier packet
            best = &c.queue[k];
            best_distance = distance;
          }
        }
        if (!best) return false;
        out.push_back(*best);
        return true;
      }
      case InputPolicy::Kind::kInterpolate: {
        // Keep the newest packet at or before the key as the queue's front: it brackets this call
        // and may bracket the next.
        while (c.queue.size() >= 2 && key_of(c.queue[1]) <= key) c.queue.pop_front();
        if (c.queue.empty()) return false;
        const Packet& first = c.queue.front();
        if (key_of(first) == key) {
          out.push_back(first);
          return true;
        }
        if (key_of(first) > key || c.queue.size() < 2) return false;
        const Packet& after = c.queue[1];
        const Key tolerance = c.policy.tolerance_ns;
        if (key - key_of(first) > tolerance || key_of(after) - key > tolerance) return false;
        const double weight = static_cast<double>(key - key_of(first)) /
                              static_cast<double>(key_of(after) - key_of(first));
        Packet blended = interpolators_.at(first.type())(first, after, weight);
        out.push_back(blended.with_frame(trigger.frame_index(), key));
        return true;
      }
    }
    return false;
  }

  // Makes the earliest due call if every input can be resolved for it. Whether it used up a key
  // (a call was made or skipped), i.e. whether to look for the next.
  bool call_if_due(size_t i, FrameState& f) {
    NodeRuntime& n = nodes_[i];
    Key key = kForever;
    for (const Connection& c : n.connections)
      if (c.policy.triggers() && !c.queue.empty()) key = std::min(key, key_of(c.queue.front()));
    if (key == kForever) return false;
    for (const Connection& c : n.connections)
      if (!resolvable(c, key)) return false;

    const Contract& contract = n.contract;
    // The call takes its frame index and timestamp from the first exact input (in contract order)
    // with a packet at the key.
    const Packet* trigger = nullptr;
    for (size_t k = 0; k < contract.inputs.size() && !trigger; ++k)
      for (size_t ci : n.input_connections[k]) {
        const Connection& c = n.connections[ci];
        if (c.policy.triggers() && !c.queue.empty() && key_of(c.queue.front()) == key) {
          trigger = &c.queue.front();
          break;
        }
      }
    const Packet trigger_packet = *trigger;  // the queue moves on below
    if (n.profile_slot) {
      // Every reading before the key must be in: the selector's node has passed key - 1.
      if (profiles_->selector_node && n.selector_watermark < key - 1) return false;
      if (!apply_profile(i, f, key, trigger_packet.frame_index())) return false;
    }
    bool complete = true;
    bool exact_missing = false;  // a required exact input had nothing at the key
    for (size_t k = 0; k < contract.inputs.size(); ++k) {
      std::vector<Packet>& packets = n.call_inputs[k];
      packets.clear();
      bool any = false;
      for (size_t ci : n.input_connections[k]) {
        Connection& c = n.connections[ci];
        const size_t before = packets.size();
        const bool matched = resolve(c, key, trigger_packet, packets);
        n.call_matched[ci] = matched;
        if (contract.inputs[k].array && packets.size() == before) packets.emplace_back();  // keeps positions
        any = any || matched;
      }
      if (contract.inputs[k].required && !any) {
        complete = false;
        if (!n.input_connections[k].empty() && n.connections[n.input_connections[k].front()].policy.triggers())
          exact_missing = true;
      }
      n.call_spans[k] = packets;
    }
    // The call's packets go as soon as it is done: memory is bounded by the steps in flight.
    struct ReleaseCallInputs {
      NodeRuntime& n;
      ~ReleaseCallInputs() {
        for (auto& packets : n.call_inputs) packets.clear();
        for (auto& span : n.call_spans) span = {};
      }
    } release{n};
    // Followers are counted for calls that happened or that they prevented; when an exact partner
    // was missing the call could not happen whatever they found.
    if (!exact_missing)
      for (size_t ci = 0; ci < n.connections.size(); ++ci)
        if (Connection& c = n.connections[ci]; !c.policy.triggers()) ++(n.call_matched[ci] ? c.matched : c.unmatched);
    if (!complete) {
      // A required input unmatched: no call for this key. In a timed pipeline that is news: the
      // exact packets that came for nothing because a partner was missing are counted (a follower
      // that found nothing is counted at that input).
      if (timed_ && exact_missing)
        for (size_t k = 0; k < contract.inputs.size(); ++k)
          for (size_t ci : n.input_connections[k]) {
            Connection& c = n.connections[ci];
            if (c.policy.triggers() && !n.call_inputs[k].empty() && !n.call_inputs[k].front().empty()) ++c.unmatched;
          }
      return true;
    }
    StageProcessContext& ctx = *n.context;
    for (Packet& p : n.call_outputs) p = Packet{};
    ctx.begin_frame(trigger_packet.frame_index(), trigger_packet.timestamp_ns(), n.call_spans.data(),
                    n.call_outputs.data());
    if (!invoke(i, f, ctx)) return false;
    deliver(n, f);
    return true;
  }

  void node_finished(FrameState& f) {
    if (f.nodes_remaining.fetch_sub(1, std::memory_order_acq_rel) != 1) return;
    // Every node is done with the step: release its packets before the next step may enter.
    for (auto& slot : f.slots) slot.clear();
    // Counted: steps that some source produced and that every node handled to the end.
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
                                                                  n.contract.metrics, m);
        if (!undeclared.empty()) record_failure(node_failure(i, "metrics", std::nullopt, {undeclared, ""}));
        add_stream_counts(n, m);
        if (!m.values.empty()) metrics_[n.decl->id] = std::move(m.values);
      } catch (...) {
        record_failure(node_failure(i, "metrics", std::nullopt, describe_current_exception()));
      }
    }
  }

  // The executor's own counts, per input (an array's connections summed): matched / unmatched for
  // every non-exact input, unmatched for exact inputs of timed pipelines when some were, dropped
  // when a queue overflowed. Each non-zero problem also becomes a line of the run's warnings.
  void add_stream_counts(const NodeRuntime& n, Metrics& m) {
    const Contract& contract = n.contract;
    if (options_.live && n.is_source) {
      m.values["live_dropped_count"] = static_cast<double>(n.live_dropped);
      if (n.live_dropped > 0)
        stream_warnings_.push_back("node '" + n.decl->id + "': " + std::to_string(n.live_dropped) + " of " +
                                   std::to_string(n.packets_emitted) +
                                   " calls dropped: the pipeline did not keep up with the live source (a step "
                                   "carries its newest " + std::to_string(live_buffer_) +
                                   (live_buffer_ == 1 ? " call" : " calls") + "; raise it with --live-buffer)");
    }
    for (size_t k = 0; k < contract.inputs.size(); ++k) {
      if (n.input_connections[k].empty()) continue;
      std::uint64_t matched = 0, unmatched = 0, dropped = 0;
      InputPolicy policy;
      for (size_t ci : n.input_connections[k]) {
        const Connection& c = n.connections[ci];
        matched += c.matched;
        unmatched += c.unmatched;
        dropped += c.dropped;
        policy = c.policy;
      }
      const std::string& port = contract.inputs[k].name;
      if (!policy.triggers()) {
        m.values[port + "_matched_count"] = static_cast<double>(matched);
        m.values[port + "_unmatched_count"] = static_cast<double>(unmatched);
      } else if (unmatched > 0) {
        m.values[port + "_unmatched_count"] = static_cast<double>(unmatched);
      }
      if (dropped > 0) m.values[port + "_dropped_count"] = static_cast<double>(dropped);
      std::ostringstream what;
      what << "node '" << n.decl->id << "': input '" << port << "' (" << policy_text(policy) << ")";
      if (unmatched > 0)
        stream_warnings_.push_back(what.str() + ": " + std::to_string(unmatched) +
                                   (policy.triggers() ? " packets found no partner on the other exact inputs"
                                                      : " calls found no packet to match") +
                                   " (" + std::to_string(matched) + " matched)");
      if (dropped > 0)
        stream_warnings_.push_back(what.str() + ": " + std::to_string(dropped) +
                                   " packets dropped: its queue (" + std::to_string(n.connections[n.input_connections[k].front()].capacity) +
                                   " packets) overflowed; raise it with `queue:`");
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
    // A selector that never spoke is not a run that stayed on land: say so.
    if (profiles_ && profiles_->selector_node && selector_readings_ == 0 && r.frames > 0) {
      std::string port = profiles_->selector_port;
      if (profiles_->selector_element) port += "." + std::to_string(*profiles_->selector_element);
      stream_warnings_.push_back("profiles: the selector '" + nodes_[*profiles_->selector_node].decl->id + "." + port +
                                 "' gave no reading this run: profile '" + profiles_->names[profiles_->default_profile] +
                                 "' stayed in effect by default, not by a reading");
    }
    r.stream_warnings = std::move(stream_warnings_);
    if (profiles_) {
      r.initial_profile = profiles_->names[profiles_->default_profile];
      std::lock_guard lock(decisions_mutex_);
      for (Decision& d : decisions_) r.profile_switches.push_back(std::move(d.change));
    }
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
  FrameTree frames_;  // the stages' OpenContext::frames()
  const Registry& registry_;
  const RunOptions& options_;
  Clock::time_point origin_;
  int threads_ = 1;
  size_t frames_in_flight_ = 2;
  std::vector<NodeRuntime> nodes_;
  std::unique_ptr<FramePool> pool_;
  std::unique_ptr<TraceWriter> trace_;
  flow::receiver<int>* limiter_decrement_ = nullptr;

  bool timed_ = false;
  std::map<std::string, std::function<Packet(const Packet&, const Packet&, double)>> interpolators_;
  std::vector<std::string> stream_warnings_;
  std::uint64_t selector_readings_ = 0;  // readings the profiles' selector took (its node's thread)

  std::uint64_t next_index_ = 0;  // ticker only
  bool flushed_ = false;          // ticker only: the sources' end went out
  std::optional<std::pair<Clock::time_point, Key>> replay_origin_;  // ticker only, --realtime / --live
  size_t live_buffer_ = 1;
  std::atomic<int> sources_remaining_{0};
  std::atomic<std::uint64_t> frames_done_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> end_requested_{false};  // a stage called end_run()

  const ResolvedProfiles* profiles_ = nullptr;
  size_t selector_slot_ = 0;      // the selector's output slot
  size_t selector_profile_ = 0;   // the selector's node only: the profile its readings chose last
  struct Decision {
    Key key;          // of the reading: applies to calls after it
    size_t profile;
    ProfileSwitch change;
  };
  std::mutex decisions_mutex_;
  std::vector<Decision> decisions_;  // in key order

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
      {"profile_switch_count", result.profile_switches.size()},
      {"frames_per_second",
       result.wall_ms > 0 ? static_cast<double>(result.frames) * 1000.0 / result.wall_ms : 0.0},
      {"stages", std::move(stages)}};
  if (!result.initial_profile.empty()) {
    nlohmann::json switches = nlohmann::json::array();
    for (const ProfileSwitch& s : result.profile_switches)
      switches.push_back({{"frame", s.frame}, {"timestamp_ns", s.timestamp_ns}, {"from", s.from}, {"to", s.to},
                          {"reading", s.reading}});
    timing["initial_profile"] = result.initial_profile;
    timing["profile_switches"] = std::move(switches);
  }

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
