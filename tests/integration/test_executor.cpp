// The deterministic executor: ordering, the three sync policies, back-edges, empty and ended
// streams, end-of-stream output, failures, broken timestamp promises, stalls, interruption, and
// byte-identical outputs for 1, 2 and 8 threads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <thread>

#include "pipeline_runner.hpp"

namespace percept::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string two_sources_and_pair(const std::string& a_times, const std::string& b_times, const std::string& sync) {
  return "pipeline: pairing\nnodes:\n"
         "  a: {type: number_source, params: {times: " +
         a_times +
         "}}\n"
         "  b: {type: number_source, params: {times: " +
         b_times +
         "}}\n"
         "  pair:\n    type: pair\n    inputs: {a: a.out, b: b.out}\n" +
         (sync.empty() ? "" : "    sync: " + sync + "\n") +
         "  sink: {type: jsonl_sink, inputs: {in: pair.out}, params: {path: \"${out}/sets.jsonl\"}}\n";
}

TEST(Executor, ExactPolicyFormsOneSetPerTimestampWithMissingInputsEmpty) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2, 3]", "[1, 3, 5]", ""));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 -", "1 2@1 1@1", "2 3@2 -", "3 4@3 2@3", "5 - 3@5"));
}

TEST(Executor, NearestPolicyPairsWithinToleranceAndLeavesTheRestEmpty) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2]", "[0.25, 1.4, 1.9]", "{policy: nearest, tolerance: 0.3, primary: a}"));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 1@0.25", "1 2@1 -", "2 3@2 3@1.9"));
}

TEST(Executor, NearestPolicyBreaksTiesTowardTheEarlierPacket) {
  auto run = run_yaml(two_sources_and_pair("[1]", "[0.9, 1.1]", "{policy: nearest, tolerance: 0.2}"));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("1 1@1 1@0.9"));
}

TEST(Executor, LatestPolicyHoldsTheLastValueAtOrBeforeEachPrimaryPacket) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2, 3]", "[0.5, 2]", "{policy: latest, primary: a}"));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 -", "1 2@1 1@0.5", "2 3@2 2@2", "3 4@3 2@2"));
}

TEST(Executor, EmptyInputStreamNeverStallsTheGraph) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2]", "[]", ""));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 -", "1 2@1 -", "2 3@2 -"));
  auto latest = run_yaml(two_sources_and_pair("[]", "[0, 1]", "{policy: latest, primary: a}"));
  EXPECT_TRUE(event_details(latest.files["sets.jsonl"]).empty());
}

TEST(Executor, StreamThatEndsEarlyLetsTheOtherContinue) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2, 3]", "[0]", "{policy: nearest, tolerance: 0.5}"));
  EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 1@0", "1 2@1 -", "2 3@2 -", "3 4@3 -"));
}

TEST(Executor, PacketsArriveInTimestampOrderThroughEveryNode) {
  auto run = run_yaml(R"(
pipeline: order
nodes:
  src: {type: number_source, params: {times: [0, 0.1, 0.2, 0.3, 0.4], values: [5, 4, 3, 2, 1]}}
  scale: {type: jitter, inputs: {in: src.out}, params: {factor: 2}}
  sink: {type: jsonl_sink, inputs: {in: scale.out}, params: {path: "${out}/out.jsonl"}}
)",
                      2);
  EXPECT_THAT(number_values(run.files["out.jsonl"]), ElementsAre(10, 8, 6, 4, 2));
  EXPECT_THAT(read_lines(run.out / "out.jsonl").front(), HasSubstr("\"t\":0,"));
}

TEST(Executor, BackEdgeDeliversTheLatestValueStrictlyBeforeEachTimestamp) {
  auto run = run_yaml(R"(
pipeline: running_sum
nodes:
  src: {type: number_source, params: {times: [0, 1, 2, 3], values: [1, 2, 3, 4]}}
  acc:
    type: accumulate
    inputs: {x: src.out, previous: {from: acc.sum, back_edge: true}}
  sink: {type: jsonl_sink, inputs: {in: acc.sum}, params: {path: "${out}/sums.jsonl"}}
)");
  EXPECT_THAT(number_values(run.files["sums.jsonl"]), ElementsAre(1, 3, 6, 10));
}

