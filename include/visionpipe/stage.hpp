// visionpipe SDK: stages, their contracts and their lifecycle.
//
// A stage is one node's algorithm. It knows nothing of the graph: it reads packets from named input
// ports and puts packets on named output ports, one frame at a time.
//
// Contract. A stage declares typed input and output ports and a parameter schema before anything
// runs. The core checks every connection and every parameter of a pipeline against the contracts
// (`visionpipe validate`) before any stage is constructed.
//
// Lifecycle, all calls made by the executor:
//   1. construction  Stage(const Params&), with validated parameters. Must not open files or
//                    devices; may throw visionpipe::Error for problems only visible now.
//   2. open(ctx)     once, before the first call, in topological order of the graph: open files,
//                    devices, load models. If open throws, nothing runs; close() is called on every
//                    stage whose open() succeeded, in reverse order.
//   3. process(ctx)  once per call, in increasing timestamp order, never two calls of the same stage
//                    at once (a stage may keep state between calls without locks). Different stages
//                    run concurrently on the executor's threads, so a stage must not share mutable
//                    state with another stage. A source (a stage without inputs) calls
//                    ctx.end_of_stream() when it has no more packets.
//                    When a stage is called: its `exact` inputs trigger calls (see InputPolicy): one
//                    call per timestamp at which some exact input has a packet, once every required
//                    input is matched; the other inputs are matched to that timestamp by their
//                    policy. A required input left unmatched means no call for that timestamp (the
//                    executor counts it); optional inputs may be absent.
//                    Throwing visionpipe::Error stops the run: no further calls are made.
//   3a. reconfigure(ctx, params)  stages with reconfigurable parameters only (ParamBuilder::
//                    reconfigurable): when the pipeline's runtime profile changes, between two
//                    process() calls and on the stage's own thread as process() (never during one),
//                    before the first call the new profile applies to. `params` is the stage's
//                    complete decoded Params struct: every value validated, the new profile's
//                    settings over the node's own. A stage defines it as a plain member (not a
//                    virtual), `void reconfigure(const visionpipe::OpenContext&, const Params&)`,
//                    and registration (plugin.hpp) finds it; a stage declaring a reconfigurable
//                    parameter without it is refused at load. It reloads what the new values name
//                    (a calibration file); throwing visionpipe::Error stops the run like process().
//   4. close()       once, after the last call or after a failure, in reverse topological order:
//                    flush and finish outputs. Files must be complete when close returns (write
//                    to a temporary name and rename; see io.hpp).
//   5. metrics()     after close(): final measurements for the run's metrics.json.
//   6. destruction   after close(), while the plugin library is still loaded.
//
// Time. Every packet carries its own timestamp (ns) and frame index. Sources stamp theirs from
// their data (ctx.set_timestamp_ns); everything else stamps its outputs with the timestamp and
// frame index of the call (those of its triggering input). Two execution modes, chosen by the
// sources' contracts:
//   lockstep  no source is timed: every source is called once per frame, frame indices 0, 1, 2 ...
//             match packets (today's one-packet-per-port-per-frame model).
//   timed     every source is timed (Contract::timed_source): each source says when its next
//             packet is stamped (Stage::next_timestamp_ns) and the executor's replay clock calls
//             the sources in timestamp order, each at its own rate; timestamps match packets.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "visionpipe/frames.hpp"
#include "visionpipe/packet.hpp"
#include "visionpipe/params.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe {

