// Validation speed of large pipeline files (issue 13: linear in the file's size, >= 20 000 nodes/s).
//
// Counters:
//   nodes_per_s  nodes loaded and validated per second (a chain: one source, then filters)
//   bytes_per_s  the same in bytes of YAML text
//
// Run: build/bin/visionpipe_validate_bench [--benchmark_filter=Chain]
#include <benchmark/benchmark.h>

#include <string>

#include <visionpipe/core/pipeline.hpp>
#include <visionpipe/core/validate.hpp>

#include "test_stages.hpp"

namespace {

// f0 (test.camera) -> f1 -> ... (test.filter), one flow mapping per line.
std::string chain(size_t nodes) {
  std::string yaml = "nodes:\n  - {id: f0, stage: test.camera, params: {pattern: ''}}\n";
  for (size_t i = 1; i < nodes; ++i)
    yaml += "  - {id: f" + std::to_string(i) + ", stage: test.filter, inputs: {image: f" + std::to_string(i - 1) +
            ".image}}\n";
  return yaml;
}

void validate_text(benchmark::State& state, const std::string& yaml, size_t nodes) {
  visionpipe::core::Registry registry;
  visionpipe::test::register_test_stages(registry);
  for (auto _ : state) {
    const auto result = visionpipe::core::validate_pipeline(
        visionpipe::core::load_pipeline_string(yaml, "/tmp/bench.yaml"), registry);
    benchmark::DoNotOptimize(result.diagnostics.size());
  }
  state.counters["nodes_per_s"] =
      benchmark::Counter(static_cast<double>(nodes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes_per_s"] =
      benchmark::Counter(static_cast<double>(yaml.size()), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Chain(benchmark::State& state) {
  const auto nodes = static_cast<size_t>(state.range(0));
  validate_text(state, chain(nodes), nodes);
}
BENCHMARK(BM_Chain)->Arg(10000)->Arg(50000)->Arg(200000)->Unit(benchmark::kMillisecond)->Iterations(1);

// Megabyte-long ids in a dangling input and an unknown stage: no suggestion table is built.
void BM_MegabyteNames(benchmark::State& state) {
  const std::string id(1 << 20, 'n');
  const std::string yaml = "nodes:\n  - {id: f0, stage: test.camera, params: {pattern: ''}}\n  - {id: " + id +
                           ", stage: test.filter, inputs: {image: " + id + "x.image}}\n  - {id: " + id +
                           "y, stage: test." + id + "}\n";
  validate_text(state, yaml, 3);
}
BENCHMARK(BM_MegabyteNames)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