TEST(Executor, BackEdgeThroughAnotherNodeClosesTheLoop) {
  auto run = run_yaml(R"(
pipeline: loop
nodes:
  src: {type: number_source, params: {times: [0, 0.5, 1.0], values: [1, 1, 1]}}
  acc:
    type: accumulate
    inputs: {x: src.out, previous: {from: doubled.out, back_edge: true}}
  doubled: {type: jitter, inputs: {in: acc.sum}, params: {factor: 2}}
  sink: {type: jsonl_sink, inputs: {in: acc.sum}, params: {path: "${out}/sums.jsonl"}}
)",
                      2);
  // s0 = 1 + 0, s1 = 1 + 2*s0, s2 = 1 + 2*s1.
  EXPECT_THAT(number_values(run.files["sums.jsonl"]), ElementsAre(1, 3, 7));
}

TEST(Executor, NodeMayEmitFromCloseAtEndOfStream) {
  auto run = run_yaml(R"(
pipeline: total
nodes:
  src: {type: number_source, params: {times: [0, 1, 2], values: [1, 2, 4]}}
  total: {type: total, inputs: {in: src.out}}
  sink: {type: jsonl_sink, inputs: {in: total.out}, params: {path: "${out}/total.jsonl"}}
)");
  EXPECT_THAT(number_values(run.files["total.jsonl"]), ElementsAre(7));
}

constexpr const char* kSteeredSource = R"(
pipeline: steered
nodes:
  cam: {type: follower, inputs: {target: {from: controller.out, back_edge: true}}, params: {count: 6, announce: ${announce}}}
  controller: {type: jitter, inputs: {in: cam.out}, params: {factor: 2, max_pause_us: 300}}
  sink: {type: jsonl_sink, inputs: {in: cam.out}, params: {path: "${out}/frames.jsonl"}}
)";

TEST(Executor, ASourceSteeredThroughABackEdgeSeesEachCommandBeforeItsNextOutput) {
  // x0 = 1 + 0 (the initial value); x_k = 1 + 2·x_{k-1}: 1, 3, 7, 15, 31, 63, whatever the threads.
  for (const char* announce : {"false", "true"})
    for (int threads : {1, 4}) {
      auto run = run_yaml(std::string(kSteeredSource).replace(std::string(kSteeredSource).find("${announce}"), 11, announce), threads,
                          std::string("steer_") + announce + std::to_string(threads));
      EXPECT_THAT(number_values(run.files["frames.jsonl"]), ElementsAre(1, 3, 7, 15, 31, 63)) << announce << ", " << threads << " threads";
    }
}

TEST(Executor, ASourcesControlInputMustBeABackEdge) {
  std::string error;
  try {
    graph_from_yaml(R"(
pipeline: steered
nodes:
  src: {type: number_source, params: {times: [0, 1]}}
  cam: {type: follower, inputs: {target: src.out}}
)",
                    fresh_temp_dir("steer_bad"));
  } catch (const InvalidPipeline& e) {
    error = e.what();
  }
  EXPECT_THAT(error, HasSubstr("input 'target' of node 'cam' (follower) is a control input of a source, so it must be a back-edge"));
  EXPECT_THAT(error, HasSubstr("write `target: {from: src.out, back_edge: true}`"));
}

TEST(Executor, ASourceWithAnUnconnectedControlRunsOnItsInitialValue) {
  auto run = run_yaml(R"(
pipeline: free
nodes:
  cam: {type: follower, params: {count: 3}}
  sink: {type: jsonl_sink, inputs: {in: cam.out}, params: {path: "${out}/frames.jsonl"}}
)");
  EXPECT_THAT(number_values(run.files["frames.jsonl"]), ElementsAre(1, 1, 1));
}

