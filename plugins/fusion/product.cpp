// `product`: an untrained rule on the raw histograms, p(S_k) ∝ (a_k + α)·(v_k + α), where v is the
// visual histogram completed over the bins the camera did not observe (evidence.hpp: those bins get
// the level of an average observed bin, so they neither gain nor lose) and α keeps one modality's
// empty bin from vetoing the other. One modality alone is used as it is.
#include "fusion_node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class Product final : public FusionNode {
 public:
  static NodeContract contract() {
    return fusion_contract("product", "untrained bin-wise product of the audio and visual histograms")
        .param(ParamSpec::real("floor", "α added to every bin of both histograms before multiplying").defaults_to(0.01).at_least(0));
  }

 protected:
  void configure(Context& ctx) override { floor_ = ctx.param<double>("floor"); }
  std::vector<double> fuse(const FusionInput& in) override {
    if (!in.vision) return in.audio->p;
    if (!in.audio) return in.vision->p;
    const std::vector<double> v = completed(*in.vision);
    std::vector<double> p(v.size());
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = (in.audio->p[k] + floor_) * (v[k] + floor_);
    return p;
  }

 private:
  double floor_ = 0.01;
};

PERCEPT_REGISTER_NODE(Product);

}  // namespace percept::fusion
