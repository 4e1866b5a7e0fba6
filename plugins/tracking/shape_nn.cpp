// KSERA cue 4 (seed 001, B2): the fixed shape. A network trained offline (shape_nn_trainer) scores
// the patch at every particle as "a person seen from above" (shape_network.hpp), times the cue's
// detection level. Each patch is turned about the lens's nadir as the network was trained; all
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
            .param(ParamSpec::existing_file("model", "the trained network (shape_nn_trainer; config/ksera/README.md)"))
            .param(ParamSpec::integer("patch", "side of the square patch at a particle (as it was trained)")
                       .defaults_to(80)
                       .range(8, 4096)
                       .in_unit("px"))
            .param(nadir_camera_param()),
        0.5);
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    level_.emplace(detection_level(ctx));
    nadir_ = nadir_of_camera(ctx);
    try {
      network_ = load_shape_network(ctx.param<std::string>("model"));
    } catch (const ShapeNetworkError& e) {
      ctx.fail(fmt::format("parameter 'model': {}", e.what()));
    }
  }
  void process(Context& ctx) override {
    const cv::Mat& frame = bgr_of(ctx, kImage);
    check_patch_fits(ctx, patch_, frame.size());  // a patch larger than the frame is a mistake, not a border
    ParticleSet scores = ctx.require(kParticles);
    std::vector<cv::Point2d> centres;
    centres.reserve(scores.particles.size());
    for (const Particle& p : scores.particles) centres.emplace_back(p.x, p.y);
    const std::vector<double> s =
        score_patches(*network_, shape_features(prepare_for_shapes(frame, patch_), centres, patch_, nadir_or_centre(nadir_, frame)));
    double best = 0;
    for (double v : s) best = std::max(best, v);
    const double level = level_->update(best);
    for (std::size_t i = 0; i < s.size(); ++i) scores.particles[i].weight = s[i] * level;
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
  }

 private:
  int patch_ = 0;
  std::optional<cv::Point2d> nadir_;
  std::optional<DetectionLevel> level_;
  cv::Ptr<cv::ml::ANN_MLP> network_;
};

PERCEPT_REGISTER_NODE(ShapeNnCue);

}  // namespace percept::tracking