TEST(Executor, ASteeredSourceThatFailsEndsTheRunWithItsNameAndKeepsEarlierOutputs) {
  const std::string yaml = R"(
pipeline: steered
nodes:
  cam: {type: follower, inputs: {target: {from: controller.out, back_edge: true}}, params: {count: 6, fail_at: 3}}
  controller: {type: jitter, inputs: {in: cam.out}, params: {factor: 2}}
  sink: {type: jsonl_sink, inputs: {in: cam.out}, params: {path: "${out}/frames.jsonl"}}
)";
  const auto out = fresh_temp_dir("steer_fail");
  Graph graph = graph_from_yaml(yaml, out);
  Executor executor(graph, ExecutorOptions{});
  try {
    executor.run();
    ADD_FAILURE() << "the run did not fail";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 'cam' (follower)"));
    EXPECT_THAT(e.what(), HasSubstr("failing as asked"));
  }
  EXPECT_THAT(number_values(read_file(out / "frames.jsonl")), ElementsAre(1, 3, 7));
}

constexpr const char* kDeterminismPipeline = R"(
pipeline: determinism
nodes:
  fast: {type: synthetic_source, params: {signal: noise, duration: 2.0, frame: 160, seed: 7}}
  slow_times: {type: number_source, params: {times: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7, 1.8, 1.9]}}
  other_times: {type: number_source, params: {times: [0.05, 0.12, 0.33, 0.34, 0.61, 0.95, 1.27, 1.55, 1.81]}}
  left: {type: jitter, inputs: {in: slow_times.out}, params: {factor: 3, max_pause_us: 300}}
  right: {type: jitter, inputs: {in: other_times.out}, params: {factor: 5, max_pause_us: 300}}
  nearest: {type: pair, inputs: {a: left.out, b: right.out}, sync: {policy: nearest, tolerance: 0.05}}
  latest: {type: pair, inputs: {a: left.out, b: right.out}, sync: {policy: latest}}
  exact: {type: pair, inputs: {a: left.out, b: right.out}}
  acc: {type: accumulate, inputs: {x: left.out, previous: {from: loop.out, back_edge: true}}}
  loop: {type: jitter, inputs: {in: acc.sum}, params: {factor: 0.5, max_pause_us: 300}}
  thin: {type: throttle, inputs: {in: fast.frames}, params: {period: 0.05}}
  audio: {type: csv_sink, inputs: {in: thin.out}, params: {path: "${out}/audio.csv"}}
  n_sink: {type: jsonl_sink, inputs: {in: nearest.out}, params: {path: "${out}/nearest.jsonl"}}
  l_sink: {type: jsonl_sink, inputs: {in: latest.out}, params: {path: "${out}/latest.jsonl"}}
  e_sink: {type: jsonl_sink, inputs: {in: exact.out}, params: {path: "${out}/exact.jsonl"}}
  a_sink: {type: csv_sink, inputs: {in: acc.sum}, params: {path: "${out}/acc.csv"}}
)";

TEST(Executor, OutputsAreByteIdenticalForOneTwoAndEightThreads) {
  auto reference = run_yaml(kDeterminismPipeline, 1, "det1");
  ASSERT_EQ(reference.files.size(), 5u);
  for (const auto& [name, content] : reference.files) EXPECT_FALSE(content.empty()) << name;
  for (int threads : {2, 8, 8}) {
    auto other = run_yaml(kDeterminismPipeline, threads, "det" + std::to_string(threads));
    for (const auto& [name, content] : reference.files)
      EXPECT_EQ(other.files[name], content) << name << " differs with " << threads << " threads";
  }
}

TEST(Executor, FailureNamesTheNodeAndLeavesEarlierOutputsComplete) {
  auto out = fresh_temp_dir("fail");
  Graph graph = graph_from_yaml(R"(
pipeline: failing
nodes:
  src: {type: number_source, params: {times: [0, 1, 2, 3, 4]}}
  poisoned: {type: fail_at, inputs: {in: src.out}, params: {fail_at: 3}}
  sink: {type: jsonl_sink, inputs: {in: poisoned.out}, params: {path: "${out}/out.jsonl"}}
)",
                                out);
  Executor executor(graph, ExecutorOptions{});
  try {
    executor.run();
    FAIL() << "the run should have failed";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 'poisoned' (fail_at)"));
    EXPECT_THAT(e.what(), HasSubstr("packet 3 is poisoned"));
  }
  EXPECT_THAT(number_values(read_file(out / "out.jsonl")), ElementsAre(1, 2));
  EXPECT_EQ(read_file(out / "out.jsonl").back(), '\n');
}

