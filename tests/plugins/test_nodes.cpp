// Nodes for the executor tests. `Number` shows that a plugin can define its own message type.
#include <fmt/format.h>

#include <chrono>
#include <random>
#include <thread>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::testing {

struct Number {
  double value = 0;
  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("value", value);
  }
};

}  // namespace percept::testing

PERCEPT_MESSAGE_TYPE(percept::testing::Number, "Number", "a number (test plugin)");

namespace percept::testing {

// Emits Number{values[i]} at times[i] (seconds); values default to 1, 2, 3, ...
class NumberSource final : public Node {
 public:
  static constexpr Output<Number> kOut{"out", "the numbers"};
  static NodeContract contract() {
    return NodeContract("number_source", "emits given numbers at given times")
        .output(kOut)
        .param(ParamSpec::real_list("times", "when to emit, strictly increasing").in_unit("s"))
        .param(ParamSpec::real_list("values", "what to emit; default 1, 2, 3, ...").defaults_to(std::vector<double>{}));
  }
  void open(Context& ctx) override {
    times_ = ctx.param<std::vector<double>>("times");
    values_ = ctx.param<std::vector<double>>("values");
  }
  void process(Context& ctx) override {
    if (next_ >= times_.size()) return ctx.stop();
    double v = next_ < values_.size() ? values_[next_] : static_cast<double>(next_ + 1);
    ctx.emit(kOut, seconds_to_ns(times_[next_]), Number{v});
    ++next_;
  }

 private:
  std::vector<double> times_, values_;
  std::size_t next_ = 0;
};
PERCEPT_REGISTER_NODE(NumberSource);

// Describes each input set as text: "t a b" with "-" for a missing input.
class Pair final : public Node {
 public:
  static constexpr Input<Number> kA{"a", "first"};
  static constexpr Input<Number> kB{"b", "second"};
  static constexpr Output<Event> kOut{"out", "the set as text"};
  static NodeContract contract() {
    return NodeContract("pair", "describes each input set as text").input(kA).optional_input(kB).output(kOut);
  }
  void process(Context& ctx) override {
    auto show = [&](const Input<Number>& port) {
      const Packet& p = ctx.input(port);
      return p.empty() ? std::string("-") : fmt::format("{}@{}", p.get<Number>().value, format_seconds(p.timestamp()));
    };
    ctx.emit(kOut, ctx.timestamp(), Event{"set", fmt::format("{} {} {}", format_seconds(ctx.timestamp()), show(kA), show(kB))});
  }
};
PERCEPT_REGISTER_NODE(Pair);

// out = x + previous out (through a back-edge whose initial value is 0): a running sum.
class Accumulate final : public Node {
 public:
  static constexpr Input<Number> kX{"x", "the next term"};
  static constexpr Input<Number> kPrevious{"previous", "the last sum, through a back-edge"};
  static constexpr Output<Number> kSum{"sum", "the running sum"};
  static NodeContract contract() {
    return NodeContract("accumulate", "running sum through a back-edge").input(kX).input(kPrevious, Number{0}).output(kSum);
  }
  void process(Context& ctx) override {
    const Number* x = ctx.get(kX);
    if (x == nullptr) return;
    ctx.emit(kSum, ctx.timestamp(), Number{x->value + ctx.get(kPrevious)->value});
  }
};
PERCEPT_REGISTER_NODE(Accumulate);

// Multiplies by `factor` after sleeping a random time: shakes thread interleavings.
class Jitter final : public Node {
 public:
  static constexpr Input<Number> kIn{"in", "numbers"};
  static constexpr Output<Number> kOut{"out", "numbers times factor"};
  static NodeContract contract() {
    return NodeContract("jitter", "scales numbers after a random pause")
        .input(kIn)
        .output(kOut)
        .param(ParamSpec::real("factor", "multiplier").defaults_to(1.0))
        .param(ParamSpec::integer("max_pause_us", "longest pause").defaults_to(200).at_least(0));
  }
  void open(Context& ctx) override {
    factor_ = ctx.param<double>("factor");
    max_pause_ = ctx.param<int>("max_pause_us");
  }
  void process(Context& ctx) override {
    thread_local std::mt19937 rng{std::random_device{}()};
    if (max_pause_ > 0) std::this_thread::sleep_for(std::chrono::microseconds(rng() % static_cast<unsigned>(max_pause_)));
    ctx.emit(kOut, ctx.timestamp(), Number{ctx.get(kIn)->value * factor_});
  }

