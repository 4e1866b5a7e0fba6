// KSERA cue 3 (seed 001, B2): motion by background subtraction (OpenCV's MOG2). A particle scores the
// foreground share of its patch relative to the best particle's (or to `full_fraction` when even the
// best has less), times the cue's detection level: relative, so that the score peaks where the patch
// is centred on the moving blob instead of saturating on a plateau around it (a plateau lets the
// weighted mean drift toward the side the particles come from: a lag behind a walking person). The
// "moving" flag for the person's random walk (B1, eq. 3) is the foreground share expected under the
// predicted particles: high when the particles sit on a moving target, low when it stands still.
// A second filter reuses the first one's mask through `foreground` instead of subtracting again.
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <optional>

#include "cue_node.hpp"
#include "percept/messages/flag.hpp"
#include "percept/messages/pose.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class MotionCue final : public Node, CuePorts {
 public:
  static constexpr Input<Image> kForegroundIn{"foreground", "another motion_cue's mask of the same frame, instead of subtracting here"};
  static constexpr Output<Flag> kMoving{"moving", "the target moves (to pf_predict's `moving`, through a back-edge)"};
  static constexpr Output<Image> kForeground{"foreground", "the foreground mask (8 bits, 255 = moving), at the frame's size"};
  static NodeContract contract() {
    return with_detection_level(
        NodeContract("motion_cue", "cue: foreground share of each particle's patch (MOG2 background subtraction), and the moving flag")
            .input(kImage)
            .input(kParticles)
            .optional_input(kForegroundIn)
            .output(kScores)
            .output(kMoving)
            .output(kForeground)
            .param(ParamSpec::integer("patch", "side of the square patch at a particle").defaults_to(32).range(1, 4096).in_unit("px"))
            .param(ParamSpec::integer("history", "MOG2: frames of background history").defaults_to(300).at_least(1))
            .param(ParamSpec::real("var_threshold", "MOG2: squared Mahalanobis distance that counts as foreground")
                       .defaults_to(16.0)
                       .greater_than(0))
            .param(ParamSpec::real("scale", "subtract on the frame scaled by this (speed); the mask is scaled back")
                       .defaults_to(0.5)
                       .range(0.05, 1))
            .param(ParamSpec::real("full_fraction", "foreground share of a patch that scores the full value when no particle has more")
                       .defaults_to(0.3)
                       .range(0.01, 1))
            .param(ParamSpec::real("moving_fraction", "expected foreground share under the particles that sets `moving`")
                       .defaults_to(0.1)
                       .range(0, 1)),
        0.5);
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    level_.emplace(detection_level(ctx));
    if (!ctx.connected(kForegroundIn.name))
      subtractor_ = cv::createBackgroundSubtractorMOG2(static_cast<int>(ctx.param<std::int64_t>("history")),
                                                       ctx.param<double>("var_threshold"), false);
  }
  void process(Context& ctx) override {
    const cv::Mat frame = bgr_of(ctx, kImage);
    cv::Mat mask = foreground(ctx, frame);
    cv::Mat integral;
    cv::integral(mask, integral, CV_32S);
    ParticleSet scores = *ctx.get(kParticles);
    const double full = ctx.param<double>("full_fraction");
    double best = 0, expected = 0;
    for (Particle& p : scores.particles) {
      const cv::Rect r = checked_patch(ctx, {p.x, p.y}, patch_, frame.size());
      p.weight = sum_over<int>(integral, r) / (255.0 * r.area());
      expected += p.weight;
      best = std::max(best, p.weight);
    }
    const double level = level_->update(std::min(1.0, best / full));
    for (Particle& p : scores.particles) p.weight = level * std::min(1.0, p.weight / full);
    const bool moving =
        !scores.particles.empty() && expected / static_cast<double>(scores.particles.size()) >= ctx.param<double>("moving_fraction");
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
    ctx.emit(kMoving, ctx.timestamp(), Flag{moving});
    ctx.emit(kForeground, ctx.timestamp(), Image{ReadOnlyMat(std::move(mask)), ctx.get(kImage)->capture_time, "foreground"});
  }

 private:
  cv::Mat foreground(const Context& ctx, const cv::Mat& frame) {
    if (!subtractor_) {
      const Image* given = ctx.get(kForegroundIn);
      if (!given || given->pixels.size() != frame.size() || given->pixels.type() != CV_8U)
        ctx.fail("input 'foreground' must carry an 8-bit mask of the frame's size at the frame's time (another motion_cue's `foreground`)");
      return given->pixels.clone();
    }
    const double scale = ctx.param<double>("scale");
    cv::Mat small, mask_small, mask;
    cv::resize(frame, small, cv::Size(), scale, scale, cv::INTER_AREA);
    subtractor_->apply(small, mask_small);
    cv::resize(mask_small, mask, frame.size(), 0, 0, cv::INTER_NEAREST);
    return mask;
  }

  int patch_ = 0;
  std::optional<DetectionLevel> level_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> subtractor_;
};

PERCEPT_REGISTER_NODE(MotionCue);

}  // namespace percept::tracking
