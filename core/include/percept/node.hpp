// The node contract: everything a plugin author needs, in one header.
//
// A node is a small class that declares its contract as data and keeps its algorithm in process():
//
//   // Passes at most one packet per `period` seconds (plugins/io/throttle.cpp).
//   class Throttle final : public Node {
//    public:
//     static constexpr Input<AnyMessage> kIn{"in", "packets to thin out"};
//     static constexpr Output<AnyMessage> kOut{"out", "the packets that were let through"};
//     static NodeContract contract() {
//       return NodeContract("throttle", "passes at most one packet per period")
//           .input(kIn)
//           .output(kOut, kIn)   // the output carries whatever type the input carries
//           .param(ParamSpec::real("period", "minimum time between packets let through")
//                      .defaults_to(1.0).greater_than(0).in_unit("s"));
//     }
//     void open(Context& ctx) override { period_ = seconds_to_ns(ctx.param<double>("period")); }
//     void process(Context& ctx) override {
//       const Packet& p = ctx.input(kIn);
//       if (passed_any_ && p.timestamp() - last_ < period_) return;
//       ctx.emit(kOut, p);
//       last_ = p.timestamp();
//       passed_any_ = true;
//     }
//    private:
//     Timestamp period_ = 0, last_ = 0;
//     bool passed_any_ = false;
//   };
//   PERCEPT_REGISTER_NODE(Throttle);
//
// Lifecycle. The runtime builds the node with its default constructor, then calls
//   open(ctx)       once, parameters validated and available; open files and devices here;
//   process(ctx)    once per input set, in strictly increasing timestamp order;
//   close(ctx)      once, after every input has ended (or the run stops): flush and close here.
// close() is called even when the run fails after open() succeeded, so files stay valid. When a
// node fails (ctx.fail() or an exception from process()), it is closed, the sources read on to the
// time of the failure, and the other nodes process their input sets up to that time before they are
// closed (close_reason() kFailed), so a sink holds everything the data before the failure gives.
// A stopped run on files (SIGINT) ends the same way: every source reads on to where the furthest
// had got, so all streams end at one time (close_reason() kStopped). A node that gathers inputs
// over a period emits a period left open only at kEndOfStream (percept/period_clock.hpp).
//
// Sources (nodes without inputs) get process() called repeatedly; each call emits the next
// packet(s), and ctx.stop() says there are no more. A source may call ctx.set_progress(fraction).
// A source with control inputs (a simulated camera that follows the head pan) declares them and
// calls .source() on its contract: the pipeline connects them as back-edges, and each call sees
// their latest value stamped strictly before the source's next output (its bound), or the initial one.
//
// Timestamps. ctx.timestamp() is the timestamp of the current input set. Packets on one output are
// strictly increasing. By default a node promises that its outputs are stamped at or after the
// input timestamp that produced them, which lets the runtime tell downstream nodes early that
// nothing older will come (timestamp bounds; a node with an empty input never stalls the graph).
// A node that emits up to L ns before its input (a period ending inside the frame that closed it)
// calls ctx.set_output_lag(L) in open().
//
// Input sets. Which packets of several inputs belong together is the pipeline's choice of sync
// policy (`sync:` in YAML, see runtime/sync_policy.hpp): exact timestamps, nearest within a
// tolerance, or the latest value held. ctx.get(kPort) is nullptr when a port has no packet in
// the current set; ctx.require(kPort) is the payload, or a clear failure when there is none. An input on a back-edge always sees the latest
// value strictly before the current timestamp, or its declared initial value.
//
// Threading. A node's methods are never called concurrently with each other; different nodes may
// run on different threads. Payloads are immutable and shared: never cast away const.
//
// Errors. Throw (or call ctx.fail(...)) with a message naming what is wrong; the runtime stops the
// run, names the node, closes every node and exits with code 1.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "percept/messages.hpp"
#include "percept/packet.hpp"
#include "percept/parameter.hpp"
#include "percept/port.hpp"
#include "percept/time.hpp"

namespace percept {

// What a node is: its type name, doc, ports and parameters. Built once per node type.
class NodeContract {
 public:
  NodeContract(std::string type, std::string doc) : type_(std::move(type)), doc_(std::move(doc)) {}

  template <class T>
  NodeContract& input(const Input<T>& port) {
    inputs_.push_back(PortSpec{port.name, message_type<T>().name, port.doc, false, {}, {}});
    return *this;
  }
  // An input that may be left unconnected (the node then never sees packets on it).
  template <class T>
  NodeContract& optional_input(const Input<T>& port) {
    input(port);
    inputs_.back().optional = true;
    return *this;
  }
  // An input, typically fed through a back-edge, that reads `initial` before the first packet.
  template <class T>
  NodeContract& input(const Input<T>& port, T initial) {
    input(port);
    inputs_.back().initial = [initial] { return Packet::make<T>(kTimestampMin, initial); };
    return *this;
  }
  template <class T>
  NodeContract& output(const Output<T>& port) {
    outputs_.push_back(PortSpec{port.name, message_type<T>().name, port.doc, false, {}, {}});
    return *this;
  }
  // An output that carries the type of input `follows` (for Any-typed pass-through nodes).
  template <class T, class U>
  NodeContract& output(const Output<T>& port, const Input<U>& follows) {
    output(port);
    outputs_.back().type_follows = follows.name;
    return *this;
  }
  // Ports built at run time (the test harness, adapters); nodes use the typed overloads above.
  NodeContract& add_input(PortSpec port) {
    inputs_.push_back(std::move(port));
    return *this;
  }
  NodeContract& add_output(PortSpec port) {
    outputs_.push_back(std::move(port));
    return *this;
  }
  NodeContract& param(ParamSpec spec) {
    params_.push_back(std::move(spec));
    return *this;
  }
  // Runs on its own clock although it has (control) inputs; see "Sources" above.
  NodeContract& source() {
    self_clocked_ = true;
    return *this;
  }