// How an input is matched to the timestamp of a call (in the spirit of ROS 2 message_filters and
// MediaPipe's input stream handlers). Declared per input in the contract as the default; a pipeline
// may override it per node (`inputs: {imu: {from: src.imu, policy: between}}`).
//   exact        the packet with the call's timestamp (lockstep: the same frame). Exact inputs are
//                the ones that trigger calls; every other policy only follows.
//   nearest      the packet nearest in time, within tolerance_ns (ties: the earlier one). The call
//                waits until the input has moved past timestamp + tolerance.
//   interpolate  the packets just before and just after, each within tolerance_ns, blended by the
//                packet type's Interpolation (a type without one is refused at validate time); a
//                packet exactly at the timestamp is used as it is.
//   between      every packet after the previous call's timestamp up to this one's, oldest first,
//                as a batch (ctx.packets(port)): the IMU samples between two images.
//   latest       the most recent packet at or before the call's timestamp (e.g. a pressure reading).
//   once         the first packet the input ever receives, held for the whole run (calibration,
//                a stereo geometry); later packets are not used.
// In lockstep mode timestamps are frame indices: nearest and interpolate need a timed pipeline.
struct InputPolicy {
  enum class Kind { kExact, kNearest, kInterpolate, kBetween, kLatest, kOnce };
  Kind kind = Kind::kExact;
  std::int64_t tolerance_ns = 0;  // nearest, interpolate

  static constexpr InputPolicy exact() { return {Kind::kExact, 0}; }
  static constexpr InputPolicy nearest(std::int64_t tolerance_ns) { return {Kind::kNearest, tolerance_ns}; }
  static constexpr InputPolicy interpolate(std::int64_t tolerance_ns) {
    return {Kind::kInterpolate, tolerance_ns};
  }
  static constexpr InputPolicy between() { return {Kind::kBetween, 0}; }
  static constexpr InputPolicy latest() { return {Kind::kLatest, 0}; }
  static constexpr InputPolicy once() { return {Kind::kOnce, 0}; }
  bool triggers() const { return kind == Kind::kExact; }
  bool has_tolerance() const { return kind == Kind::kNearest || kind == Kind::kInterpolate; }
  friend bool operator==(const InputPolicy&, const InputPolicy&) = default;
};

inline const char* to_string(InputPolicy::Kind kind) {
  switch (kind) {
    case InputPolicy::Kind::kExact: return "exact";
    case InputPolicy::Kind::kNearest: return "nearest";
    case InputPolicy::Kind::kInterpolate: return "interpolate";
    case InputPolicy::Kind::kBetween: return "between";
    case InputPolicy::Kind::kLatest: return "latest";
    case InputPolicy::Kind::kOnce: return "once";
  }
  return "?";
}

