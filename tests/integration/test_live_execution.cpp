// Live execution: bounded queues with a policy per edge, drop counters, paced replay, latency.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

#include "pipeline_runner.hpp"

namespace percept::testing {
namespace {

using ::testing::HasSubstr;

RunSummary run_with(const std::string& yaml, ExecutorOptions options, const std::filesystem::path& out) {
  Graph graph = graph_from_yaml(yaml, out);
  Executor executor(graph, options);
  return executor.run();
}

const EdgeStats& edge(const RunSummary& s, const std::string& to) {
  for (const auto& e : s.edges)
    if (e.to == to) return e;
  static const EdgeStats none;
  ADD_FAILURE() << "no edge into " << to;
  return none;
}

std::string times(int n, double step) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += (i ? ", " : "") + std::to_string(i * step);
  return out + "]";
}

TEST(LiveExecution, DropOldestKeepsTheQueueBoundedAndCountsEveryDrop) {
  const std::string yaml =
      "pipeline: drops\nnodes:\n  src: {type: number_source, params: {times: " + times(200, 0.001) +
      "}}\n"
      "  slow: {type: jitter, inputs: {in: {from: src.out, queue: 2, policy: drop_oldest}}, params: {max_pause_us: 2000}}\n"
      "  sink: {type: jsonl_sink, inputs: {in: slow.out}, params: {path: \"${out}/out.jsonl\"}}\n";
  auto out = fresh_temp_dir("drops");
  ExecutorOptions options;
  options.threads = 2;
  options.live = true;
  RunSummary s = run_with(yaml, options, out);
  const EdgeStats& e = edge(s, "slow.in");
  EXPECT_EQ(e.policy, "drop_oldest");
  EXPECT_LE(e.max_queued, 2u);
  EXPECT_GT(e.drops, 0) << "a 2-ms consumer cannot keep up with 200 packets arriving at once";
  const auto lines = read_lines(out / "out.jsonl");
  EXPECT_EQ(static_cast<std::int64_t>(lines.size()) + e.drops, 200) << "every packet is either delivered or counted as dropped";
}

TEST(LiveExecution, BlockingQueueNeverHoldsMoreThanItsCapacityAndLosesNothing) {
  const std::string yaml = "pipeline: block\nnodes:\n  src: {type: number_source, params: {times: " + times(300, 0.001) +
                           "}}\n"
                           "  slow: {type: jitter, inputs: {in: {from: src.out, queue: 3}}, params: {max_pause_us: 100}}\n"
                           "  sink: {type: jsonl_sink, inputs: {in: slow.out}, params: {path: \"${out}/out.jsonl\"}}\n";
  auto out = fresh_temp_dir("block");
  ExecutorOptions options;
  options.threads = 2;
  RunSummary s = run_with(yaml, options, out);
  EXPECT_LE(edge(s, "slow.in").max_queued, 3u);
  EXPECT_EQ(edge(s, "slow.in").drops, 0);
  EXPECT_EQ(read_lines(out / "out.jsonl").size(), 300u);
  EXPECT_EQ(edge(s, "sink.in").capacity, 0u) << "file runs leave edges without `queue:` unbounded";
}

TEST(LiveExecution, LiveRunsBoundEveryEdge) {
  const std::string yaml = "pipeline: live\nnodes:\n  src: {type: number_source, params: {times: " + times(100, 0.001) +
                           "}}\n"
                           "  sink: {type: jsonl_sink, inputs: {in: src.out}, params: {path: \"${out}/out.jsonl\"}}\n";
  ExecutorOptions options;
  options.live = true;
  options.live_queue_capacity = 4;
  RunSummary s = run_with(yaml, options, fresh_temp_dir("live"));
  EXPECT_EQ(edge(s, "sink.in").capacity, 4u);
  EXPECT_LE(edge(s, "sink.in").max_queued, 4u);
}

TEST(LiveExecution, FullBlockingQueuesThatDeadlockAreReportedByName) {
  // `pair` waits until b is complete 10 s past each a; b comes from the same source, which is
  // blocked because a's queues are full: a real deadlock, which must be named, not hung on.
  const std::string yaml = "pipeline: deadlock\nnodes:\n  src: {type: number_source, params: {times: " + times(50, 0.5) +
                           "}}\n"
                           "  via: {type: jitter, inputs: {in: {from: src.out, queue: 1}}, params: {max_pause_us: 0}}\n"
                           "  pair:\n    type: pair\n    inputs: {a: {from: via.out, queue: 1}, b: {from: src.out, queue: 1}}\n"
                           "    sync: {policy: nearest, tolerance: 10}\n";
  try {
    run_with(yaml, ExecutorOptions{}, fresh_temp_dir("deadlock"));
    FAIL() << "expected a stall";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("blocking queues are full"));
    EXPECT_THAT(e.what(), HasSubstr("'src.out -> pair.b'"));
  }
}

TEST(LiveExecution, RateReplaysAtTheRequestedMultipleOfRealTime) {
  const std::string yaml = "pipeline: paced\nnodes:\n  src: {type: number_source, params: {times: " + times(11, 0.03) +
                           "}}\n"
                           "  sink: {type: jsonl_sink, inputs: {in: src.out}, params: {path: \"${out}/out.jsonl\"}}\n";
  auto elapsed = [&](double rate) {
    ExecutorOptions options;
    options.rate = rate;
    const auto start = std::chrono::steady_clock::now();
    run_with(yaml, options, fresh_temp_dir("paced"));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  // The last packet is stamped 0.3 s: at rate 1 the run cannot end before 0.3 s; at rate 3 it
  // cannot end before 0.1 s, and it sleeps 0.2 s less than at rate 1 (compared with each other, so
  // that a loaded or sanitized machine's overhead, which both runs pay, does not count).
  const double real_time = elapsed(1.0), triple = elapsed(3.0);
  EXPECT_GE(real_time, 0.3);
  EXPECT_GE(triple, 0.1);
  EXPECT_LT(triple, real_time - 0.05);
}

TEST(LiveExecution, SinksReportEndToEndLatency) {
  const std::string yaml = "pipeline: latency\nnodes:\n  src: {type: number_source, params: {times: " + times(20, 0.01) +
                           "}}\n"
                           "  slow: {type: jitter, inputs: {in: src.out}, params: {max_pause_us: 1000}}\n"
                           "  sink: {type: jsonl_sink, inputs: {in: slow.out}, params: {path: \"${out}/out.jsonl\"}}\n";
  RunSummary s = run_with(yaml, ExecutorOptions{}, fresh_temp_dir("latency"));
  const NodeStats& sink = s.nodes[2];
  EXPECT_EQ(sink.latency_samples, 20);
  EXPECT_GT(sink.latency_max_seconds, 0.0);
  EXPECT_GE(sink.latency_total_seconds, s.nodes[1].total_seconds * 0.5) << "the sink's latency includes the slow node's work";
}

}  // namespace
}  // namespace percept::testing
