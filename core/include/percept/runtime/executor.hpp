// Runs a graph on files, deterministically: every node sees the same input sets in the same order
// whatever the number of threads, because an input set is formed only from inputs known to be
// complete up to its timestamp (timestamp bounds), never from what happens to have arrived.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "percept/runtime/graph.hpp"

namespace percept {

struct NodeStats {
  std::string name;
  std::string type;
  std::int64_t packets_in = 0;
  std::int64_t packets_out = 0;
  std::int64_t calls = 0;
  double total_seconds = 0.0;
  double max_seconds = 0.0;
  // From the emission of the source packets an input set derives from to the end of its process():
  // at a sink, the end-to-end latency.
  std::int64_t latency_samples = 0;
  double latency_total_seconds = 0.0;
  double latency_max_seconds = 0.0;
};

struct EdgeStats {
  std::string from;          // node.port
  std::string to;            // node.port
  std::size_t capacity = 0;  // 0: unbounded
  std::string policy;
  std::int64_t drops = 0;
  std::size_t max_queued = 0;
};

struct RunSummary {
  std::vector<NodeStats> nodes;  // in graph order
  std::vector<EdgeStats> edges;
  double wall_seconds = 0.0;
  bool interrupted = false;
};

struct ExecutorOptions {
  int threads = 1;
  // A source whose consumers already hold this many packets waits (unless nothing else can run).
  std::size_t source_queue_limit = 64;
  // Live runs (devices): every edge without its own capacity gets this one.
  bool live = false;
  std::size_t live_queue_capacity = 32;
  // > 0: sources are paced so that a packet stamped t is released at t / rate after the start
  // (1 = real time, 2 = twice as fast); 0: as fast as possible.
  double rate = 0.0;
  std::function<void(double fraction)> on_progress;  // called from the scheduler, throttled by caller
};

// A failure while running: names the node and what went wrong. Outputs written so far are closed.
class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what, bool in_open = false) : std::runtime_error(what), in_open_(in_open) {}
  // A node's open() failed, so nothing ran: a configuration the checks before the run could not
  // see (a file that is no audio, a device that is not there), not a failure while running.
  bool in_open() const { return in_open_; }

 private:
  bool in_open_ = false;
};

class Executor {
 public:
  Executor(const Graph& graph, ExecutorOptions options);
  ~Executor();
  // Opens every node, runs until every stream has ended, closes every node.
  RunSummary run();
  // Asks the sources to stop (SIGINT): on files every source reads on to where the furthest one had
  // got (live: stops at once), queued packets drain and every node closes. Signal-safe.
  void request_stop() { stop_requested_.store(true); }

 private:
  struct State;
  const Graph& graph_;
  ExecutorOptions options_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace percept