inline std::optional<InputPolicy::Kind> input_policy_kind(std::string_view name) {
  for (auto kind : {InputPolicy::Kind::kExact, InputPolicy::Kind::kNearest, InputPolicy::Kind::kInterpolate,
                    InputPolicy::Kind::kBetween, InputPolicy::Kind::kLatest, InputPolicy::Kind::kOnce})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

// "exact", "nearest 5 ms", "between", ...: how describe, graph and messages show a policy.
inline std::string policy_text(const InputPolicy& policy) {
  std::string text = to_string(policy.kind);
  if (policy.has_tolerance()) {
    const double ms = static_cast<double>(policy.tolerance_ns) / 1e6;
    std::string number = std::to_string(ms);
    number.erase(number.find_last_not_of('0') + 1);
    if (!number.empty() && number.back() == '.') number.pop_back();
    text += " " + number + " ms";
  }
  return text;
}

// Packets an input may hold while it waits to be matched, unless the port or the pipeline says
// otherwise (`queue:`). Beyond it the oldest is dropped and counted (`<input>_dropped_count`).
inline constexpr size_t kDefaultInputQueueCapacity = 256;

struct PortSpec {
  std::string name;
  std::string type;       // packet type name, or kAnyPacketType
  bool required = true;   // inputs only
  std::string doc;
  InputPolicy policy = {};  // inputs only
  // Inputs: takes a list of connections (ctx.packets(port)). Outputs: N elements, N set in open()
  // (OpenContext::set_output_size), written `node.port.k` in a pipeline, emitted with emit_at().
  bool array = false;
  size_t queue_capacity = 0;  // inputs only; 0 = kDefaultInputQueueCapacity
  // Array outputs that replaced fixed numbered ports: `node.<name>3` still means `node.<name>[3]`,
  // with a `deprecated` warning (renames keep the old name for one release).
  bool numbered_aliases = false;
  // Type-generic ports (transport stages): the port's packet type is the value of this string
  // parameter on each node (`type: points3d`), and `type` is kAnyPacketType. The core checks that
  // the value names a known packet type, every connection against it, and the packets the stage
  // emits against it at run time, as for a port with a fixed type.
  std::string type_param = {};
};

// Typed port constants, declared once per stage:
//   static constexpr visionpipe::InputPort<visionpipe::Image> kLeft{"left", "left image"};
//   static constexpr visionpipe::InputPort<visionpipe::ImuSample> kImu{
//       .name = "imu", .doc = "IMU samples since the previous image", .policy = InputPolicy::between()};
// `array`: the input takes N connections (`views: [p0.pos, p1.pos]`), read with ctx.packets(port),
// one entry per connection in the order written (an empty Packet where that connection has none).
template <class T>
struct InputPort {
  std::string_view name;
  std::string_view doc;
  bool required = true;
  InputPolicy policy = {};
  bool array = false;
  size_t queue_capacity = 0;
  PortSpec spec() const {
    return {std::string(name), std::string(PacketTraits<T>::kName), required, std::string(doc),
            policy, array, queue_capacity};
  }
};

// An input accepting any packet type (generic sinks), or, with `type_param`, the type a string
// parameter of the node names (see PortSpec::type_param).
struct AnyInputPort {
  std::string_view name;
  std::string_view doc;
  bool required = true;
  InputPolicy policy = {};
  bool array = false;
  size_t queue_capacity = 0;
  std::string_view type_param = {};
  PortSpec spec() const {
    return {.name = std::string(name), .type = std::string(kAnyPacketType), .required = required,
            .doc = std::string(doc), .policy = policy, .array = array, .queue_capacity = queue_capacity,
            .type_param = std::string(type_param)};
  }
};

// `array`: one port, N elements (N cameras of a rig): the stage says N in open() with
// ctx.set_output_size(port.name, n) and emits element k with ctx.put_at(port, k, value); a pipeline
// connects `node.port.k`.
template <class T>
struct OutputPort {
  std::string_view name;
  std::string_view doc;
  bool array = false;
  bool numbered_aliases = false;
  PortSpec spec() const {
    return {.name = std::string(name), .type = std::string(PacketTraits<T>::kName), .required = true,
            .doc = std::string(doc), .array = array, .numbered_aliases = numbered_aliases};
  }
};

// An output whose packet type is the value of the node's string parameter `type_param` (see
// PortSpec::type_param): a subscriber's packets, typed by the pipeline.
struct TypedByParamOutputPort {
  std::string_view name;
  std::string_view doc;
  std::string_view type_param;
  PortSpec spec() const {
    return {.name = std::string(name), .type = std::string(kAnyPacketType), .required = true,
            .doc = std::string(doc), .type_param = std::string(type_param)};
  }
};

// A named channel between processes that a stage writes to or reads from (transport.publish,
// transport.subscribe). `name_param` is the string parameter holding the topic's name, `port` the
// port whose packet type the topic carries. When several pipeline files are validated together
// (`visionpipe validate a.yaml b.yaml`), the core checks that every publisher and subscriber of
// one topic agree on its type.
struct TopicSpec {
  enum class Role { kPublish, kSubscribe };
  Role role = Role::kPublish;
  std::string name_param;
  std::string port;
};

// Which way a metric is better. Tools that rank or chart results (`compare`, its report) read this
// from the contract instead of guessing from the metric's name.
enum class MetricGoal {
  kNone,    // neither: a count, a size, a setting echoed back
  kLower,   // lower is better: errors, bad-pixel percentages, times
  kHigher,  // higher is better: recall, precision, average precision, density
};

inline const char* to_string(MetricGoal goal) {
  switch (goal) {
    case MetricGoal::kNone: return "none";
    case MetricGoal::kLower: return "lower";
    case MetricGoal::kHigher: return "higher";
  }
  return "?";
}

// One measurement a stage reports in metrics(). `name` is the exact key, or a pattern whose
// {placeholder} parts stand for integers (e.g. "frame{frame}_error_mm": one value per frame; a
// {frame} placeholder makes it a per-frame series for `compare`), or, written {name:text}, for a
// name (e.g. "{mask:text}_bad_2px_pct", one per mask the user names). Every key metrics() returns
// must match a declaration: the executor and the test harness fail the stage otherwise.
struct MetricSpec {
  std::string name;
  std::string unit;                       // "mm", "pct", "ms", "count", ...; empty when unitless
  MetricGoal goal = MetricGoal::kNone;
  std::string doc;                        // one line
};

struct Contract {
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  std::vector<MetricSpec> metrics;
  // Cross-parameter check run at validate time on the decoded values.
  std::function<std::vector<ParamIssue>(const ParamValues&)> check_params;
  // Sources only: the source stamps its packets from its data and announces each next timestamp
  // (Stage::next_timestamp_ns), so that the executor can replay several sources in time order.
  bool timed = false;
  // The topics between processes the stage publishes or subscribes to (TopicSpec).
  std::vector<TopicSpec> topics;

  template <class Port>
  Contract& input(const Port& p) { inputs.push_back(p.spec()); return *this; }
  template <class Port>
  Contract& output(const Port& p) { outputs.push_back(p.spec()); return *this; }
  Contract& metric(std::string name, std::string unit, MetricGoal goal, std::string doc) {
    metrics.push_back({std::move(name), std::move(unit), goal, std::move(doc)});
    return *this;
  }
  Contract& timed_source() { timed = true; return *this; }
  Contract& topic(TopicSpec::Role role, std::string_view name_param, std::string_view port) {
    topics.push_back({role, std::string(name_param), std::string(port)});
    return *this;
  }
  bool is_source() const { return inputs.empty(); }
};

enum class LogLevel { kDebug, kInfo, kWarning };

struct PacketTypeInfo;  // plugin.hpp

// Given to open(): where the run writes, and a logger.
class OpenContext {
 public:
  virtual ~OpenContext() = default;
  virtual const std::string& node_id() const = 0;
  virtual const std::filesystem::path& output_dir() const = 0;
  virtual void log(LogLevel level, std::string_view message) const = 0;
  // Array outputs only: how many elements this run's port has (a rig's cameras, read from its
  // file). Must be called in open() for every array output; the run then checks the pipeline's
  // `node.port.k` against it and emit_at() against it.
  virtual void set_output_size(std::string_view port, size_t size) const = 0;
  // The pipeline's frame tree (its `frames:` block; frames.hpp): static edges with their values,
  // declared dynamic ones without samples. A stage that transforms copies it and adds each call's
  // dynamic samples. Empty when the pipeline declares none.
  virtual const FrameTree& frames() const {
    static const FrameTree kNone;
    return kNone;
  }
  // The registry's entry for a packet type, its codec included (PacketTypeInfo::encode, decode),
  // or nullptr when no loaded plugin registers the type. For stages that move packets of a type
  // the pipeline names (transport.publish, transport.subscribe). Valid for the whole run.
  virtual const PacketTypeInfo* packet_type(std::string_view /*name*/) const { return nullptr; }
  // True once the run is stopping (Ctrl-C, a failure elsewhere), as ProcessContext::stop_requested.
  // The context outlives close(), so a stage that waits in close() (a viewer keeping its page open
  // at the end of the stream) may keep a reference to it and poll this.
  virtual bool stop_requested() const { return false; }
};

// Given to process(): this frame's inputs, and where to put outputs.
class ProcessContext {
 public:
  virtual ~ProcessContext() = default;

  // The call's frame index, inherited downstream from the triggering input: lockstep, the frame;
  // timed, the packet's place in its own stream (each output of a timed source counts its own
  // packets: image k of a camera beside a 10x faster IMU is frame k). A timed source sees the
  // count of its own calls.
  virtual std::uint64_t frame_index() const = 0;
  // The call's timestamp (ns): that of its triggering input (sources: what they set).
  virtual std::int64_t timestamp_ns() const = 0;
  // The packet on an input port for this call, or nullptr when absent. For a `between` input the
  // newest packet of the batch; for an array input the first connection's packet.
  virtual const Packet* input(std::string_view port) const = 0;
  // Every packet of an input for this call: a `between` input's batch (oldest first, possibly
  // empty), an array input's packets (one per connection, an empty Packet where absent), or the
  // one packet of any other input (an empty span when absent).
  virtual std::span<const Packet> packets(std::string_view port) const = 0;
  // Put a packet on an output port (stamped with this call's frame index and timestamp).
  virtual void emit(std::string_view port, Packet packet) = 0;
  // Put a packet on element `index` of an array output (index < the size set in open()).
  virtual void emit_at(std::string_view port, size_t index, Packet packet) = 0;
  // Sources only: set this packet's timestamp before emitting. A timed source must stamp what its
  // next_timestamp_ns() announced.
  virtual void set_timestamp_ns(std::int64_t timestamp_ns) = 0;
  // Sources only: no more packets. Nothing is emitted by this call.
  virtual void end_of_stream() = 0;
  // True once the run is stopping (failure elsewhere, Ctrl-C): long loops may return early.
  virtual bool stop_requested() const = 0;
  virtual void log(LogLevel level, std::string_view message) const = 0;
  // Any stage: end the run cleanly after this call, as if every source had ended (a viewer's `q`).
  // No new frames start; the frames already in flight are processed to the end; every stage is
  // closed; the run succeeds. Unlike a stop request (Ctrl-C) nothing is dropped. Calling it again
  // changes nothing. Contexts that cannot end a run (none in the core) throw.
  virtual void end_run() { VP_THROW("this ProcessContext cannot end the run"); }

  // Typed helpers.
  template <class T>
  std::shared_ptr<const T> get(const InputPort<T>& port) const {
    const Packet* p = input(port.name);
    return p && !p->empty() ? p->as<T>() : nullptr;
  }
  template <class T>
  const T& require(const InputPort<T>& port) const {
    const Packet* p = input(port.name);
    if (!p || p->empty()) VP_THROW("input '" << port.name << "' has no packet for frame " << frame_index());
    return *p->as<T>();
  }
  // A `between` or array input's packets, typed; nullptr where a connection had none.
  template <class T>
  std::vector<std::shared_ptr<const T>> batch(const InputPort<T>& port) const {
    std::vector<std::shared_ptr<const T>> out;
    for (const Packet& p : packets(port.name)) out.push_back(p.empty() ? nullptr : p.template as<T>());
    return out;
  }
  template <class T>
  void put(const OutputPort<T>& port, T value) {
    emit(port.name, Packet::make(std::move(value)));
  }
  template <class T>
  void put_shared(const OutputPort<T>& port, std::shared_ptr<const T> value) {
    emit(port.name, Packet::share(std::move(value)));
  }
  template <class T>
  void put_at(const OutputPort<T>& port, size_t index, T value) {
    emit_at(port.name, index, Packet::make(std::move(value)));
  }
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual void open(const OpenContext& /*ctx*/) {}
  virtual void process(ProcessContext& ctx) = 0;
  // Timed sources only (Contract::timed_source): the timestamp the next process() call will stamp
  // its packets with, or nullopt when the stream has ended. Called after open() and after every
  // process(); timestamps must strictly increase.
  virtual std::optional<std::int64_t> next_timestamp_ns() { return std::nullopt; }
  virtual void close() {}
  // Final measurements of the run, names carrying their unit ("frames_count", "mean_error_mm"),
  // each declared with Contract::metric().
  virtual Metrics metrics() const { return {}; }
};

}  // namespace visionpipe
