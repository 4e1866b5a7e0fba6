#include "percept/runtime/executor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <thread>

namespace percept {

namespace {

struct Stream {
  std::string type;
  std::vector<std::pair<int, int>> consumers;  // (node, declared input index)
  Timestamp bound = kTimestampMin;             // nothing will be emitted before this
  bool closed = false;
  const MessageType* checked_type = nullptr;  // the payload type last found to match `type`
};

struct BackInput {
  int port = 0;
  int from_node = 0, from_port = 0;
  InputQueue input;
  Packet initial;
};

// A set of positions in the topological order, as bits: the scheduler finds the lowest or highest
// member in a few word operations instead of visiting every node.
class NodeSet {
 public:
  void reset(std::size_t size) { words_.assign((size + 63) / 64, 0); }
  void insert(int pos) { words_[static_cast<std::size_t>(pos) >> 6] |= bit(pos); }
  void erase(int pos) { words_[static_cast<std::size_t>(pos) >> 6] &= ~bit(pos); }
  // Removes and passes each member to `f` in increasing order, including members that `f` inserts
  // above the one it is given (a member inserted below it waits for the next call).
  template <class F>
  void drain_ascending(F&& f) {
    for (std::size_t w = 0; w < words_.size(); ++w)
      while (words_[w] != 0) {
        const int pos = static_cast<int>(w * 64) + std::countr_zero(words_[w]);
        words_[w] &= words_[w] - 1;
        f(pos);
      }
  }
  // The highest member at or below `pos`, or -1.
  int highest_at_or_below(int pos) const {
    if (pos < 0) return -1;
    std::size_t w = static_cast<std::size_t>(pos) >> 6;
    std::uint64_t word = words_[w] & (~std::uint64_t{0} >> (63 - (pos & 63)));
    while (word == 0) {
      if (w == 0) return -1;
      word = words_[--w];
    }
    return static_cast<int>(w * 64) + 63 - std::countl_zero(word);
  }

