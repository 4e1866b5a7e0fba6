// KSERA cue 4 (seed 001, B2): the fixed shape. A network trained offline (shape_nn_trainer) scores
// the patch at every particle as "a person seen from above" (shape_network.hpp), times the cue's
// detection level. The frame is shrunk once so that every patch becomes side x side pixels, and all
// particles go through the network in one batch.
#include <optional>

#include "cue_node.hpp"
#include "percept/messages/pose.hpp"
#include "percept/plugin.hpp"
#include "shape_network.hpp"

namespace percept::tracking {

class ShapeNnCue final : public Node, CuePorts {
 public:
  static NodeContract contract() {
    return with_detection_level(
        NodeContract("shape_nn",
                     "cue: an offline-trained network (OpenCV ANN_MLP) scoring each particle's patch as a person seen from above")
            .input(kImage)
            .input(kParticles)
            .output(kScores)
            .param(ParamSpec::existing_path("model", "the trained network (shape_nn_trainer; config/ksera/README.md)"))
            .param(ParamSpec::integer("patch", "side of the square patch at a particle").defaults_to(32).range(1, 4096).in_unit("px"))
            .param(
                ParamSpec::integer("side", "the network's input is side x side pixels (as it was trained)").defaults_to(12).range(2, 64)),
        0.5);
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    side_ = static_cast<int>(ctx.param<std::int64_t>("side"));
    if (side_ > patch_) ctx.fail(fmt::format("parameter 'side' ({}) must not exceed 'patch' ({})", side_, patch_));
    level_.emplace(detection_level(ctx));
    try {
      network_ = load_shape_network(ctx.param<std::string>("model"), side_);
    } catch (const ShapeNetworkError& e) {
      ctx.fail(fmt::format("parameter 'model': {}", e.what()));
    }
  }
  void process(Context& ctx) override {
    const cv::Mat frame = bgr_of(ctx, kImage);
    ParticleSet scores = *ctx.get(kParticles);
    std::vector<cv::Rect> patches;
    patches.reserve(scores.particles.size());
    for (const Particle& p : scores.particles) patches.push_back(checked_patch(ctx, {p.x, p.y}, patch_, frame.size()));
    const cv::Mat shrunk = shrink_for_patches(frame, patch_, side_);
    const std::vector<double> s = score_patches(*network_, shrunk_patch_features(shrunk, shrunk_corners(patches, patch_, side_), side_));
    double best = 0;
    for (double v : s) best = std::max(best, v);
    const double level = level_->update(best);
    for (std::size_t i = 0; i < s.size(); ++i) scores.particles[i].weight = s[i] * level;
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
  }

 private:
  int patch_ = 0, side_ = 0;
  std::optional<DetectionLevel> level_;
  cv::Ptr<cv::ml::ANN_MLP> network_;
};

PERCEPT_REGISTER_NODE(ShapeNnCue);

}  // namespace percept::tracking
