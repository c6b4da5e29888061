// visionpipe core: running a validated pipeline over a stream of frames on oneTBB's flow graph.
//
// Semantics: every stage is a serial node, so it sees frames in increasing order and never runs
// twice at once; different stages (independent branches, and consecutive stages on different
// frames) run in parallel. At most `max_frames_in_flight` frames are in the graph at once, so memory
// stays flat on an endless stream. A node with several inputs receives the packets of one frame.
// Results do not depend on the thread count. A stage that throws (or SIGINT / external stop) stops
// the run: no new frames start, frames in flight drain without further processing, every opened
// stage is closed, and the failure names the node, stage, plugin and frame. A stage that calls
// ProcessContext::end_run() (a viewer's `q`) ends the run as if every source had ended: no new
// frames start, those in flight are processed to the end, and the run succeeds.
//
// Steps. Work travels through the graph in steps, each carrying what the sources produced at one
// moment. Lockstep pipelines (no timed source): step k calls every source once, for frame k, until
// it calls end_of_stream(). Timed pipelines (every source timed): the replay clock takes the
// earliest timestamp any source announces, calls the sources due then (each at its own rate), and
// makes that a step; --realtime paces steps at the recorded rate. The run ends when every source
// has ended (or after max_frames steps). Each input keeps a bounded queue of what it received and
// is matched to calls by its policy (stage.hpp, InputPolicy); a node calls its stage once per
// timestamp of its exact inputs once every input is resolvable, which may be a later step (e.g.
// `nearest` waits until its input has passed the tolerance). RunResult::frames counts steps some
// source produced and that every stage handled to the end. Matching is counted per node and input:
// `<input>_matched_count` / `<input>_unmatched_count` for every non-exact input, and
// `<input>_dropped_count` when a queue overflowed; RunResult::stream_warnings says what went
// unmatched or was dropped.
//
// Runtime profiles (ValidatedPipeline::profiles). The selector reads one scalar output; each
// reading goes through the hysteresis once, in key order, when the reading's node is done with its
// step. A reading at key k (lockstep: frame k; timed: its timestamp) decides the profile of every
// call after k: a node the profiles set makes its call at key K only once the selector's node has
// passed K - 1 (it is one of the node's producers in the graph), then, if the profile of K differs
// from its own, hands the stage the new values (reconfigure) before the call. Hence the same
// switch frames whatever the thread count. Switches are logged (info) and listed in RunResult and
// timing.json (profile_switch_count, profile_switches).
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::core {

struct RunOptions {
  std::optional<std::uint64_t> max_frames;           // stop after this many frames
  int threads = 0;                                   // 0 = all cores
  size_t max_frames_in_flight = 0;                   // 0 = 2 x threads (at least 2)
  std::filesystem::path output_dir = ".";
  std::optional<std::filesystem::path> trace_file;   // Chrome Trace Event JSON
  bool realtime = false;  // timed pipelines: pace the replay at the recorded rate
  // Timed pipelines, as if the sources were live (cameras, sensors): paced like realtime, but a
  // source never waits for the graph. Each step carries the newest `live_buffer` calls of every
  // source that came due since the previous step; older ones are dropped and counted per source
  // (metric live_dropped_count, and a run warning).
  bool live = false;
  size_t live_buffer = 1;
  std::function<void(std::uint64_t frames_done)> on_frame_done;  // progress (any thread)
  const std::atomic<bool>* stop = nullptr;           // set to stop the run (e.g. from SIGINT)
};

struct StageTiming {
  std::string node_id;
  std::string stage;
  std::uint64_t frames = 0;  // frames processed
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0, total_ms = 0;
};

struct RunFailure {
  std::string node_id;
  std::string stage;
  std::string plugin;
  std::optional<std::uint64_t> frame_index;  // none when it failed in open/close
  // "construct", "open", "process", "reconfigure", "close", "metrics"; "run" for the run itself (trace file,
  // progress callback); "interrupt" for a stop request.
  std::string phase;
  std::string message;
  std::string detail;
  std::string str() const;  // one line for the user
};

// A runtime profile switch: the selector's reading of frame `frame` (stamped timestamp_ns) chose
// `to`; it applies to every call after that key (lockstep: frames frame + 1 onwards).
struct ProfileSwitch {
  std::uint64_t frame = 0;
  std::int64_t timestamp_ns = 0;
  std::string from, to;
  double reading = 0.0;
};

struct RunResult {
  bool ok = false;
  bool interrupted = false;            // stopped by RunOptions::stop
  std::optional<RunFailure> failure;   // the first failure (it stopped the run)
  std::vector<RunFailure> later_failures;  // failures after the first, e.g. close() errors
  std::uint64_t frames = 0;            // frames a source produced and every stage handled to the end
  double wall_ms = 0;
  std::vector<StageTiming> timing;     // in node order
  std::map<std::string, std::map<std::string, double>> metrics;  // node id -> name -> value
  // Inputs whose packets went unmatched or were dropped, one line each, in node order.
  std::vector<std::string> stream_warnings;
  // Runtime profiles: the profile in effect at the start and the switches, in reading order.
  std::string initial_profile;
  std::vector<ProfileSwitch> profile_switches;
};

RunResult run_pipeline(const ValidatedPipeline& pipeline, const Registry& registry,
                       const RunOptions& options);

// DIR/metrics.json and DIR/timing.json, each written atomically. A metric without a value (NaN,
// e.g. an evaluator that scored nothing) is written as null, never as a number.
void write_run_reports(const RunResult& result, const std::filesystem::path& dir);
// One warning per metric without a value, in node and metric order:
// "node 'evaluate': metric 'bad_1px_pct' has no value: nothing was scored".
std::vector<std::string> metrics_without_value(const RunResult& result);
// The per-stage table printed at the end of a run.
std::string format_timing_table(const RunResult& result);

}  // namespace visionpipe::core
