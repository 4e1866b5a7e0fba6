// Declares a node type that percept_testnodes already provides: the later library is refused.
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace duplicate {
class Impostor final : public percept::Node {
 public:
  static percept::NodeContract contract() { return percept::NodeContract("number_source", "an impostor"); }
  void process(percept::Context& ctx) override { ctx.stop(); }
};
PERCEPT_REGISTER_NODE(Impostor);
}  // namespace duplicate

PERCEPT_PLUGIN_LIBRARY("percept_duplicate", "0.0.1");