TEST(Executor, AFailureInCloseLeavesTheOtherStreamsWholeWhateverTheThreadCount) {
  // The short stream's sink fails when it flushes at its end (a full disk); the long one's output
  // must not depend on when that came: it runs to its end, 312 frames of 1024 in 20 s.
  for (int threads : {1, 4}) {
    auto out = fresh_temp_dir("close_fails");
    Graph graph = graph_from_yaml(R"(
pipeline: close_fails
nodes:
  long: {type: synthetic_source, params: {duration: 20}}
  short: {type: synthetic_source, params: {duration: 1}}
  full: {type: csv_sink, inputs: {in: short.frames}, params: {path: /dev/full}}
  kept: {type: csv_sink, inputs: {in: long.frames}, params: {path: "${out}/long.csv"}}
)",
                                  out);
    ExecutorOptions options;
    options.threads = threads;
    Executor executor(graph, options);
    EXPECT_THROW(executor.run(), RunError) << threads << " threads";
    const std::string csv = read_file(out / "long.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 313) << threads << " threads: the header and 312 frames";
  }
}

TEST(Executor, OutputStampedBeforeItsInputIsRefusedUnlessTheLagWasDeclared) {
  const std::string yaml = R"(
pipeline: backdate
nodes:
  src: {type: number_source, params: {times: [1, 2, 3]}}
  early: {type: backdate, inputs: {in: src.out}, params: {shift: 0.5, lag: "${lag}"}}
  sink: {type: jsonl_sink, inputs: {in: early.out}, params: {path: "${out}/out.jsonl"}}
defaults:
  lag: 0
)";
  auto out = fresh_temp_dir("backdate");
  Graph graph = graph_from_yaml(yaml, out);
  Executor executor(graph, ExecutorOptions{});
  try {
    executor.run();
    FAIL() << "an output stamped before the promised bound must fail the run";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 'early' (backdate) emitted a packet stamped 0.5 s on 'out'"));
  }
  std::string declared = yaml;
  declared.replace(declared.find("lag: 0\n"), 7, "lag: 0.5\n");
  auto run = run_yaml(declared);
  EXPECT_THAT(read_lines(run.out / "out.jsonl"), ElementsAre(HasSubstr("\"t\":0.5,"), HasSubstr("\"t\":1.5,"), HasSubstr("\"t\":2.5,")));
}

TEST(Executor, BackEdgeThatCanNeverCompleteIsReportedAsAStallNotAHang) {
  auto out = fresh_temp_dir("stall");
  Graph graph = graph_from_yaml(R"(
pipeline: stall
nodes:
  src: {type: number_source, params: {times: [1, 2, 3]}}
  acc: {type: accumulate, inputs: {x: src.out, previous: {from: early.out, back_edge: true}}}
  early: {type: backdate, inputs: {in: acc.sum}, params: {shift: 0, lag: 0.5}}
)",
                                out);
  Executor executor(graph, ExecutorOptions{});
  EXPECT_THROW(
      {
        try {
          executor.run();
        } catch (const RunError& e) {
          EXPECT_THAT(e.what(), HasSubstr("stalled"));
          EXPECT_THAT(e.what(), HasSubstr("'acc'"));
          throw;
        }
      },
      RunError);
}

// Runs `yaml` on 2 threads and asks it to stop after `after`; the run's error, if any, is thrown on.
RunSummary run_and_stop(const std::string& yaml, const std::filesystem::path& out, std::chrono::milliseconds after) {
  Graph graph = graph_from_yaml(yaml, out);
  ExecutorOptions options;
  options.threads = 2;
  Executor executor(graph, options);
  std::thread stopper([&] {
    std::this_thread::sleep_for(after);
    executor.request_stop();
  });
  try {
    RunSummary summary = executor.run();
    stopper.join();
    return summary;
  } catch (...) {
    stopper.join();
    throw;
  }
}