  const std::string& type() const { return type_; }
  const std::string& doc() const { return doc_; }
  const std::vector<PortSpec>& inputs() const { return inputs_; }
  const std::vector<PortSpec>& outputs() const { return outputs_; }
  const std::vector<ParamSpec>& params() const { return params_; }
  const PortSpec* find_input(std::string_view name) const;
  const PortSpec* find_output(std::string_view name) const;
  const ParamSpec* find_param(std::string_view name) const;
  bool is_source() const { return inputs_.empty() || self_clocked_; }
  bool has_control_inputs() const { return self_clocked_ && !inputs_.empty(); }
  // Whether an input may be left unconnected: declared optional, or a source's control input with an
  // initial value (the source then runs on that value).
  bool may_stay_unconnected(const PortSpec& input) const { return input.optional || (has_control_inputs() && input.initial); }

 private:
  std::string type_;
  std::string doc_;
  std::vector<PortSpec> inputs_;
  std::vector<PortSpec> outputs_;
  std::vector<ParamSpec> params_;
  bool self_clocked_ = false;
};

// A failure inside a node; the runtime adds the node's name and type.
class NodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Why close() is called: every input ended, the run was stopped (SIGINT), or some node failed.
// A sink that writes a summary of the whole sequence (metrics, trained tables) writes it only at
// the end of the stream, so that a cut-short run never leaves a result that looks complete.
enum class CloseReason { kEndOfStream, kStopped, kFailed };

// What a node sees of the runtime. The executor and the test harness both implement it.
class Context {
 public:
  virtual ~Context() = default;

  virtual const std::string& node_name() const = 0;
  virtual const Parameters& params() const = 0;
  template <class T>
  T param(std::string_view name) const {
    return params().get<T>(name);
  }

  virtual Timestamp timestamp() const = 0;
  // The packet on `port` in the current input set; an empty Packet when there is none.
  virtual const Packet& input(std::string_view port) const = 0;
  virtual bool connected(std::string_view port) const = 0;
  template <class T>
  const Packet& input(const Input<T>& port) const {
    return input(port.name);
  }
  template <class T>
  const T* get(const Input<T>& port) const {
    const Packet& p = input(port.name);
    if (p.empty()) return nullptr;
    // Only an untyped producer (a player's `Any` output) can deliver another type than the port's.
    if (!p.holds<T>()) fail(wrong_type_message(port.name, p.type().name, message_type<T>().name));
    return &p.get<T>();
  }
  // The payload on `port` when the node cannot go on without it: a failure naming the port and the
  // time when the set has none (streams stamped differently under the default `exact` sync).
  template <class T>
  const T& require(const Input<T>& port) const {
    if (const T* value = get(port)) return *value;
    fail(missing_input_message(port.name));
  }

  virtual void emit(std::string_view port, Packet packet) = 0;
  template <class T>
  void emit(const Output<T>& port, Timestamp t, T value) {
    emit(port.name, Packet::make<T>(t, std::move(value)));
  }
  template <class T>
  void emit(const Output<T>& port, Packet packet) {
    emit(port.name, std::move(packet));
  }

  // Promises that nothing will be emitted on `port` before `next` (lets waiting consumers go on).
  virtual void advance_bound(std::string_view port, Timestamp next) = 0;
  // The earliest stamp `port` may still carry: after its last packet and at or after what the runtime
  // has promised downstream. For a last packet emitted in close(), when the inputs have moved on.
  virtual Timestamp earliest_stamp(std::string_view port) const = 0;
  template <class T>
  Timestamp earliest_stamp(const Output<T>& port) const {
    return earliest_stamp(port.name);
  }
  // Outputs may be stamped up to `lag` ns before the input that produced them; call in open().
  virtual void set_output_lag(Timestamp lag) = 0;
  // A source has nothing more to emit; its outputs end after this call.
  virtual void stop() = 0;
  virtual void set_progress(double fraction) = 0;
  virtual void warn(std::string_view message) = 0;
  // In close(): why the node is being closed.
  virtual CloseReason close_reason() const = 0;

  [[noreturn]] void fail(const std::string& message) const { throw NodeError(message); }

 private:
  std::string missing_input_message(std::string_view port) const;
  std::string wrong_type_message(std::string_view port, std::string_view got, std::string_view expected) const;
};

class Node {
 public:
  virtual ~Node() = default;
  virtual void open(Context&) {}
  virtual void process(Context& ctx) = 0;
  virtual void close(Context&) {}
};

}  // namespace percept
