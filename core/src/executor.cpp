#include "percept/runtime/executor.hpp"

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

namespace percept {

namespace {

Timestamp saturating_sub(Timestamp a, Timestamp b) { return a < kTimestampMin + b ? kTimestampMin : a - b; }

struct Stream {
  std::string type;
  std::vector<std::pair<int, int>> consumers;  // (node, declared input index)
  Timestamp bound = kTimestampMin;             // nothing will be emitted before this
  bool closed = false;
};

struct BackInput {
  int port = 0;
  int from_node = 0, from_port = 0;
  InputQueue input;
  Packet initial;
};

enum class Phase { kNew, kOpen, kClosed };
enum class TaskKind { kNone, kProcess, kSourceStep, kClose };

struct NodeRuntime {
  const GraphNode* spec = nullptr;
  std::unique_ptr<Node> node;
  std::unique_ptr<SyncPolicy> policy;
  std::vector<InputQueue> inputs;               // the connected inputs that are not back-edges
  std::vector<int> input_port;                  // their declared input index
  std::vector<std::pair<int, int>> input_from;  // their producer (node, output)
  std::vector<BackInput> backs;
  std::vector<int> slot_of_port;       // declared input index -> index in inputs (or -1)
  std::vector<int> back_of_port;       // declared input index -> index in backs (or -1)
  std::vector<std::size_t> capacity;   // per declared input; 0: unbounded
  std::vector<QueuePolicy> policy_of;  // per declared input
  std::vector<EdgeStats> edge_stats;   // per declared input
  std::vector<Stream> outputs;
  Phase phase = Phase::kNew;
  bool running = false;
  bool stopped = false;  // a source said stop(), or the run was interrupted
  Timestamp lag = 0;
  Timestamp in_flight = kTimestampMax;
  std::optional<InputSet> pending;
  double progress = -1.0;
  NodeStats stats;
  bool is_source() const { return spec->contract().is_source(); }
};

struct Emission {
  int port;
  Packet packet;
};

class TaskContext final : public Context {
 public:
  TaskContext(NodeRuntime& n, Timestamp t, std::vector<Packet> inputs, bool opening)
      : n_(n), timestamp_(t), inputs_(std::move(inputs)), opening_(opening) {}

  const std::string& node_name() const override { return n_.spec->name; }
  const Parameters& params() const override { return n_.spec->params; }
  Timestamp timestamp() const override { return timestamp_; }
  const Packet& input(std::string_view port) const override {
    int i = input_index(port);
    return static_cast<std::size_t>(i) < inputs_.size() ? inputs_[static_cast<std::size_t>(i)] : empty_;
  }
  bool connected(std::string_view port) const override { return n_.spec->inputs[static_cast<std::size_t>(input_index(port))].has_value(); }
  void emit(std::string_view port, Packet packet) override { emissions.push_back(Emission{output_index(port), std::move(packet)}); }
  void advance_bound(std::string_view port, Timestamp next) override { advances.emplace_back(output_index(port), next); }
  void set_output_lag(Timestamp lag) override {
    if (!opening_) throw std::logic_error("set_output_lag() may only be called in open()");
    if (lag < 0) throw std::logic_error("set_output_lag() takes a lag >= 0");
    n_.lag = lag;
  }
  void stop() override { stop_requested = true; }
  void set_progress(double fraction) override { progress = fraction; }
  CloseReason close_reason() const override { return reason; }
  void warn(std::string_view message) override {
    fmt::print(stderr, "warning: node '{}' ({}): {}\n", n_.spec->name, n_.spec->contract().type(), message);
  }

  std::vector<Emission> emissions;
  std::vector<std::pair<int, Timestamp>> advances;
  bool stop_requested = false;
  double progress = -1.0;
  CloseReason reason = CloseReason::kEndOfStream;

