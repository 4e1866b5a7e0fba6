// `audio_only`: a baseline every fusion rule is compared with. The audio histogram (renormalized over its
// observed bins) is the posterior; the visual input is ignored, so a period without audio evidence has
// no estimate.
#include "fusion_node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class AudioOnly final : public FusionNode {
 public:
  static NodeContract contract() {
    return fusion_contract("audio_only", "the audio histogram alone (baseline); the visual input is ignored");
  }
  AudioOnly() { ignore_vision(); }

 protected:
  std::vector<double> fuse(const FusionInput& in) override { return in.audio->p; }
};

PERCEPT_REGISTER_NODE(AudioOnly);

}  // namespace percept::fusion
