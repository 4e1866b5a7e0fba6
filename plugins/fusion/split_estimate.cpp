// `split_estimate`: a FusedEstimate as the two standard types other nodes take: the posterior as an
// AngleHistogram (a `fused` stream in histograms.csv, the overlay's bottom strip) and the estimate as a
// DirectionEstimate (the overlay's red circle, the head controller). A period without evidence gives
// the no-evidence histogram and no direction.
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::fusion {

class SplitEstimate final : public Node {
 public:
  static constexpr Input<FusedEstimate> kEstimate{"estimate", "a fusion rule's output"};
  static constexpr Output<AngleHistogram> kPosterior{"posterior", "p(S), the fused posterior over the bins"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "the estimate, when the period had evidence"};
  static NodeContract contract() {
    return NodeContract("split_estimate", "splits a FusedEstimate into its posterior histogram and a DirectionEstimate")
        .input(kEstimate)
        .output(kPosterior)
        .output(kDirection);
  }
  void process(Context& ctx) override {
    const FusedEstimate& e = ctx.require(kEstimate);
    ctx.emit(kPosterior, ctx.timestamp(), e.posterior);
    if (!e.has_estimate()) return;
    DirectionEstimate d;
    d.azimuth_head_deg = e.azimuth_head_deg;
    d.confidence = e.confidence;
    d.evidence = e.evidence;
    if (e.head_pan_deg) d.set_head_pan(*e.head_pan_deg);
    ctx.emit(kDirection, ctx.timestamp(), d);
  }
};

PERCEPT_REGISTER_NODE(SplitEstimate);

}  // namespace percept::fusion