 private:
  int input_index(std::string_view port) const {
    const auto& ins = n_.spec->contract().inputs();
    for (std::size_t i = 0; i < ins.size(); ++i)
      if (ins[i].name == port) return static_cast<int>(i);
    throw std::logic_error(fmt::format("node '{}' ({}) read its undeclared input '{}'", n_.spec->name, n_.spec->contract().type(), port));
  }
  int output_index(std::string_view port) const {
    const auto& outs = n_.spec->contract().outputs();
    for (std::size_t i = 0; i < outs.size(); ++i)
      if (outs[i].name == port) return static_cast<int>(i);
    throw std::logic_error(
        fmt::format("node '{}' ({}) emitted on its undeclared output '{}'", n_.spec->name, n_.spec->contract().type(), port));
  }

  NodeRuntime& n_;
  Timestamp timestamp_;
  std::vector<Packet> inputs_;
  bool opening_;
  Packet empty_;
};

struct Task {
  TaskKind kind = TaskKind::kNone;
  int node = -1;
  InputSet set;
};

Timestamp steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string who(const NodeRuntime& n) { return fmt::format("node '{}' ({})", n.spec->name, n.spec->contract().type()); }

}  // namespace

struct Executor::State {
  const Graph& graph;
  const ExecutorOptions& options;
  const std::atomic<bool>& stop_requested;
  std::vector<NodeRuntime> nodes;
  std::mutex mutex;
  std::condition_variable changed;
  int running = 0;
  std::string error;
  bool interrupted = false;
  const std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();

  State(const Graph& g, const ExecutorOptions& o, const std::atomic<bool>& stop) : graph(g), options(o), stop_requested(stop) {
    nodes.resize(g.nodes.size());
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      NodeRuntime& n = nodes[i];
      const GraphNode& spec = g.nodes[i];
      n.spec = &spec;
      n.stats.name = spec.name;
      n.stats.type = spec.contract().type();
      n.outputs.resize(spec.output_types.size());
      for (std::size_t o = 0; o < spec.output_types.size(); ++o) n.outputs[o].type = spec.output_types[o];
      n.slot_of_port.assign(spec.inputs.size(), -1);
      n.back_of_port.assign(spec.inputs.size(), -1);
      n.capacity.assign(spec.inputs.size(), 0);
      n.policy_of.assign(spec.inputs.size(), QueuePolicy::kBlock);
      n.edge_stats.resize(spec.inputs.size());
      for (std::size_t p = 0; p < spec.inputs.size(); ++p) {
        const auto& edge = spec.inputs[p];
        if (!edge) continue;
        n.capacity[p] = edge->capacity != 0 ? edge->capacity : (o.live ? o.live_queue_capacity : 0);
        n.policy_of[p] = edge->policy;
        EdgeStats& es = n.edge_stats[p];
        const GraphNode& producer = g.nodes[static_cast<std::size_t>(edge->from_node)];
        es.from = producer.name + "." + producer.contract().outputs()[static_cast<std::size_t>(edge->from_port)].name;
        es.to = spec.name + "." + spec.contract().inputs()[p].name;
        es.capacity = n.capacity[p];
        es.policy = edge->policy == QueuePolicy::kDropOldest ? "drop_oldest" : "block";
        if (edge->back_edge) {
          BackInput b;
          b.port = static_cast<int>(p);
          b.from_node = edge->from_node;
          b.from_port = edge->from_port;
          if (const auto& init = spec.contract().inputs()[p].initial) b.initial = init();
          n.back_of_port[p] = static_cast<int>(n.backs.size());
          n.backs.push_back(std::move(b));
        } else {
          n.slot_of_port[p] = static_cast<int>(n.inputs.size());
          n.inputs.emplace_back();
          n.input_port.push_back(static_cast<int>(p));
          n.input_from.emplace_back(edge->from_node, edge->from_port);
        }
      }
      SyncSpec sync = spec.sync;
      // The primary names a declared input; the policy indexes the connected, non-back-edge ones.
      int slot = sync.primary < static_cast<int>(n.slot_of_port.size()) ? n.slot_of_port[static_cast<std::size_t>(sync.primary)] : -1;
      sync.primary = slot < 0 ? 0 : slot;
      n.policy = make_sync_policy(sync);
    }
    for (std::size_t i = 0; i < g.nodes.size(); ++i)
      for (std::size_t p = 0; p < g.nodes[i].inputs.size(); ++p)
        if (const auto& edge = g.nodes[i].inputs[p])
          nodes[static_cast<std::size_t>(edge->from_node)].outputs[static_cast<std::size_t>(edge->from_port)].consumers.emplace_back(
              static_cast<int>(i), static_cast<int>(p));
  }

