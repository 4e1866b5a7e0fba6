// Per-packet overhead of the executor: N packets through a chain of 10 pass-through (tee) nodes,
// on one thread and on two. Compare with GStreamer's identity chain: bench/run_overhead_bench.sh.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace {

constexpr int kHops = 10;

percept::Graph chain_graph(int packets) {
  static percept::Registry* registry = [] {
    auto* r = new percept::Registry();
    r->load_from({PERCEPT_PLUGIN_DIR});
    return r;
  }();
  std::string yaml = "pipeline: chain\nnodes:\n  src: {type: synthetic_source, params: {signal: silence, channels: 1, frame: 1, sample_rate: 1000, duration: " +
                     std::to_string(packets / 1000.0) + "}}\n";
  std::string previous = "src.frames";
  for (int i = 0; i < kHops; ++i) {
    yaml += "  hop" + std::to_string(i) + ": {type: tee, inputs: {in: " + previous + "}}\n";
    previous = "hop" + std::to_string(i) + ".out";
  }
  const auto file = std::filesystem::temp_directory_path() / "percept_bench_chain.yaml";
  std::ofstream(file) << yaml;
  percept::PipelineRequest request;
  request.path = file;
  auto loaded = percept::load_pipeline(request);
  return percept::build_graph("chain", loaded.nodes, *registry);
}

void BM_TenHopChain(benchmark::State& state) {
  const int packets = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  percept::Graph graph = chain_graph(packets);
  for (auto _ : state) {
    percept::ExecutorOptions options;
    options.threads = threads;
    percept::Executor executor(graph, options);
    benchmark::DoNotOptimize(executor.run());
  }
  const double hops = static_cast<double>(packets) * kHops * static_cast<double>(state.iterations());
  state.counters["ns_per_hop"] = benchmark::Counter(hops * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TenHopChain)->Args({20000, 1})->Args({20000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
