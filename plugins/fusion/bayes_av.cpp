// `bayes_av`: the seed's Bayesian fusion exactly as algorithms.md §A5 states it (seed 000 §4.4–4.5,
// eqs. 4–7, 11–12). With the flat prior, each modality's posterior matrix P(S_k|E_i) =
// p(E_i|S_k) / Σ_j p(E_i|S_j) turns its histogram into q_E(S) = Σ_i P(S|E_i)·p(E_i), and
//
//   p(S_k) = ½·[ q_A(S_k) + q_V(S_k) ]      (the seed's N_s/N = ½, applied once)
//
// with the estimate at the maximum. Vision alone when the voice gate says nobody speaks, audio alone
// when vision has no evidence (the ½ then falls away: p(S) = q of the one modality).
#include "fusion_node.hpp"
#include "percept/plugin.hpp"
#include "trained_tables.hpp"

namespace percept::fusion {

class BayesAv final : public FusionNode {
 public:
  static NodeContract contract() {
    NodeContract c =
        fusion_contract("bayes_av", "the seed's Bayesian fusion: ½·(P(S|A)·p(A) + P(S|V)·p(V)) through trained likelihood tables");
    return TrainedTables::declare(c);
  }

 protected:
  void configure(Context& ctx) override { tables_.open(ctx); }
  std::vector<double> fuse(const FusionInput& in) override {
    std::vector<double> p;
    if (in.audio) p = tables_.audio_posterior(*in.audio, *in.edges);
    if (in.vision) {
      const std::vector<double> qv = tables_.vision_posterior(*in.vision, *in.edges);
      if (p.empty()) return qv;
      for (std::size_t k = 0; k < p.size(); ++k) p[k] = 0.5 * (p[k] + qv[k]);
    }
    return p;
  }

 private:
  TrainedTables tables_;
};

PERCEPT_REGISTER_NODE(BayesAv);

}  // namespace percept::fusion