  const Stream& upstream(int node, int port) const { return nodes[static_cast<std::size_t>(node)].outputs[static_cast<std::size_t>(port)]; }
  static Timestamp complete_before(const Stream& s) { return s.closed ? kTimestampMax : s.bound; }

  // Tells consumers that nothing older than each node's earliest possible next output will come.
  void propagate_bounds() {
    for (int v : graph.topological_order) {
      NodeRuntime& n = nodes[static_cast<std::size_t>(v)];
      if (n.is_source() || n.phase != Phase::kOpen) continue;
      Timestamp floor = n.in_flight;
      if (n.pending) floor = std::min(floor, n.pending->timestamp);
      for (std::size_t s = 0; s < n.inputs.size(); ++s) {
        const Stream& up = upstream(n.input_from[s].first, n.input_from[s].second);
        n.inputs[s].complete_before = complete_before(up);
        floor = std::min(floor, n.inputs[s].queue.empty() ? n.inputs[s].complete_before : n.inputs[s].queue.front().timestamp());
      }
      if (floor == kTimestampMax) continue;  // about to close: close() may still emit
      const Timestamp bound = saturating_sub(floor, n.lag);
      for (auto& out : n.outputs) out.bound = std::max(out.bound, bound);
    }
  }

  // The earliest timestamp a source may still emit.
  static Timestamp source_bound(const NodeRuntime& n) {
    if (n.outputs.empty()) return kTimestampMin;
    Timestamp bound = kTimestampMax;
    for (const auto& out : n.outputs) bound = std::min(bound, out.bound);
    return bound;
  }

  std::deque<Packet>& queue_of(int node, int port) {
    NodeRuntime& consumer = nodes[static_cast<std::size_t>(node)];
    const int slot = consumer.slot_of_port[static_cast<std::size_t>(port)];
    if (slot >= 0) return consumer.inputs[static_cast<std::size_t>(slot)].queue;
    return consumer.backs[static_cast<std::size_t>(consumer.back_of_port[static_cast<std::size_t>(port)])].input.queue;
  }

  bool full_blocking_queue(int node, int port) {
    const NodeRuntime& consumer = nodes[static_cast<std::size_t>(node)];
    const std::size_t cap = consumer.capacity[static_cast<std::size_t>(port)];
    return cap > 0 && consumer.policy_of[static_cast<std::size_t>(port)] == QueuePolicy::kBlock && queue_of(node, port).size() >= cap;
  }

  // A producer waits while one of its bounded, blocking consumer queues is full.
  bool blocked(const NodeRuntime& n) {
    for (const auto& out : n.outputs)
      for (auto [c, p] : out.consumers)
        if (full_blocking_queue(c, p)) return true;
    return false;
  }

  // Unbounded edges of a file run: a source far ahead of its consumers waits, unless nothing else can run.
  bool source_throttled(const NodeRuntime& n) {
    for (const auto& out : n.outputs)
      for (auto [c, p] : out.consumers)
        if (nodes[static_cast<std::size_t>(c)].capacity[static_cast<std::size_t>(p)] == 0 &&
            queue_of(c, p).size() >= options.source_queue_limit)
          return true;
    return false;
  }

  bool back_edges_complete(const NodeRuntime& n, Timestamp t) const {
    for (const auto& b : n.backs)
      if (complete_before(upstream(b.from_node, b.from_port)) < t) return false;
    return true;
  }

  // Fills the back-edge ports of `out` with their latest values strictly before `t` (zero-order hold).
  static void hold_back_edges(NodeRuntime& n, Timestamp t, InputSet& out) {
    for (auto& b : n.backs) {
      while (!b.input.queue.empty() && b.input.queue.front().timestamp() < t) {
        b.input.held = std::move(b.input.queue.front());
        b.input.queue.pop_front();
      }
      out.packets[static_cast<std::size_t>(b.port)] = b.input.held.empty() ? b.initial : b.input.held;
    }
  }

