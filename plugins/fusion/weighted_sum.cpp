// `weighted_sum`: an untrained rule on the raw histograms, p(S_k) = w·a_k + (1 − w)·v_k, v the visual
// histogram completed over the bins the camera did not observe (evidence.hpp). With w = ½ it is the
// seed's average with identity likelihood tables. One modality alone is used as it is.
#include "fusion_node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class WeightedSum final : public FusionNode {
 public:
  static NodeContract contract() {
    return fusion_contract("weighted_sum", "untrained weighted sum w·p(A) + (1 − w)·p(V) of the histograms")
        .param(ParamSpec::real("audio_weight", "w, the weight of the audio histogram").defaults_to(0.5).range(0, 1));
  }

 protected:
  void configure(Context& ctx) override { w_ = ctx.param<double>("audio_weight"); }
  std::vector<double> fuse(const FusionInput& in) override {
    if (!in.vision) return in.audio->p;
    if (!in.audio) return in.vision->p;
    const std::vector<double> v = completed(*in.vision);
    std::vector<double> p(v.size());
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = w_ * in.audio->p[k] + (1 - w_) * v[k];
    return p;
  }

 private:
  double w_ = 0.5;
};

PERCEPT_REGISTER_NODE(WeightedSum);

}  // namespace percept::fusion