 private:
  static std::uint64_t bit(int pos) { return std::uint64_t{1} << (pos & 63); }
  std::vector<std::uint64_t> words_;
};

struct Emission {
  int port;
  Packet packet;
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
  bool failed = false;   // its process() threw: it is closed next, and the rest of the graph drains
  Timestamp lag = 0;
  Timestamp in_flight = kTimestampMax;
  Timestamp last_time = kTimestampMin;  // of the last set it processed (a source: its bound after the last step)
  std::optional<InputSet> pending;
  double progress = -1.0;
  NodeStats stats;
  bool source = false;
  int position = 0;                     // in the topological order
  bool ports_are_slots = false;         // every declared input is connected and none is a back-edge
  std::vector<int> blocking_producers;  // non-source producers on a bounded, blocking edge into this node
  // Reused from task to task (a node never runs twice at once), so that a hop allocates nothing here.
  std::vector<Emission> emissions;
  std::vector<std::pair<int, Timestamp>> advances;
  std::vector<Packet> spare_packets;
  std::vector<Timestamp> output_bounds;  // each output's bound when the current task began (earliest_stamp)
};

// Port names are a few characters long: a byte loop is cheaper than a call to memcmp.
bool same_name(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// Collects what one call of open(), process() or close() produces, in the node's own reusable
// buffers; they are emptied again when the context ends, so packets live no longer than the call's
// publication.
class TaskContext final : public Context {
 public:
  TaskContext(NodeRuntime& n, Timestamp t, std::vector<Packet> inputs, bool opening)
      : emissions(n.emissions), advances(n.advances), n_(n), timestamp_(t), inputs_(std::move(inputs)), opening_(opening) {
    emissions.clear();
    advances.clear();
    // Made under the executor's lock: the node may read it unlocked.
    n.output_bounds.resize(n.outputs.size());
    for (std::size_t i = 0; i < n.outputs.size(); ++i) n.output_bounds[i] = n.outputs[i].bound;
  }
  ~TaskContext() override {
    emissions.clear();
    advances.clear();
    inputs_.clear();
    if (inputs_.capacity() > n_.spare_packets.capacity()) n_.spare_packets.swap(inputs_);
  }
  TaskContext(const TaskContext&) = delete;
  TaskContext& operator=(const TaskContext&) = delete;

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
  Timestamp earliest_stamp(std::string_view port) const override {
    const auto i = static_cast<std::size_t>(output_index(port));
    Timestamp earliest = n_.output_bounds[i];
    for (const auto& e : emissions)
      if (static_cast<std::size_t>(e.port) == i) earliest = std::max(earliest, saturating_add(e.packet.timestamp(), 1));
    return earliest;
  }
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

  std::vector<Emission>& emissions;
  std::vector<std::pair<int, Timestamp>>& advances;
  bool stop_requested = false;
  double progress = -1.0;
  CloseReason reason = CloseReason::kEndOfStream;

 private:
  int input_index(std::string_view port) const {
    const auto& ins = n_.spec->contract().inputs();
    for (std::size_t i = 0; i < ins.size(); ++i)
      if (same_name(ins[i].name, port)) return static_cast<int>(i);
    throw std::logic_error(fmt::format("node '{}' ({}) read its undeclared input '{}'", n_.spec->name, n_.spec->contract().type(), port));
  }
  int output_index(std::string_view port) const {
    const auto& outs = n_.spec->contract().outputs();
    for (std::size_t i = 0; i < outs.size(); ++i)
      if (same_name(outs[i].name, port)) return static_cast<int>(i);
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

// A node's failure starts where the node is defined, as validation errors do (file:line:column: ).
std::string failed(const NodeRuntime& n, std::string_view phase, std::string_view what) {
  const SourceLocation& at = n.spec->where;
  const std::string where = at.line > 0 ? fmt::format("{}:{}:{}: ", at.file, at.line, at.column) : "";
  return fmt::format("{}{} failed in {}: {}", where, who(n), phase, what);
}

}  // namespace

struct Executor::State {
  const Graph& graph;
  const ExecutorOptions& options;
  const std::atomic<bool>& stop_requested;
  std::vector<NodeRuntime> nodes;
  std::vector<int> sources;  // in index order
  // The scheduler's work lists, by topological position, non-source nodes only. `stale_bounds`: nodes
  // whose output bounds may have to rise (an input, an upstream bound, the pending set or the task in
  // flight changed). `candidates`: nodes whose readiness may have changed since pick() last found
  // them not ready; every other open node is known not to be ready, which lets a hop cost O(1)
  // instead of a pass over the whole graph.
  NodeSet stale_bounds, candidates;
  int open_nodes = 0;
  std::mutex mutex;
  std::condition_variable changed;
  int running = 0;
  int waiting = 0;  // workers waiting for `changed`
  std::string error;
  Timestamp drain_until = kTimestampMin;  // after a failure: sources read packets up to this time
  bool interrupted = false;
  Timestamp stop_at = kTimestampMin;  // after a stop request: sources read packets up to this time
  bool aborted = false;               // the scheduler itself failed: every worker stops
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
      // build_graph refuses a named primary that is a back-edge; an unnamed one is the first forward input.
      int slot = sync.primary < static_cast<int>(n.slot_of_port.size()) ? n.slot_of_port[static_cast<std::size_t>(sync.primary)] : -1;
      sync.primary = slot < 0 ? 0 : slot;
      n.policy = make_sync_policy(sync);
    }
    for (std::size_t i = 0; i < g.nodes.size(); ++i)
      for (std::size_t p = 0; p < g.nodes[i].inputs.size(); ++p)
        if (const auto& edge = g.nodes[i].inputs[p])
          nodes[static_cast<std::size_t>(edge->from_node)].outputs[static_cast<std::size_t>(edge->from_port)].consumers.emplace_back(
              static_cast<int>(i), static_cast<int>(p));
    for (std::size_t pos = 0; pos < g.topological_order.size(); ++pos)
      nodes[static_cast<std::size_t>(g.topological_order[pos])].position = static_cast<int>(pos);
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      NodeRuntime& n = nodes[i];
      n.source = n.spec->contract().is_source();
      if (n.source) sources.push_back(static_cast<int>(i));
      n.ports_are_slots = n.backs.empty() && n.inputs.size() == n.spec->inputs.size();
      for (std::size_t p = 0; p < n.spec->inputs.size(); ++p) {
        const auto& edge = n.spec->inputs[p];
        if (!edge || n.capacity[p] == 0 || n.policy_of[p] != QueuePolicy::kBlock) continue;
        const int producer = edge->from_node;
        if (nodes[static_cast<std::size_t>(producer)].spec->contract().is_source()) continue;  // sources are checked on every pick
        if (std::find(n.blocking_producers.begin(), n.blocking_producers.end(), producer) == n.blocking_producers.end())
          n.blocking_producers.push_back(producer);
      }
    }
    stale_bounds.reset(nodes.size());
    candidates.reset(nodes.size());
  }

