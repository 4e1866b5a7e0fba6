// The visual angle histogram p(V) (algorithms.md §A4; seed 000 §4.2): the azimuth of every proto-object
// that passed the saliency threshold, through the camera model, weighted by its saliency and
// accumulated over `period` (the seed's 10 frames at ~10 fps; 1 s here, so that the audio and visual
// histograms of one second carry the same stamp), normalized over the bins. The observed mask holds
// the bins inside the camera's field of view; a period without any proto-object gives the explicit
// "no evidence" histogram.
#include "histogram_node.hpp"
#include "percept/plugin.hpp"

namespace percept::vision {

class VisualHistogram final : public HistogramNode {
 public:
  static constexpr Input<Detections> kObjects{"objects", "proto-objects of each frame (score = saliency 0–255)"};
  static NodeContract contract() {
    return with_common(
        NodeContract("visual_histogram", "accumulates proto-object azimuths weighted by saliency into p(V) per period").input(kObjects));
  }
  VisualHistogram() : HistogramNode(kObjects) {}

 private:
  double weight_of(const Detection& d) const override { return d.score; }
};

PERCEPT_REGISTER_NODE(VisualHistogram);

}  // namespace percept::vision
