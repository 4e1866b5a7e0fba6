// Per-packet overhead of the executor: N packets through a chain of 10 pass-through (tee) nodes,
// on one thread and on two. Compare with GStreamer's identity chain: bench/run_overhead_bench.sh.
// BM_TenHopChainBesideIdleNodes adds a second chain of 90 tees fed one packet per second of stream
// time (20 packets in all), open but idle nearly all the run: a hop must not cost more because the
// graph is larger.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>

#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace {

constexpr int kHops = 10;

percept::Graph chain_graph(int packets, int idle_hops = 0) {
  static percept::Registry* registry = [] {
    auto* r = new percept::Registry();
    r->load_from({PERCEPT_PLUGIN_DIR});
    return r;
  }();
  std::string yaml =
      "pipeline: chain\nnodes:\n  src: {type: synthetic_source, params: {signal: silence, channels: 1, frame: 1, sample_rate: 1000, "
      "duration: " +
      std::to_string(packets / 1000.0) + "}}\n";
  std::string previous = "src.frames";
  for (int i = 0; i < kHops; ++i) {
    yaml += "  hop" + std::to_string(i) + ": {type: tee, inputs: {in: " + previous + "}}\n";
    previous = "hop" + std::to_string(i) + ".out";
  }
  if (idle_hops > 0) {
    yaml += "  slow: {type: synthetic_source, params: {signal: silence, channels: 1, frame: 1000, sample_rate: 1000, duration: " +
            std::to_string(packets / 1000.0) + "}}\n";
    previous = "slow.frames";
    for (int i = 0; i < idle_hops; ++i) {
      yaml += "  idle" + std::to_string(i) + ": {type: tee, inputs: {in: " + previous + "}}\n";
      previous = "idle" + std::to_string(i) + ".out";
    }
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
  state.counters["time_per_hop"] = benchmark::Counter(hops, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TenHopChain)->Args({20000, 1})->Args({20000, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TenHopChainBesideIdleNodes(benchmark::State& state) {
  constexpr int kIdleHops = 90;
  const int packets = static_cast<int>(state.range(0));
  percept::Graph graph = chain_graph(packets, kIdleHops);
  for (auto _ : state) {
    percept::Executor executor(graph, percept::ExecutorOptions{});
    benchmark::DoNotOptimize(executor.run());
  }
  // Every hop counts, the idle chain's too (one frame per 1000 of the busy chain).
  const double hops = (static_cast<double>(packets) * kHops + packets / 1000.0 * kIdleHops) * static_cast<double>(state.iterations());
  state.counters["time_per_hop"] = benchmark::Counter(hops, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TenHopChainBesideIdleNodes)->Args({20000})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