  // Before the first pick(): every open node's bounds and readiness are unknown.
  void begin() {
    for (auto& n : nodes) {
      if (n.phase != Phase::kOpen) continue;
      ++open_nodes;
      if (n.source) continue;
      stale_bounds.insert(n.position);
      candidates.insert(n.position);
    }
  }

  void mark_stale_bounds(int node) {
    const NodeRuntime& n = nodes[static_cast<std::size_t>(node)];
    if (!n.source) stale_bounds.insert(n.position);
  }
  void mark_candidate(int node) {
    const NodeRuntime& n = nodes[static_cast<std::size_t>(node)];
    if (!n.source) candidates.insert(n.position);
  }
  // A stream's bound rose, it closed or a packet was queued on it: its consumers' bounds (through
  // regular edges) and readiness (through any edge, back-edges included) may change.
  void stream_changed(const Stream& s) {
    for (auto [c, p] : s.consumers) {
      mark_candidate(c);
      if (nodes[static_cast<std::size_t>(c)].slot_of_port[static_cast<std::size_t>(p)] >= 0) mark_stale_bounds(c);
    }
  }
  // `n` consumed from its queues: the producers it blocked may go on.
  void consumed(const NodeRuntime& n) {
    for (int producer : n.blocking_producers) mark_candidate(producer);
  }

  const Stream& upstream(int node, int port) const { return nodes[static_cast<std::size_t>(node)].outputs[static_cast<std::size_t>(port)]; }
  static Timestamp complete_before(const Stream& s) { return s.closed ? kTimestampMax : s.bound; }

  // Tells consumers that nothing older than the node's earliest possible next output will come.
  void propagate_bounds(NodeRuntime& n) {
    if (n.source || n.phase != Phase::kOpen) return;
    Timestamp floor = n.in_flight;
    if (n.pending) floor = std::min(floor, n.pending->timestamp);
    for (std::size_t s = 0; s < n.inputs.size(); ++s) {
      const Stream& up = upstream(n.input_from[s].first, n.input_from[s].second);
      n.inputs[s].complete_before = complete_before(up);
      floor = std::min(floor, n.inputs[s].queue.empty() ? n.inputs[s].complete_before : n.inputs[s].queue.front().timestamp());
    }
    if (floor == kTimestampMax) return;  // about to close: close() may still emit
    const Timestamp bound = saturating_sub(floor, n.lag);
    for (auto& out : n.outputs)
      if (bound > out.bound) {
        out.bound = bound;
        stream_changed(out);
      }
  }

  // Brings every bound up to date, in topological order so that one visit per stale node suffices
  // (a bound that rises marks its consumers, which all come later in that order). Bounds only rise
  // and depend only on what marks a node stale, so this equals a pass over every node.
  void propagate_stale_bounds() {
    stale_bounds.drain_ascending(
        [this](int pos) { propagate_bounds(nodes[static_cast<std::size_t>(graph.topological_order[static_cast<std::size_t>(pos)])]); });
  }

