// What the pipeline benchmarks share: a shipped pipeline validated as written, its `scene` node
// replaced by a host stage that replays frames rendered once (so ray casting is not timed), and
// the process's CPU time.
#pragma once

#include <sys/resource.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <benchmark/benchmark.h>

#include <visionpipe/core/pipeline.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/core/validate.hpp>

namespace visionpipe::bench {

inline double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// `file` validated with `out` as its output folder, node `scene` then run by `replay_stage`
// after `render(scene node)`; nullopt (and the benchmark skipped with the reason) when the file
// does not validate or has no node `scene`.
inline std::optional<core::ValidatedPipeline> pipeline_with_replayed_scene(
    benchmark::State& state, const std::filesystem::path& file, const std::filesystem::path& out,
    const core::Registry& registry, const std::string& replay_stage,
    const std::function<void(const core::ResolvedNode&)>& render) {
  core::ValidateOptions validate_options;
  validate_options.output_dir = out;
  core::ValidationResult validated = core::validate_pipeline(core::load_pipeline(file), registry, validate_options);
  if (!validated.ok()) {
    std::string message = file.string() + " does not validate:";
    for (const auto& d : validated.diagnostics) message += " " + d.message + ";";
    state.SkipWithError(message.c_str());
    return std::nullopt;
  }
  core::ValidatedPipeline pipeline = validated.pipeline;
  for (auto& node : pipeline.nodes) {
    if (node.id != "scene") continue;
    render(node);
    node.stage = registry.find_stage(replay_stage);
    node.params = {};
    return pipeline;
  }
  state.SkipWithError("the pipeline has no node 'scene' to replace");
  return std::nullopt;
}

}  // namespace visionpipe::bench