  // Completes a pending input set with the back-edge values, or says it must wait.
  bool complete_back_edges(NodeRuntime& n, InputSet& out) {
    const Timestamp t = n.pending->timestamp;
    if (!back_edges_complete(n, t)) return false;
    out.timestamp = t;
    out.packets.assign(n.spec->inputs.size(), Packet());
    for (std::size_t s = 0; s < n.inputs.size(); ++s)
      out.packets[static_cast<std::size_t>(n.input_port[s])] = std::move(n.pending->packets[s]);
    hold_back_edges(n, t, out);
    n.pending.reset();
    return true;
  }

  // A source's control inputs at its next output, or false while their producers may still send
  // something older than that.
  bool source_controls(NodeRuntime& n, InputSet& out) {
    const Timestamp bound = source_bound(n);
    out.timestamp = std::max<Timestamp>(bound, 0);  // what ctx.timestamp() tells a source
    out.packets.assign(n.spec->inputs.size(), Packet());
    if (!back_edges_complete(n, bound)) return false;
    hold_back_edges(n, bound, out);
    const auto& declared = n.spec->contract().inputs();
    for (std::size_t p = 0; p < declared.size(); ++p)
      if (!n.spec->inputs[p] && declared[p].initial) out.packets[p] = declared[p].initial();  // an unconnected control
    return true;
  }

