// `histogram_mix`: two cues of one modality as one histogram, e.g. the camera's proto-objects and its
// face detections, so that every fusion rule takes them on its `vision` port unchanged. Per stamp
// p = w·a + (1 − w)·b over the bins either observed (each completed first, evidence.hpp, so that a
// bin one cue could not see neither gains nor loses), renormalized; a cue without evidence at that
// stamp drops out and the other passes through. w = 0 is "b where it has evidence, else a".
#include <fmt/format.h>

#include <stdexcept>

#include "evidence.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class HistogramMix final : public Node {
 public:
  static constexpr Input<AngleHistogram> kFirst{"a", "one cue's histogram of each period"};
  static constexpr Input<AngleHistogram> kSecond{"b", "the other cue's histogram of the same period (the same stamp)"};
  static constexpr Output<AngleHistogram> kMixed{"histogram", "w·a + (1 − w)·b over the bins either observed"};
  static NodeContract contract() {
    return NodeContract("histogram_mix", "two histograms of one modality mixed into one, stamp by stamp")
        .input(kFirst)
        .input(kSecond)
        .output(kMixed)
        .param(ParamSpec::real("weight_a", "w, the weight of `a` where both have evidence").defaults_to(0.5).range(0, 1));
  }

  void open(Context& ctx) override { w_ = ctx.param<double>("weight_a"); }

  void process(Context& ctx) override {
    const AngleHistogram* a = ctx.get(kFirst);
    const AngleHistogram* b = ctx.get(kSecond);
    if (!a && !b) return;
    try {
      if (a && b) require_same_edges(a->edges_deg, "histogram on `a`", b->edges_deg, "histogram on `b`");
      const std::optional<Evidence> ea = a ? evidence_of(*a, "`a`") : std::nullopt;
      const std::optional<Evidence> eb = b ? evidence_of(*b, "`b`") : std::nullopt;
      ctx.emit(kMixed, ctx.timestamp(), mixed(a ? *a : *b, ea, eb));
    } catch (const std::invalid_argument& e) {
      ctx.fail(fmt::format("at t = {} s: {}", format_seconds(ctx.timestamp()), e.what()));
    }
  }

 private:
  AngleHistogram mixed(const AngleHistogram& shape, const std::optional<Evidence>& a, const std::optional<Evidence>& b) const {
    AngleHistogram out = shape;
    if (!a || !b) {
      const Evidence* one = a ? &*a : b ? &*b : nullptr;
      out.has_evidence = one != nullptr;
      out.probability = one ? one->p : std::vector<double>(shape.probability.size(), 0.0);
      if (one) out.observed = one->observed;
      return out;
    }
    const std::vector<double> ca = completed(*a), cb = completed(*b);
    double total = 0;
    for (std::size_t k = 0; k < ca.size(); ++k) {
      out.observed[k] = (a->observed[k] || b->observed[k]) ? 1 : 0;
      out.probability[k] = out.observed[k] ? w_ * ca[k] + (1 - w_) * cb[k] : 0.0;
      total += out.probability[k];
    }
    for (double& p : out.probability) p /= total;
    out.has_evidence = true;
    return out;
  }

  double w_ = 0.5;
};

PERCEPT_REGISTER_NODE(HistogramMix);

}  // namespace percept::fusion
