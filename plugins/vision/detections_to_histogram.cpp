// Detections (faces, by default from face_detector) to the same angle histogram as visual_histogram,
// through the same camera model and period clock, so that a detector is a drop-in baseline for the
// proto-object branch: each box centre adds 1 (`count`), its score (`score`) or its area (`area`).
#include "histogram_node.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

class DetectionsToHistogram final : public HistogramNode {
 public:
  static constexpr Input<Detections> kDetections{"detections", "boxes of each frame"};
  static NodeContract contract() {
    return with_common(NodeContract("detections_to_histogram", "accumulates detection azimuths into an angle histogram per period")
                           .input(kDetections))
        .param(ParamSpec::choice("weighting", {"count", "score", "area"}, "what each box adds to its bin").defaults_to("count"));
  }
  DetectionsToHistogram() : HistogramNode(kDetections) {}
  void open(Context& ctx) override {
    HistogramNode::open(ctx);
    weighting_ = ctx.param<std::string>("weighting");
  }

 private:
  double weight_of(const Detection& d) const override {
    if (weighting_ == "score") return d.score;
    if (weighting_ == "area") return d.box.width * d.box.height;
    return 1.0;
  }
  std::string weighting_ = "count";
};

PERCEPT_REGISTER_NODE(DetectionsToHistogram);

}  // namespace percept::vision
