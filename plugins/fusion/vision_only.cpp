// `vision_only`: a baseline every fusion rule is compared with. The vision histogram (renormalized over its
// observed bins) is the posterior; the audio input is ignored, so a period without vision evidence has
// no estimate.
#include "fusion_node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class VisionOnly final : public FusionNode {
 public:
  static NodeContract contract() {
    return fusion_contract("vision_only", "the vision histogram alone (baseline); the audio input is ignored");
  }
  VisionOnly() { ignore_audio(); }

 protected:
  std::vector<double> fuse(const FusionInput& in) override { return in.vision->p; }
};

PERCEPT_REGISTER_NODE(VisionOnly);

}  // namespace percept::fusion
