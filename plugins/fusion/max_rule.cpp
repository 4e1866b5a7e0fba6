// `max`: an untrained rule on the raw histograms, p(S_k) ∝ max(a_k, v_k), v the visual histogram
// completed over the bins the camera did not observe (evidence.hpp): the bin that either modality
// is most sure of wins. One modality alone is used as it is.
#include <algorithm>

#include "fusion_node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class MaxRule final : public FusionNode {
 public:
  static NodeContract contract() { return fusion_contract("max", "untrained bin-wise maximum of the audio and visual histograms"); }

 protected:
  std::vector<double> fuse(const FusionInput& in) override {
    if (!in.vision) return in.audio->p;
    if (!in.audio) return in.vision->p;
    const std::vector<double> v = completed(*in.vision);
    std::vector<double> p(v.size());
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = std::max(in.audio->p[k], v[k]);
    return p;
  }
};

PERCEPT_REGISTER_NODE(MaxRule);

}  // namespace percept::fusion