  bool any_source_open() const {
    return std::any_of(sources.begin(), sources.end(), [&](int i) { return nodes[static_cast<std::size_t>(i)].phase == Phase::kOpen; });
  }

  // Where the furthest open source has got (kTimestampMin when none has emitted).
  Timestamp furthest_source_time() const {
    Timestamp furthest = kTimestampMin;
    for (int i : sources) {
      const NodeRuntime& n = nodes[static_cast<std::size_t>(i)];
      const Timestamp bound = source_bound(n);
      if (n.phase == Phase::kOpen && bound != kTimestampMax) furthest = std::max(furthest, bound);
    }
    return furthest;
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
  void hold_back_edges(NodeRuntime& n, Timestamp t, InputSet& out) {
    bool popped = false;
    for (auto& b : n.backs) {
      while (!b.input.queue.empty() && b.input.queue.front().timestamp() < t) {
        b.input.held = std::move(b.input.queue.front());
        b.input.queue.pop_front();
        popped = true;
      }
      out.packets[static_cast<std::size_t>(b.port)] = b.input.held.empty() ? b.initial : b.input.held;
    }
    if (popped) consumed(n);
  }

  // An input set with one (empty) packet per declared input, in the node's spare buffer if it has one.
  static void empty_set(NodeRuntime& n, InputSet& out) {
    out.packets.swap(n.spare_packets);
    out.packets.assign(n.spec->inputs.size(), Packet());
  }

  // Completes a pending input set with the back-edge values, or says it must wait.
  bool complete_back_edges(NodeRuntime& n, InputSet& out) {
    const Timestamp t = n.pending->timestamp;
    if (!back_edges_complete(n, t)) return false;
    out.timestamp = t;
    if (n.ports_are_slots) {
      out.packets = std::move(n.pending->packets);  // already one packet per declared input, in order
    } else {
      empty_set(n, out);
      for (std::size_t s = 0; s < n.inputs.size(); ++s)
        out.packets[static_cast<std::size_t>(n.input_port[s])] = std::move(n.pending->packets[s]);
      hold_back_edges(n, t, out);
    }
    n.pending.reset();  // execute() marks the node's bounds stale as it takes the set
    return true;
  }

  // A source's control inputs at its next output, or false while their producers may still send
  // something older than that.
  bool source_controls(NodeRuntime& n, InputSet& out) {
    const Timestamp bound = source_bound(n);
    out.timestamp = std::max<Timestamp>(bound, 0);  // what ctx.timestamp() tells a source
    empty_set(n, out);
    if (!back_edges_complete(n, bound)) return false;
    hold_back_edges(n, bound, out);
    const auto& declared = n.spec->contract().inputs();
    for (std::size_t p = 0; p < declared.size(); ++p)
      if (!n.spec->inputs[p] && declared[p].initial) out.packets[p] = declared[p].initial();  // an unconnected control
    return true;
  }

  // False when no sync policy can form a set or say it is exhausted: each forms sets only from queued
  // packets and is exhausted only once an input has ended (sync_policy.hpp). Spares the policy's
  // calls for the idle nodes that a bound change marked.
  static bool may_form_a_set(const NodeRuntime& n) {
    if (n.inputs.empty()) return true;
    for (const auto& in : n.inputs)
      if (!in.queue.empty() || in.complete_before == kTimestampMax) return true;
    return false;
  }

  Task pick() {
    propagate_stale_bounds();
    // Drain first (downstream nodes), then feed (sources, least advanced first). Only candidates can
    // be ready; the others were found not ready and nothing they depend on changed since. Each is
    // visited once, from the most downstream: a node marked above the one being looked at waits for
    // the next pick(), as it would in a pass over the whole order.
    for (int pos = candidates.highest_at_or_below(static_cast<int>(nodes.size()) - 1); pos >= 0;
         pos = candidates.highest_at_or_below(pos - 1)) {
      candidates.erase(pos);  // marked again by whatever can change what follows
      const int v = graph.topological_order[static_cast<std::size_t>(pos)];
      NodeRuntime& n = nodes[static_cast<std::size_t>(v)];
      if (n.running || n.phase != Phase::kOpen) continue;  // running: marked again when it ends
      if (n.failed) return Task{TaskKind::kClose, v, {}};
      if (!n.pending && !may_form_a_set(n)) continue;  // marked again when a packet arrives or an input ends
      if (blocked(n)) continue;                        // marked again when a consumer takes from its queue
      if (!n.pending) {
        n.pending = n.policy->next(n.inputs);
        if (n.pending) {
          mark_stale_bounds(v);
          consumed(n);
        }
      }
      // After a failure at drain_until, a node processes its sets up to that time and is closed at
      // its first later one (sets come in increasing time): a source that had run ahead is cut there.
      if (n.pending && !error.empty() && n.pending->timestamp > drain_until) {
        n.pending.reset();
        return Task{TaskKind::kClose, v, {}};
      }
      if (n.pending) {
        Task task{TaskKind::kProcess, v, {}};
        if (complete_back_edges(n, task.set)) return task;
        continue;  // marked again when a back-edge's producer advances
      }
      if (n.inputs.empty() || n.policy->exhausted(n.inputs)) return Task{TaskKind::kClose, v, {}};
    }
    // A close() failure on files lets the other streams run on (drain_until is unbounded): a stop still stops them.
    if (stop_requested.load() && !interrupted && (error.empty() || drain_until == kTimestampMax) && any_source_open()) {
      interrupted = true;
      stop_at = options.live ? kTimestampMin : furthest_source_time();
    }
    int best = -1;
    bool best_throttled = true;
    for (int i : sources) {
      NodeRuntime& n = nodes[static_cast<std::size_t>(i)];
      if (n.running || n.phase != Phase::kOpen) continue;
      // After a node failed, every source reads on to the time of the failure and no further, and
      // the graph drains: each output holds all that the data up to that time gives. When a run on
      // files is stopped, every source reads on to where the furthest one had got, so that all
      // streams end at one time (a device stops at once: it may never reach that time).
      if (n.stopped || (interrupted && source_bound(n) >= stop_at) || (!error.empty() && (n.failed || source_bound(n) > drain_until)))
        return Task{TaskKind::kClose, i, {}};
      if (blocked(n)) continue;
      if (!back_edges_complete(n, source_bound(n))) continue;  // its controls are not settled yet
      const bool throttled = source_throttled(n);
      if (best < 0 || (best_throttled && !throttled) ||
          (throttled == best_throttled && source_bound(n) < source_bound(nodes[static_cast<std::size_t>(best)]))) {
        best = i;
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

  bool finished() const { return open_nodes == 0; }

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
  // `now`: when the task ended.
  std::string publish(NodeRuntime& n, TaskContext& ctx, Timestamp set_origin, Timestamp now) {
    for (auto& e : ctx.emissions) {
      if (e.packet.origin() == kTimestampMin) e.packet = e.packet.with_origin(n.source || set_origin == kTimestampMin ? now : set_origin);
      Stream& out = n.outputs[static_cast<std::size_t>(e.port)];
      const std::string& port = n.spec->contract().outputs()[static_cast<std::size_t>(e.port)].name;
      if (e.packet.empty()) return fmt::format("{} emitted an empty packet on '{}'", who(n), port);
      if (&e.packet.type() != out.checked_type) {  // descriptors are static: one name comparison per type and stream
        if (out.type != kAnyType && e.packet.type().name != out.type)
          return fmt::format("{} emitted a {} on output '{}', which is declared as {}", who(n), e.packet.type().name, port, out.type);
        out.checked_type = &e.packet.type();
      }
      if (out.closed || e.packet.timestamp() < out.bound)
        return fmt::format(
            "{} emitted a packet stamped {} s on '{}' after promising nothing before {} s; outputs must be "
            "strictly increasing and no earlier than the input timestamp (less the lag set in open())",
            who(n), format_seconds(e.packet.timestamp()), port, format_seconds(out.bound));
      out.bound = e.packet.timestamp() == kTimestampMax ? kTimestampMax : e.packet.timestamp() + 1;
      for (std::size_t k = 0; k < out.consumers.size(); ++k) {
        const auto [c, p] = out.consumers[k];
        NodeRuntime& consumer = nodes[static_cast<std::size_t>(c)];
        std::deque<Packet>& queue = queue_of(c, p);
        EdgeStats& stats = consumer.edge_stats[static_cast<std::size_t>(p)];
        const std::size_t cap = consumer.capacity[static_cast<std::size_t>(p)];
        if (cap > 0 && consumer.policy_of[static_cast<std::size_t>(p)] == QueuePolicy::kDropOldest && queue.size() >= cap) {
          queue.pop_front();
          ++stats.drops;
        }
        if (k + 1 == out.consumers.size())
          queue.push_back(std::move(e.packet));  // the last consumer takes the emission's reference
        else
          queue.push_back(e.packet);
        stats.max_queued = std::max(stats.max_queued, queue.size());
      }
      stream_changed(out);
      ++n.stats.packets_out;
    }
    for (auto [port, next] : ctx.advances) {
      Stream& out = n.outputs[static_cast<std::size_t>(port)];
      if (next > out.bound) {
        out.bound = next;
        stream_changed(out);
      }
    }
    if (ctx.progress >= 0) n.progress = ctx.progress;
    if (ctx.stop_requested) n.stopped = true;
    return {};
  }

  double overall_progress() const {
    double p = 1.0;
    for (int i : sources) {
      const NodeRuntime& n = nodes[static_cast<std::size_t>(i)];
      p = std::min(p, n.phase == Phase::kClosed ? 1.0 : std::max(0.0, n.progress));
    }
    return sources.empty() ? 0.0 : p;
  }

  // Runs one task outside the lock; `lock` is held on entry and on return.
  void execute(Task task, std::unique_lock<std::mutex>& lock) {
    NodeRuntime& n = nodes[static_cast<std::size_t>(task.node)];
    n.running = true;
    ++running;
    if (task.kind == TaskKind::kProcess) {
      n.in_flight = task.set.timestamp;
      mark_stale_bounds(task.node);
    }
    std::int64_t packets_in = 0;
    Timestamp set_origin = kTimestampMin;
    for (const auto& p : task.set.packets) {
      if (p.empty()) continue;
      ++packets_in;
      if (p.origin() != kTimestampMin && (set_origin == kTimestampMin || p.origin() < set_origin)) set_origin = p.origin();
    }
    TaskContext ctx(n, task.set.timestamp, std::move(task.set.packets), false);
    if (interrupted) ctx.reason = CloseReason::kStopped;
    if (!error.empty()) ctx.reason = CloseReason::kFailed;
    lock.unlock();
    std::string failure;
    const auto started = std::chrono::steady_clock::now();
    try {
      if (task.kind == TaskKind::kClose)
        n.node->close(ctx);
      else
        n.node->process(ctx);
    } catch (const std::exception& e) {
      failure = failed(n, task.kind == TaskKind::kClose ? "close()" : "process()", e.what());
    }
    const auto ended = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(ended - started).count();
    // The task's end for latencies and the origin of new packets: one clock read serves both.
    Timestamp now = std::chrono::duration_cast<std::chrono::nanoseconds>(ended.time_since_epoch()).count();
    if (options.rate > 0 && task.kind == TaskKind::kSourceStep && failure.empty()) {
      // Paced replay: a packet stamped t leaves t / rate after the start of the run.
      Timestamp latest = kTimestampMin;
      for (const auto& e : ctx.emissions) latest = std::max(latest, e.packet.timestamp());
      if (latest != kTimestampMin) {
        std::this_thread::sleep_until(start + std::chrono::nanoseconds(static_cast<Timestamp>(static_cast<double>(latest) / options.rate)));
        now = steady_now_ns();  // the packets leave now, not when process() returned
      }
    }
    lock.lock();
    if (set_origin != kTimestampMin) {
      const double latency = static_cast<double>(now - set_origin) * 1e-9;
      ++n.stats.latency_samples;
      n.stats.latency_total_seconds += latency;
      n.stats.latency_max_seconds = std::max(n.stats.latency_max_seconds, latency);
    }
    n.running = false;
    --running;
    n.in_flight = kTimestampMax;
    mark_stale_bounds(task.node);
    mark_candidate(task.node);
    if (task.kind != TaskKind::kClose) {
      ++n.stats.calls;
      n.stats.packets_in += packets_in;
      n.stats.total_seconds += seconds;
      n.stats.max_seconds = std::max(n.stats.max_seconds, seconds);
    }
    if (failure.empty()) failure = publish(n, ctx, set_origin, now);
    if (task.kind == TaskKind::kSourceStep) n.last_time = source_bound(n);
    if (task.kind == TaskKind::kProcess) n.last_time = task.set.timestamp;
    if (!failure.empty() && task.kind != TaskKind::kClose) {
      n.failed = true;
      if (error.empty()) drain_until = n.last_time;
    }
    // A node that fails in close() has had all of its input: on files the other streams run to their
    // end, so that what they write does not depend on when the close came; a live run stops at the
    // failing node's last time, since its devices never end.
    if (!failure.empty() && task.kind == TaskKind::kClose && error.empty()) drain_until = options.live ? n.last_time : kTimestampMax;
    if (task.kind == TaskKind::kClose) {
      n.phase = Phase::kClosed;
      --open_nodes;
      for (auto& out : n.outputs) {
        out.closed = true;
        out.bound = kTimestampMax;
        stream_changed(out);
      }
    }
    if (!failure.empty() && error.empty()) error = failure;
    if (options.on_progress && n.source) options.on_progress(overall_progress());
  }

  void worker() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      if (finished() || aborted) break;
      Task task;
      try {
        task = pick();
      } catch (const std::exception& e) {
        // A scheduling fault (a policy asked for a set it cannot form): no thread may end by an
        // exception, which would terminate the process with every sink unflushed. run() closes the
        // nodes still open.
        if (error.empty()) error = fmt::format("the scheduler failed: {}", e.what());
        aborted = true;
        break;
      }
      if (task.kind == TaskKind::kNone) {
        if (running == 0) {
          if (error.empty()) error = stall_report();
          break;
        }
        ++waiting;
        changed.wait(lock);
        --waiting;
        continue;
      }
      execute(std::move(task), lock);
      if (waiting > 0) changed.notify_all();  // `waiting` is read under the lock that wait() releases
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
  bool in_open = false;
  for (int v : graph_.topological_order) {
    NodeRuntime& n = state.nodes[static_cast<std::size_t>(v)];
    try {
      n.node = n.spec->factory->create();
      TaskContext ctx(n, 0, {}, true);
      n.node->open(ctx);
      n.phase = Phase::kOpen;
    } catch (const NodeError& e) {  // the node refused its parameters, file or device (ctx.fail)
      error = failed(n, "open()", e.what());
      in_open = true;
      break;
    } catch (const std::exception& e) {  // anything else (memory, a bug) is a failure like any other
      error = failed(n, "open()", e.what());
      break;
    }
  }
  if (error.empty()) {
    state.begin();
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
      if (error.empty()) error = failed(n, "close()", e.what());
    }
    n.phase = Phase::kClosed;
  }
  if (!error.empty()) throw RunError(error, in_open);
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