  Task pick() {
    propagate_bounds();
    // Drain first (downstream nodes), then feed (sources, least advanced first).
    for (auto it = graph.topological_order.rbegin(); it != graph.topological_order.rend(); ++it) {
      NodeRuntime& n = nodes[static_cast<std::size_t>(*it)];
      if (n.running || n.phase != Phase::kOpen || n.is_source()) continue;
      if (!error.empty()) continue;
      if (blocked(n)) continue;
      if (!n.pending) n.pending = n.policy->next(n.inputs);
      if (n.pending) {
        Task task{TaskKind::kProcess, *it, {}};
        if (complete_back_edges(n, task.set)) return task;
        continue;
      }
      if (n.policy->exhausted(n.inputs) || n.inputs.empty()) return Task{TaskKind::kClose, *it, {}};
    }
    if (!error.empty()) return {};
    int best = -1;
    bool best_throttled = true;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      NodeRuntime& n = nodes[i];
      if (n.running || n.phase != Phase::kOpen || !n.is_source()) continue;
      if (n.stopped || stop_requested.load()) {
        if (!n.stopped) interrupted = true;
        return Task{TaskKind::kClose, static_cast<int>(i), {}};
      }
      if (blocked(n)) continue;
      if (!back_edges_complete(n, source_bound(n))) continue;  // its controls are not settled yet
      const bool throttled = source_throttled(n);
      if (best < 0 || (best_throttled && !throttled) ||
          (throttled == best_throttled && source_bound(n) < source_bound(nodes[static_cast<std::size_t>(best)]))) {
        best = static_cast<int>(i);
        best_throttled = throttled;
      }
    }
    if (best >= 0 && (!best_throttled || running == 0)) {
      Task task{TaskKind::kSourceStep, best, {}};
      source_controls(nodes[static_cast<std::size_t>(best)], task.set);
      return task;
    }
    return {};
  }

  bool finished() const {
    for (const auto& n : nodes)
      if (n.phase == Phase::kOpen) return false;
    return true;
  }

  std::string stall_report() {
    std::string waiting, full;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const NodeRuntime& n = nodes[i];
      if (n.phase == Phase::kOpen) waiting += (waiting.empty() ? "" : ", ") + ("'" + n.spec->name + "'");
      for (std::size_t p = 0; p < n.capacity.size(); ++p)
        if (n.spec->inputs[p] && full_blocking_queue(static_cast<int>(i), static_cast<int>(p)))
          full += (full.empty() ? "" : ", ") + ("'" + n.edge_stats[p].from + " -> " + n.edge_stats[p].to + "'");
    }
    if (!full.empty())
      return fmt::format(
          "the graph stalled: nodes {} wait, and these blocking queues are full: {}; give them a larger `queue:` "
          "or `policy: drop_oldest`",
          waiting, full);
    return fmt::format(
        "the graph stalled: nodes {} wait for inputs that can never complete. A back-edge needs every node "
        "on its cycle to propagate timestamps (an output lag on the cycle prevents that)",
        waiting);
  }

  // Applies what a task produced; returns an error message or empty.
  std::string publish(NodeRuntime& n, TaskContext& ctx, Timestamp set_origin) {
    const Timestamp now = steady_now_ns();
    for (auto& e : ctx.emissions) {
      if (e.packet.origin() == kTimestampMin)
        e.packet = e.packet.with_origin(n.is_source() || set_origin == kTimestampMin ? now : set_origin);
      Stream& out = n.outputs[static_cast<std::size_t>(e.port)];
      const std::string& port = n.spec->contract().outputs()[static_cast<std::size_t>(e.port)].name;
      if (e.packet.empty()) return fmt::format("{} emitted an empty packet on '{}'", who(n), port);
      if (out.type != kAnyType && e.packet.type().name != out.type)
        return fmt::format("{} emitted a {} on output '{}', which is declared as {}", who(n), e.packet.type().name, port, out.type);
      if (out.closed || e.packet.timestamp() < out.bound)
        return fmt::format(
            "{} emitted a packet stamped {} s on '{}' after promising nothing before {} s; outputs must be "
            "strictly increasing and no earlier than the input timestamp (less the lag set in open())",
            who(n), format_seconds(e.packet.timestamp()), port, format_seconds(out.bound));
      out.bound = e.packet.timestamp() == kTimestampMax ? kTimestampMax : e.packet.timestamp() + 1;
      for (auto [c, p] : out.consumers) {
        NodeRuntime& consumer = nodes[static_cast<std::size_t>(c)];
        std::deque<Packet>& queue = queue_of(c, p);
        EdgeStats& stats = consumer.edge_stats[static_cast<std::size_t>(p)];
        const std::size_t cap = consumer.capacity[static_cast<std::size_t>(p)];
        if (cap > 0 && consumer.policy_of[static_cast<std::size_t>(p)] == QueuePolicy::kDropOldest && queue.size() >= cap) {
          queue.pop_front();
          ++stats.drops;
        }
        queue.push_back(e.packet);
        stats.max_queued = std::max(stats.max_queued, queue.size());
      }
      ++n.stats.packets_out;
    }
    for (auto [port, next] : ctx.advances) {
      Stream& out = n.outputs[static_cast<std::size_t>(port)];
      out.bound = std::max(out.bound, next);
    }
    if (ctx.progress >= 0) n.progress = ctx.progress;
    if (ctx.stop_requested) n.stopped = true;
    return {};
  }

  double overall_progress() const {
    double p = 1.0;
    bool any = false;
    for (const auto& n : nodes)
      if (n.is_source()) {
        any = true;
        p = std::min(p, n.phase == Phase::kClosed ? 1.0 : std::max(0.0, n.progress));
      }
    return any ? p : 0.0;
  }

  // Runs one task outside the lock; `lock` is held on entry and on return.
  void execute(Task task, std::unique_lock<std::mutex>& lock) {
    NodeRuntime& n = nodes[static_cast<std::size_t>(task.node)];
    n.running = true;
    ++running;
    if (task.kind == TaskKind::kProcess) n.in_flight = task.set.timestamp;
    std::int64_t packets_in = 0;
    Timestamp set_origin = kTimestampMin;
    for (const auto& p : task.set.packets) {
      if (p.empty()) continue;
      ++packets_in;
      if (p.origin() != kTimestampMin && (set_origin == kTimestampMin || p.origin() < set_origin)) set_origin = p.origin();
    }
    TaskContext ctx(n, task.set.timestamp, std::move(task.set.packets), false);
    if (interrupted) ctx.reason = CloseReason::kStopped;
    lock.unlock();
    std::string failure;
    const auto started = std::chrono::steady_clock::now();
    try {
      if (task.kind == TaskKind::kClose)
        n.node->close(ctx);
      else
        n.node->process(ctx);
    } catch (const std::exception& e) {
      failure = fmt::format("{} failed in {}: {}", who(n), task.kind == TaskKind::kClose ? "close()" : "process()", e.what());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (options.rate > 0 && task.kind == TaskKind::kSourceStep && failure.empty()) {
      // Paced replay: a packet stamped t leaves t / rate after the start of the run.
      Timestamp latest = kTimestampMin;
      for (const auto& e : ctx.emissions) latest = std::max(latest, e.packet.timestamp());
      if (latest != kTimestampMin)
        std::this_thread::sleep_until(start + std::chrono::nanoseconds(static_cast<Timestamp>(static_cast<double>(latest) / options.rate)));
    }
    lock.lock();
    if (set_origin != kTimestampMin) {
      const double latency = static_cast<double>(steady_now_ns() - set_origin) * 1e-9;
      ++n.stats.latency_samples;
      n.stats.latency_total_seconds += latency;
      n.stats.latency_max_seconds = std::max(n.stats.latency_max_seconds, latency);
    }
    n.running = false;
    --running;
    n.in_flight = kTimestampMax;
    if (task.kind != TaskKind::kClose) {
      ++n.stats.calls;
      n.stats.packets_in += packets_in;
      n.stats.total_seconds += seconds;
      n.stats.max_seconds = std::max(n.stats.max_seconds, seconds);
    }
    if (failure.empty()) failure = publish(n, ctx, set_origin);
    if (task.kind == TaskKind::kClose) {
      n.phase = Phase::kClosed;
      for (auto& out : n.outputs) {
        out.closed = true;
        out.bound = kTimestampMax;
      }
    }
    if (!failure.empty() && error.empty()) error = failure;
    if (options.on_progress && n.is_source()) options.on_progress(overall_progress());
  }

  void worker() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      if (finished() || (!error.empty() && running == 0)) break;
      Task task = pick();
      if (task.kind == TaskKind::kNone) {
        if (running == 0) {
          if (error.empty()) error = stall_report();
          break;
        }
        changed.wait(lock);
        continue;
      }
      execute(std::move(task), lock);
      changed.notify_all();
    }
    changed.notify_all();
  }
};

