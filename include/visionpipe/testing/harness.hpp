// visionpipe SDK: a one-stage test harness for plugin authors (link visionpipe::testing).
//
// Build one stage from a YAML snippet, push packets into named inputs, run frames, read what each
// output produced:
//
//   auto h = visionpipe::testing::StageHarness::from_yaml(R"(
//     stage: util.passthrough
//     params: {}
//   )");
//   h.push("image", visionpipe::Image{mat, "left"});
//   h.run_frame();
//   auto out = h.outputs_as<visionpipe::Image>("image");
//
// A `frames:` key takes a pipeline's frames block (README "Frame tree"): the stage's
// OpenContext::frames(), checked as validate checks it, frame_name parameters included.
// Parameters are validated by the validator's own code; bad ones make from_yaml throw a
// visionpipe::Error listing every diagnostic as `visionpipe validate` prints it (the file is
// "harness YAML"). The stage is opened at the first run_frame() and closed by close() or the
// destructor. Whatever the stage throws (in its constructor, open, process, close, metrics)
// propagates as a visionpipe::Error with the executor's message: "node 'id' (stage s, plugin p)
// failed in process at frame 3: the stage's message". metrics() fails the same way when a key is
// not declared in the stage's contract.
// Time: push() keeps each packet's timestamp (Packet::make(value, 0, t_ns)); the call is stamped
// like the executor's, from the first exact input. A `between` or array input collects every
// packet pushed before run_frame() (the stage reads them with ctx.packets()); any other input
// holds the last one pushed. A timed source is asked next_timestamp_ns() before each call:
// run_frame() returns false once it announces none, and fails when the source stamps its packets
// otherwise than it announced. Matching across calls (nearest, latest, once, ...) is the
// executor's: test it with a pipeline.
// Plugins loaded by a harness stay loaded until the process ends, so packets may outlive it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "visionpipe/packet.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe::testing {

struct HarnessOptions {
  // Plugin folders; empty = the default search path (build folder, install folder,
  // VISIONPIPE_PLUGIN_PATH).
  std::vector<std::filesystem::path> plugin_dirs;
  std::filesystem::path base_dir = ".";    // relative input paths in params resolve here
  std::filesystem::path output_dir = ".";  // relative output paths resolve here
};

class StageHarness {
 public:
  static StageHarness from_yaml(const std::string& yaml, const HarnessOptions& options = {});
  StageHarness(StageHarness&&) noexcept;
  StageHarness& operator=(StageHarness&&) noexcept;
  ~StageHarness();

  // Queue a packet for the next call's input port (a batch or array input collects several).
  void push(std::string_view port, Packet packet);
  template <class T>
  void push(std::string_view port, T value) {
    push(port, Packet::make(std::move(value)));
  }
  // Run one frame with the queued inputs. Returns false when a source signalled end of stream.
  bool run_frame();
  // Everything an output port produced so far, one entry per frame that emitted on it. An array
  // output's element k is "port.k" (every element the stage sized in open() is kept).
  const std::vector<Packet>& outputs(std::string_view port) const;
  template <class T>
  std::vector<std::shared_ptr<const T>> outputs_as(std::string_view port) const {
    std::vector<std::shared_ptr<const T>> out;
    for (const auto& p : outputs(port)) out.push_back(p.as<T>());
    return out;
  }
  void close();
  Metrics metrics() const;  // after close()
  std::uint64_t frames_run() const;
  // The parameters' warnings, as `visionpipe validate` prints them (without failing).
  const std::vector<std::string>& parameter_warnings() const;
  // From now on the stage's ProcessContext and OpenContext report a stop request, as after Ctrl-C.
  void request_stop();
  // Whether the stage called ProcessContext::end_run() (the harness runs on: it only records it).
  bool end_run_requested() const;
  // Between frames, as a runtime profile switch does in a run: `params_yaml` is a mapping of
  // reconfigurable parameters (`{calibration: b.yaml}`), validated like the node's own (each
  // other parameter keeps its value) and handed to the stage's reconfigure() before the next
  // frame (the stage is opened first when no frame ran yet). Throws a visionpipe::Error listing
  // the diagnostics for an unknown, non-reconfigurable or bad parameter, and the executor's
  // message when reconfigure() throws.
  void reconfigure(const std::string& params_yaml);

 private:
  struct Impl;
  explicit StageHarness(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace visionpipe::testing
