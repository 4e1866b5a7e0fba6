// Passes at most one packet per `period`: a packet goes through when at least `period` has passed
// since the last one that did (the first always goes through).
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::io {

class Throttle final : public Node {
 public:
  static constexpr Input<AnyMessage> kIn{"in", "packets to thin out"};
  static constexpr Output<AnyMessage> kOut{"out", "the packets that were let through"};
  static NodeContract contract() {
    return NodeContract("throttle", "passes at most one packet per period")
        .input(kIn)
        .output(kOut, kIn)
        .param(ParamSpec::real("period", "minimum time between packets let through").defaults_to(1.0).greater_than(0).in_unit("s"));
  }
  void open(Context& ctx) override { period_ = seconds_to_ns(ctx.param<double>("period")); }
  void process(Context& ctx) override {
    const Packet& p = ctx.input(kIn);
    if (passed_any_ && p.timestamp() - last_ < period_) return;
    ctx.emit(kOut, p);
    last_ = p.timestamp();
    passed_any_ = true;
  }

 private:
  Timestamp period_ = 0, last_ = 0;
  bool passed_any_ = false;
};

PERCEPT_REGISTER_NODE(Throttle);

}  // namespace percept::io