Executor::Executor(const Graph& graph, ExecutorOptions options) : graph_(graph), options_(std::move(options)) {}
Executor::~Executor() = default;

RunSummary Executor::run() {
  const auto start = std::chrono::steady_clock::now();
  State state(graph_, options_, stop_requested_);
  std::string error;
  for (int v : graph_.topological_order) {
    NodeRuntime& n = state.nodes[static_cast<std::size_t>(v)];
    try {
      n.node = n.spec->factory->create();
      TaskContext ctx(n, 0, {}, true);
      n.node->open(ctx);
      n.phase = Phase::kOpen;
    } catch (const std::exception& e) {
      error = fmt::format("{} failed in open(): {}", who(n), e.what());
      break;
    }
  }
  if (error.empty()) {
    const int threads = std::max(1, options_.threads);
    std::vector<std::thread> pool;
    for (int i = 1; i < threads; ++i) pool.emplace_back([&] { state.worker(); });
    state.worker();
    for (auto& t : pool) t.join();
    error = state.error;
  }
  // Close what is still open so that every sink flushes what it has, even after a failure.
  for (int v : state.graph.topological_order) {
    NodeRuntime& n = state.nodes[static_cast<std::size_t>(v)];
    if (n.phase != Phase::kOpen) continue;
    TaskContext ctx(n, 0, {}, false);
    ctx.reason = error.empty() ? CloseReason::kStopped : CloseReason::kFailed;
    try {
      n.node->close(ctx);
    } catch (const std::exception& e) {
      if (error.empty()) error = fmt::format("{} failed in close(): {}", who(n), e.what());
    }
    n.phase = Phase::kClosed;
  }
  if (!error.empty()) throw RunError(error);
  RunSummary summary;
  for (const auto& n : state.nodes) {
    summary.nodes.push_back(n.stats);
    for (std::size_t p = 0; p < n.edge_stats.size(); ++p)
      if (n.spec->inputs[p]) summary.edges.push_back(n.edge_stats[p]);
  }
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.interrupted = state.interrupted;
  return summary;
}

}  // namespace percept
