// `product_av`: audio and vision conditionally independent given the speaker's bin (the argument of
// seed 000 §4.4 taken literally, algorithms.md §A5): with the flat prior,
//
//   p(S_k) ∝ q_A(S_k) · q_V(S_k),
//
// each q_E the modality's soft posterior through its trained table (soft_posterior.hpp). When the
// two posteriors share no mass at all (possible only with smoothing 0) the product is empty and the
// rule falls back to the seed's average ½·(q_A + q_V) rather than to no estimate.
#include "fusion_node.hpp"
#include "percept/plugin.hpp"
#include "trained_tables.hpp"

namespace percept::fusion {

class ProductAv final : public FusionNode {
 public:
  static NodeContract contract() {
    NodeContract c = fusion_contract("product_av", "conditional-independence product of the trained posteriors: p(S) ∝ P(S|A)·P(S|V)");
    return TrainedTables::declare(c);
  }

 protected:
  void configure(Context& ctx) override { tables_.open(ctx); }
  std::vector<double> fuse(const FusionInput& in) override {
    if (!in.vision) return tables_.audio_posterior(*in.audio, *in.edges);
    const std::vector<double> qv = tables_.vision_posterior(*in.vision, *in.edges);
    if (!in.audio) return qv;
    const std::vector<double> qa = tables_.audio_posterior(*in.audio, *in.edges);
    std::vector<double> p(qa.size());
    double total = 0;
    for (std::size_t k = 0; k < p.size(); ++k) total += p[k] = qa[k] * qv[k];
    if (total > 0) return p;
    for (std::size_t k = 0; k < p.size(); ++k) p[k] = 0.5 * (qa[k] + qv[k]);
    return p;
  }

 private:
  TrainedTables tables_;
};

PERCEPT_REGISTER_NODE(ProductAv);

}  // namespace percept::fusion