TEST(Executor, StopRequestDrainsQueuedPacketsAndClosesEverySink) {
  auto out = fresh_temp_dir("stop");
  RunSummary summary = run_and_stop(R"(
pipeline: long
nodes:
  src: {type: synthetic_source, params: {duration: 3600, frame: 160}}
  sink: {type: csv_sink, inputs: {in: src.frames}, params: {path: "${out}/frames.csv"}}
)",
                                    out, std::chrono::milliseconds(100));
  EXPECT_TRUE(summary.interrupted);
  auto lines = read_lines(out / "frames.csv");
  ASSERT_GE(lines.size(), 2u);
  EXPECT_LT(lines.size(), 3600u * 100u) << "an hour of 10-ms frames cannot have been written in 100 ms";
  EXPECT_EQ(read_file(out / "frames.csv").back(), '\n');
  EXPECT_EQ(summary.nodes[1].packets_in, static_cast<std::int64_t>(lines.size() - 1)) << "the sink wrote every frame it took";
  EXPECT_EQ(summary.nodes[0].packets_out, summary.nodes[1].packets_in) << "every frame the source emitted reached the sink";
}

TEST(Executor, StopRequestDrainsThePacketsStillQueuedInFrontOfASlowNode) {
  // jitter pauses up to 2 ms per packet while the source emits 1-ms frames as fast as it can, so a
  // queue stands in front of it when the stop comes; draining means that queue is processed, not dropped.
  auto out = fresh_temp_dir("stop_queue");
  std::string ticks;
  for (int k = 0; k < 20000; ++k) ticks += (k > 0 ? ", " : "") + std::to_string(0.001 * k);
  RunSummary summary = run_and_stop(R"(
pipeline: long
nodes:
  src: {type: number_source, params: {times: [)" +
                                        ticks + R"(]}}
  slow: {type: jitter, inputs: {in: src.out}, params: {max_pause_us: 2000}}
  sink: {type: csv_sink, inputs: {in: slow.out}, params: {path: "${out}/numbers.csv"}}
)",
                                    out, std::chrono::milliseconds(200));
  EXPECT_TRUE(summary.interrupted);
  ASSERT_EQ(summary.nodes.size(), 3u);
  EXPECT_GT(summary.nodes[0].packets_out, 0);
  EXPECT_LT(summary.nodes[0].packets_out, 20000) << "the source was stopped";
  EXPECT_EQ(summary.nodes[1].packets_in, summary.nodes[0].packets_out) << "jitter processed every queued number";
  EXPECT_EQ(summary.nodes[2].packets_in, summary.nodes[0].packets_out);
  EXPECT_EQ(read_lines(out / "numbers.csv").size(), static_cast<std::size_t>(summary.nodes[0].packets_out) + 1);
}

TEST(Executor, AStopRequestStillStopsARunWhoseOtherStreamsRunOnAfterAFailureInClose) {
  auto out = fresh_temp_dir("stop_after_close_failure");
  const std::string yaml = R"(
pipeline: long
nodes:
  long: {type: synthetic_source, params: {duration: 3600, frame: 160}}
  short: {type: synthetic_source, params: {duration: 0.1, frame: 160}}
  full: {type: csv_sink, inputs: {in: short.frames}, params: {path: /dev/full}}
  kept: {type: csv_sink, inputs: {in: long.frames}, params: {path: "${out}/frames.csv"}}
)";
  EXPECT_THROW(run_and_stop(yaml, out, std::chrono::milliseconds(300)), RunError) << "the close failure is still the run's error";
  const auto lines = read_lines(out / "frames.csv");
  EXPECT_LT(lines.size(), 3600u * 100u) << "the hour-long stream was stopped";
  EXPECT_EQ(read_file(out / "frames.csv").back(), '\n');
}

