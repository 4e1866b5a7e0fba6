// `bayes_filter`: a temporal rule beyond the seed. A discrete Bayes filter over the bins carries the
// posterior from one period to the next through the motion model of transition_kernel.hpp, and
// multiplies in each period's evidence as a likelihood, the modalities' trained soft posteriors
// (flat prior, so q_E(S) ∝ the likelihood of E):
//
//   prior_t = K(dt)ᵀ·posterior_{t−dt},    posterior_t ∝ prior_t · q_A · q_V   (the available ones)
//
// The belief starts flat. A period without evidence emits no estimate; its time still enters dt.
#include "estimate.hpp"
#include "fusion_node.hpp"
#include "percept/plugin.hpp"
#include "trained_tables.hpp"
#include "transition_kernel.hpp"

namespace percept::fusion {

class BayesFilter final : public FusionNode {
 public:
  static NodeContract contract() {
    NodeContract c = fusion_contract("bayes_filter", "discrete Bayes filter over the bins: the posterior carried through a motion model");
    c.param(
         ParamSpec::real("speed", "standard deviation of the speaker's motion per second").defaults_to(10.0).at_least(0).in_unit("deg/s"))
        .param(ParamSpec::real("jump", "probability per step that the speaker reappears anywhere").defaults_to(0.05).range(0, 1));
    return TrainedTables::declare(c);
  }

 protected:
  void configure(Context& ctx) override {
    tables_.open(ctx);
    speed_ = ctx.param<double>("speed");
    jump_ = ctx.param<double>("jump");
  }
  std::vector<double> fuse(const FusionInput& in) override {
    const std::vector<double>& edges = *in.edges;
    const int bins = static_cast<int>(edges.size()) - 1;
    std::vector<double> p = belief_.size() == static_cast<std::size_t>(bins) ? belief_ : std::vector<double>(edges.size() - 1, 1.0 / bins);
    if (last_) p = predict(transition_kernel(bins, (edges.back() - edges.front()) / bins, ns_to_seconds(in.t - *last_), speed_, jump_), p);
    std::vector<double> prior = p;
    if (in.audio) multiply(p, tables_.audio_posterior(*in.audio, edges));
    if (in.vision) multiply(p, tables_.vision_posterior(*in.vision, edges));
    if (!normalize(p)) p = prior;  // evidence that contradicts the prior completely: keep the prior
    belief_ = p;
    last_ = in.t;
    return p;
  }

 private:
  static void multiply(std::vector<double>& p, const std::vector<double>& q) {
    for (std::size_t k = 0; k < p.size(); ++k) p[k] *= q[k];
  }
  TrainedTables tables_;
  double speed_ = 10.0, jump_ = 0.05;
  std::vector<double> belief_;
  std::optional<Timestamp> last_;
};

PERCEPT_REGISTER_NODE(BayesFilter);

}  // namespace percept::fusion
