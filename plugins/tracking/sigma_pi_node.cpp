// Combines four cues into particle weights (seed 001, B2, eqs. 4-7; sigma_pi.hpp has the maths and
// the threshold x0 the seed leaves out). Each cue input is the predicted ParticleSet with the cue's
// value as weight, in the same order. After weighting, the reliabilities adapt by the Hebbian rule
// at the estimate s' = the weighted mean of the particles under the new weights (what pf_update will
// report), read at the particle nearest to it. `combination: sum | product` are the ablations. A cue
// left unconnected (the robot's filter has no person-shape network) has activation 0, so eq. 4 runs
// over the terms of the connected cues; the product multiplies the connected ones.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "percept/messages/pose.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "sigma_pi.hpp"

namespace percept::tracking {

class SigmaPi final : public Node {
 public:
  static constexpr std::array<Input<ParticleSet>, kSigmaPiCues> kCues{{{"color", "color_memory's scores"},
                                                                       {"shape", "shape_memory's scores"},
                                                                       {"motion", "motion_cue's scores"},
                                                                       {"nn", "shape_nn's scores"}}};
  static constexpr Output<ParticleSet> kWeights{"weights", "the particles with their combined weight (to pf_update.weights)"};
  static NodeContract contract() {
    NodeContract c("sigma_pi",
                   "combines four cues' particle scores: Sigma-Pi (eq. 4) with Hebbian reliabilities (eqs. 6-7), or sum/product");
    for (const auto& cue : kCues) c.optional_input(cue);
    return c.output(kWeights)
        .param(ParamSpec::choice("combination", {"sigma_pi", "sum", "product"}, "eq. 4, the weighted sum of activations, or their product")
                   .defaults_to("sigma_pi"))
        .param(ParamSpec::real("gain", "g of the activation 1/(1+exp(-g(x-x0)))").defaults_to(10.0).greater_than(0))
        .param(ParamSpec::real("threshold", "x0 of the activation: the cue value that gives 0.5").defaults_to(0.5))
        .param(ParamSpec::real_list("alpha", "initial reliabilities: 14 values in the term order of sigma_pi.hpp, or 1 for all")
                   .defaults_to(std::vector<double>{1.0}))
        .param(ParamSpec::real("epsilon", "learning rate of the reliabilities (eq. 6)").defaults_to(0.05).range(0, 1))
        .param(ParamSpec::real("beta", "constant added to the Hebbian term (eq. 6)").defaults_to(0.1))
        .param(ParamSpec::text_list("fixed", "terms that keep their reliability, by cue name: motion, color*shape, ...")
                   .defaults_to(std::vector<std::string>{"motion"}));
  }
  void open(Context& ctx) override {
    const auto alpha = ctx.param<std::vector<double>>("alpha");
    if (alpha.size() != 1 && alpha.size() != kSigmaPiTerms)
      ctx.fail(fmt::format("parameter 'alpha' needs 1 or {} values (one per term), got {}", kSigmaPiTerms, alpha.size()));
    for (int i = 0; i < kSigmaPiTerms; ++i) alpha_[i] = alpha.size() == 1 ? alpha[0] : alpha[i];
    for (int j = 0; j < kSigmaPiCues; ++j) connected_[j] = ctx.connected(kCues[j].name);
    if (std::none_of(connected_.begin(), connected_.end(), [](bool b) { return b; }))
      ctx.fail("no cue is connected: connect at least one of the inputs color, shape, motion, nn to a cue's `scores`");
    std::array<std::string, kSigmaPiCues> names;
    for (int j = 0; j < kSigmaPiCues; ++j) names[j] = kCues[j].name;
    adaptive_.fill(true);
    for (const std::string& f : ctx.param<std::vector<std::string>>("fixed")) {
      int found = -1;
      for (int i = 0; i < kSigmaPiTerms; ++i) found = term_name(i, names) == f ? i : found;
      if (found < 0)
        ctx.fail(fmt::format("parameter 'fixed': no term '{}'; terms are cue names joined by '*' in port order, e.g. 'color*motion'", f));
      adaptive_[found] = false;
    }
  }
  void process(Context& ctx) override {
    std::array<const ParticleSet*, kSigmaPiCues> cues{};
    const ParticleSet* first = nullptr;
    for (int j = 0; j < kSigmaPiCues; ++j) {
      cues[j] = connected_[j] ? ctx.get(kCues[j]) : nullptr;
      if (connected_[j] && !cues[j])
        ctx.fail(fmt::format("input '{}' has no scores at t={} s while other cues do", kCues[j].name, format_seconds(ctx.timestamp())));
      if (!first) first = cues[j];
    }
    const std::size_t n = first->particles.size();
    for (int j = 0; j < kSigmaPiCues; ++j)
      if (cues[j] && cues[j]->particles.size() != n)
        ctx.fail(fmt::format("input '{}' scores {} particles but another cue scores {}: every cue must score the same pf_predict output",
                             kCues[j].name, cues[j]->particles.size(), n));
    const std::string combination = ctx.param<std::string>("combination");
    const double g = ctx.param<double>("gain"), x0 = ctx.param<double>("threshold");
    ParticleSet out = *first;
    std::vector<CueActivations> a(n);
    double total = 0, mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i) {
      CueActivations for_product;
      for (int j = 0; j < kSigmaPiCues; ++j) {
        a[i][j] = cues[j] ? activation(cues[j]->particles[i].weight, g, x0) : 0.0;
        for_product[j] = cues[j] ? a[i][j] : 1.0;
      }
      const double w = combination == "sum"       ? weighted_sum_weight(alpha_, a[i])
                       : combination == "product" ? product_weight(for_product)
                                                  : sigma_pi_weight(alpha_, a[i]);
      out.particles[i].weight = w;
      total += w;
      mx += w * out.particles[i].x;
      my += w * out.particles[i].y;
    }
    if (combination == "sigma_pi" && total > 0)
      alpha_ = hebbian_update(alpha_, a[nearest(out, mx / total, my / total)], ctx.param<double>("epsilon"), ctx.param<double>("beta"),
                              adaptive_);
    ctx.emit(kWeights, ctx.timestamp(), std::move(out));
  }

 private:
  static std::size_t nearest(const ParticleSet& set, double x, double y) {
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < set.particles.size(); ++i) {
      const double d = std::hypot(set.particles[i].x - x, set.particles[i].y - y);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  }

  TermValues alpha_{};
  std::array<bool, kSigmaPiTerms> adaptive_{};
  std::array<bool, kSigmaPiCues> connected_{};
};

PERCEPT_REGISTER_NODE(SigmaPi);

}  // namespace percept::tracking