 private:
  double factor_ = 1;
  int max_pause_ = 0;
};
PERCEPT_REGISTER_NODE(Jitter);

// A source on its own clock with a control input: emits 1 + the latest `target` every `period` s,
// like a simulated camera that follows the head pan it is sent.
class Follower final : public Node {
 public:
  static constexpr Input<Number> kTarget{"target", "the control, through a back-edge"};
  static constexpr Output<Number> kOut{"out", "1 + the latest target before each output"};
  static NodeContract contract() {
    return NodeContract("follower", "a source steered through a back-edge")
        .source()
        .input(kTarget, Number{0})
        .output(kOut)
        .param(ParamSpec::real("period", "time between outputs").defaults_to(0.1).greater_than(0).in_unit("s"))
        .param(ParamSpec::integer("count", "outputs before it stops").defaults_to(5).at_least(1))
        .param(ParamSpec::boolean("announce", "advance the output bound to the next output after each one").defaults_to(false))
        .param(ParamSpec::integer("fail_at", "throw instead of emitting output k (0-based); -1: never").defaults_to(-1));
  }
  void open(Context& ctx) override {
    period_ = seconds_to_ns(ctx.param<double>("period"));
    count_ = ctx.param<int>("count");
    announce_ = ctx.param<bool>("announce");
    fail_at_ = ctx.param<int>("fail_at");
  }
  void process(Context& ctx) override {
    if (k_ == fail_at_) ctx.fail("failing as asked");
    ctx.emit(kOut, k_ * period_, Number{1 + ctx.get(kTarget)->value});
    if (announce_) ctx.advance_bound(kOut.name, (k_ + 1) * period_);
    if (++k_ == count_) ctx.stop();
  }

 private:
  Timestamp period_ = 0;
  int count_ = 0;
  int k_ = 0;
  bool announce_ = false;
  int fail_at_ = -1;
};
PERCEPT_REGISTER_NODE(Follower);

// Throws on its `fail_at`-th packet (1-based), passing the earlier ones through; or, with
// `in_open`, in open(), before any packet.
class FailAt final : public Node {
 public:
  static constexpr Input<Number> kIn{"in", "numbers"};
  static constexpr Output<Number> kOut{"out", "the numbers before the failure"};
  static NodeContract contract() {
    return NodeContract("fail_at", "fails on a chosen packet")
        .input(kIn)
        .output(kOut)
        .param(ParamSpec::integer("fail_at", "which packet fails").defaults_to(3).at_least(1))
        .param(ParamSpec::boolean("in_open", "fail in open() instead").defaults_to(false));
  }
  void open(Context& ctx) override {
    if (ctx.param<bool>("in_open")) ctx.fail("the device is not there");
    fail_at_ = ctx.param<int>("fail_at");
  }
  void process(Context& ctx) override {
    if (++seen_ == fail_at_) ctx.fail(fmt::format("packet {} is poisoned", seen_));
    ctx.emit(kOut, ctx.input(kIn));
  }

 private:
  int fail_at_ = 0, seen_ = 0;
};
PERCEPT_REGISTER_NODE(FailAt);

// Emits each packet `shift` seconds earlier than its input: breaks the timestamp promise.
class Backdate final : public Node {
 public:
  static constexpr Input<Number> kIn{"in", "numbers"};
  static constexpr Output<Number> kOut{"out", "numbers, stamped earlier"};
  static NodeContract contract() {
    return NodeContract("backdate", "stamps outputs before their inputs")
        .input(kIn)
        .output(kOut)
        .param(ParamSpec::real("shift", "how much earlier").defaults_to(0.5).in_unit("s"))
        .param(ParamSpec::real("lag", "output lag declared in open()").defaults_to(0.0).at_least(0).in_unit("s"));
  }
  void open(Context& ctx) override {
    shift_ = seconds_to_ns(ctx.param<double>("shift"));
    ctx.set_output_lag(seconds_to_ns(ctx.param<double>("lag")));
  }
  void process(Context& ctx) override { ctx.emit(kOut, ctx.input(kIn).at(ctx.timestamp() - shift_)); }

 private:
  Timestamp shift_ = 0;
};
PERCEPT_REGISTER_NODE(Backdate);

// Sums all packets it saw and emits the total once, from close(), stamped just after the last input:
// the bound after that input already promised nothing more at its own timestamp.
class Total final : public Node {
 public:
  static constexpr Input<Number> kIn{"in", "numbers"};
  static constexpr Output<Number> kOut{"out", "their total, 1 ns after the last input"};
  static NodeContract contract() { return NodeContract("total", "emits the total when its input ends").input(kIn).output(kOut); }
  void process(Context& ctx) override {
    total_ += ctx.get(kIn)->value;
    last_ = ctx.timestamp();
    seen_ = true;
  }
  void close(Context& ctx) override {
    if (seen_) ctx.emit(kOut, last_ + 1, Number{total_});
  }

 private:
  double total_ = 0;
  Timestamp last_ = 0;
  bool seen_ = false;
};
PERCEPT_REGISTER_NODE(Total);

// Passes numbers through and takes `close_seconds` to close, like a device that is slow to let go.
class SlowClose final : public Node {
 public:
  static constexpr Input<Number> kIn{"in", "numbers"};
  static constexpr Output<Number> kOut{"out", "the same numbers"};
  static NodeContract contract() {
    return NodeContract("slow_close", "passes numbers through; close() takes a while")
        .input(kIn)
        .output(kOut)
        .param(ParamSpec::real("close_seconds", "how long close() takes").defaults_to(30.0).at_least(0).in_unit("s"));
  }
  void open(Context& ctx) override { close_seconds_ = ctx.param<double>("close_seconds"); }
  void process(Context& ctx) override { ctx.emit(kOut, ctx.input(kIn)); }
  void close(Context&) override { std::this_thread::sleep_for(std::chrono::duration<double>(close_seconds_)); }

 private:
  double close_seconds_ = 0;
};
PERCEPT_REGISTER_NODE(SlowClose);

}  // namespace percept::testing

PERCEPT_PLUGIN_LIBRARY("percept_testnodes", "1.0.0");
