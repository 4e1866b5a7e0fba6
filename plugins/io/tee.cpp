// A named junction: passes its input through unchanged (no copy). Consumers connect to the tee, so
// a variant rewires one input (the tee's) and every consumer follows.
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::io {

class Tee final : public Node {
 public:
  static constexpr Input<AnyMessage> kIn{"in", "packets of any type"};
  static constexpr Output<AnyMessage> kOut{"out", "the same packets"};
  static NodeContract contract() {
    return NodeContract("tee", "passes packets through unchanged, a junction that variants can rewire").input(kIn).output(kOut, kIn);
  }
  void process(Context& ctx) override { ctx.emit(kOut, ctx.input(kIn)); }
};

PERCEPT_REGISTER_NODE(Tee);

}  // namespace percept::io