TEST(Executor, SummaryCountsPacketsPerNode) {
  auto run = run_yaml(two_sources_and_pair("[0, 1, 2, 3]", "[1, 3, 5]", ""));
  ASSERT_EQ(run.summary.nodes.size(), 4u);
  EXPECT_EQ(run.summary.nodes[0].packets_out, 4);
  EXPECT_EQ(run.summary.nodes[1].packets_out, 3);
  EXPECT_EQ(run.summary.nodes[2].packets_in, 7);
  EXPECT_EQ(run.summary.nodes[2].packets_out, 5);
  EXPECT_EQ(run.summary.nodes[3].packets_in, 5);
}

// The scheduler revisits only the nodes whose inputs, upstream bounds or running state changed. A
// node that waits only for an upstream bound, which rises without a packet ever arriving on that
// input (`total` emits nothing until it closes), must run as soon as the bound passes its set, not
// when the next packet comes: its queue then never holds more than one packet.
TEST(Executor, ANodeWaitingOnlyForAnUpstreamBoundRunsAsSoonAsItRises) {
  for (int threads : {1, 2}) {
    auto run = run_yaml(R"(
pipeline: bound_wake
nodes:
  a: {type: number_source, params: {times: [0, 1, 2, 3, 4]}}
  b: {type: number_source, params: {times: [0.5, 1.5, 2.5, 3.5, 4.5]}}
  sum: {type: total, inputs: {in: b.out}}
  pair: {type: pair, inputs: {a: a.out, b: sum.out}}
  sink: {type: jsonl_sink, inputs: {in: pair.out}, params: {path: "${out}/sets.jsonl"}}
)",
                        threads, "bound_wake" + std::to_string(threads));
    EXPECT_THAT(event_details(run.files["sets.jsonl"]),
                ElementsAre("0 1@0 -", "1 2@1 -", "2 3@2 -", "3 4@3 -", "4 5@4 -", "4.500000001 - 15@4.500000001"))
        << threads << " threads";
    if (threads == 1) {
      for (const auto& e : run.summary.edges)
        if (e.to == "pair.a") {
          EXPECT_EQ(e.max_queued, 1u) << "pair waited for a packet instead of the bound of 'sum'";
        }
    }
  }
}

// A node blocked by a full queue is revisited only when its consumer takes from that queue. Here
// `mid` blocks (pair holds two packets while it waits for `other` to pass t + 3 s) and so does
// `src` behind it: if taking from pair's queue did not wake `mid`, the run would stall.
TEST(Executor, AProducerBlockedByAFullQueueGoesOnWhenItsConsumerTakesFromIt) {
  for (int threads : {1, 2}) {
    auto run = run_yaml(R"(
pipeline: unblock
nodes:
  src: {type: number_source, params: {times: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]}}
  other: {type: number_source, params: {times: [0, 5, 10, 15]}}
  mid: {type: tee, inputs: {in: {from: src.out, queue: 1}}}
  pair:
    type: pair
    inputs: {a: {from: mid.out, queue: 2}, b: other.out}
    sync: {policy: nearest, tolerance: 3}
  sink: {type: jsonl_sink, inputs: {in: pair.out}, params: {path: "${out}/sets.jsonl"}}
)",
                        threads, "unblock" + std::to_string(threads));
    EXPECT_THAT(event_details(run.files["sets.jsonl"]), ElementsAre("0 1@0 1@0", "1 2@1 1@0", "2 3@2 1@0", "3 4@3 2@5", "4 5@4 2@5",
                                                                    "5 6@5 2@5", "6 7@6 2@5", "7 8@7 2@5", "8 9@8 3@10", "9 10@9 3@10"))
        << threads << " threads";
    int bounded = 0;
    for (const auto& e : run.summary.edges)
      if (e.capacity > 0) {
        EXPECT_LE(e.max_queued, e.capacity) << e.to;
        ++bounded;
      }
    EXPECT_GT(bounded, 0) << "no bounded queue was checked";
  }
}

}  // namespace
}  // namespace percept::testing
