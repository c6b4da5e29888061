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
//   2. open(ctx)     once, before the first frame, in topological order of the graph: open files,
//                    devices, load models. If open throws, no frame runs; close() is called on every
//                    stage whose open() succeeded, in reverse order.
//   3. process(ctx)  once per frame, frames in increasing order, never two calls of the same stage at
//                    once (a stage may keep state between frames without locks). Different stages run
//                    concurrently on the executor's threads, so a stage must not share mutable state
//                    with another stage. Inputs of one call all belong to the same frame. A source (a
//                    stage without inputs) calls ctx.end_of_stream() when it has no more frames.
//                    A required input that is absent for a frame (its producer skipped it) means
//                    process() is not called for that frame; optional inputs may be absent.
//                    Throwing visionpipe::Error stops the run: no further frames are processed.
//   4. close()       once, after the last frame or after a failure, in reverse topological order:
//                    flush and finish outputs. Files must be complete when close returns (write
//                    to a temporary name and rename; see io.hpp).
//   5. metrics()     after close(): final measurements for the run's metrics.json.
//   6. destruction   after close(), while the plugin library is still loaded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "visionpipe/packet.hpp"
#include "visionpipe/params.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe {

struct PortSpec {
  std::string name;
  std::string type;       // packet type name, or kAnyPacketType
  bool required = true;   // inputs only
  std::string doc;
};

// Typed port constants, declared once per stage:
//   static constexpr visionpipe::InputPort<visionpipe::Image> kLeft{"left", "left image"};
template <class T>
struct InputPort {
  std::string_view name;
  std::string_view doc;
  bool required = true;
  PortSpec spec() const {
    return {std::string(name), std::string(PacketTraits<T>::kName), required, std::string(doc)};
  }
};

// An input accepting any packet type (generic sinks).
struct AnyInputPort {
  std::string_view name;
  std::string_view doc;
  bool required = true;
  PortSpec spec() const {
    return {std::string(name), std::string(kAnyPacketType), required, std::string(doc)};
  }
};

template <class T>
struct OutputPort {
  std::string_view name;
  std::string_view doc;
  PortSpec spec() const {
    return {std::string(name), std::string(PacketTraits<T>::kName), true, std::string(doc)};
  }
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

  template <class Port>
  Contract& input(const Port& p) { inputs.push_back(p.spec()); return *this; }
  template <class Port>
  Contract& output(const Port& p) { outputs.push_back(p.spec()); return *this; }
  Contract& metric(std::string name, std::string unit, MetricGoal goal, std::string doc) {
    metrics.push_back({std::move(name), std::move(unit), goal, std::move(doc)});
    return *this;
  }
  bool is_source() const { return inputs.empty(); }
};

enum class LogLevel { kDebug, kInfo, kWarning };

// Given to open(): where the run writes, and a logger.
class OpenContext {
 public:
  virtual ~OpenContext() = default;
  virtual const std::string& node_id() const = 0;
  virtual const std::filesystem::path& output_dir() const = 0;
  virtual void log(LogLevel level, std::string_view message) const = 0;
};

// Given to process(): this frame's inputs, and where to put outputs.
class ProcessContext {
 public:
  virtual ~ProcessContext() = default;

  virtual std::uint64_t frame_index() const = 0;
  // Timestamp of the frame (ns): set by sources, inherited by everything downstream.
  virtual std::int64_t timestamp_ns() const = 0;
  // The packet on an input port for this frame, or nullptr when absent.
  virtual const Packet* input(std::string_view port) const = 0;
  // Put a packet on an output port (stamped with this frame's index and timestamp).
  virtual void emit(std::string_view port, Packet packet) = 0;
  // Sources only: set this frame's timestamp before emitting.
  virtual void set_timestamp_ns(std::int64_t timestamp_ns) = 0;
  // Sources only: no more frames. Nothing is emitted for this frame.
  virtual void end_of_stream() = 0;
  // True once the run is stopping (failure elsewhere, Ctrl-C): long loops may return early.
  virtual bool stop_requested() const = 0;
  virtual void log(LogLevel level, std::string_view message) const = 0;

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
  template <class T>
  void put(const OutputPort<T>& port, T value) {
    emit(port.name, Packet::make(std::move(value)));
  }
  template <class T>
  void put_shared(const OutputPort<T>& port, std::shared_ptr<const T> value) {
    emit(port.name, Packet::share(std::move(value)));
  }
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual void open(const OpenContext& /*ctx*/) {}
  virtual void process(ProcessContext& ctx) = 0;
  virtual void close() {}
  // Final measurements of the run, names carrying their unit ("frames_count", "mean_error_mm"),
  // each declared with Contract::metric().
  virtual Metrics metrics() const { return {}; }
};

}  // namespace visionpipe
