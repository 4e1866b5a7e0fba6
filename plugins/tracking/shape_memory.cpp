// KSERA cue 2 (seed 001, B2): the shape memory. ORB keypoints of the whole frame (keypoint_memory.hpp
// says why ORB, not SURF) are matched once per frame against the remembered descriptors of the
// target; a particle scores the matched keypoints in its patch relative to the best particle's (or to
// `full_matches` when even the best has fewer; relative for the reason motion_cue.cpp gives), times
// the cue's detection level. The memory learns the keypoints at the filter's confident previous estimate
// (in the frame it was made on)
// as the target's and the others as the background's (keypoint_memory.hpp says why both).
#include <opencv2/imgproc.hpp>
#include <optional>

#include "cue_node.hpp"
#include "keypoint_memory.hpp"
#include "percept/messages/pose.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class ShapeMemoryCue final : public Node, MemoryCuePorts {
 public:
  static NodeContract contract() {
    return with_detection_level(
        with_learning(
            NodeContract("shape_memory", "cue: ORB keypoint descriptors of the target, adapted online, matched in each particle's patch")
                .input(kImage)
                .input(kParticles)
                .optional_input(kEstimate)
                .output(kScores)
                .param(ParamSpec::integer("patch", "side of the square patch at a particle").defaults_to(32).range(1, 4096).in_unit("px"))
                .param(ParamSpec::integer("features", "ORB keypoints detected per frame at most").defaults_to(500).at_least(1))
                .param(ParamSpec::integer("memory", "descriptors remembered (the oldest are forgotten first)").defaults_to(150).at_least(1))
                .param(
                    ParamSpec::integer("max_distance", "Hamming distance (of 256 bits) that still matches").defaults_to(50).range(0, 256))
                .param(ParamSpec::real("ratio", "a match must be this much closer to the target than to the background")
                           .defaults_to(0.8)
                           .range(0.1, 1))
                .param(ParamSpec::real("full_matches", "matched keypoints in a patch that score the full value when no particle has more")
                           .defaults_to(4.0)
                           .greater_than(0))),
        0.5);
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    level_.emplace(detection_level(ctx));
    memory_.emplace(static_cast<int>(ctx.param<std::int64_t>("memory")), static_cast<int>(ctx.param<std::int64_t>("max_distance")),
                    ctx.param<double>("ratio"));
    // Edge threshold and patch size 15 (ORB's default is 31) keep keypoints near the patch borders of small targets.
    orb_ = cv::ORB::create(static_cast<int>(ctx.param<std::int64_t>("features")), 1.2f, 4, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15, 10);
  }
  void process(Context& ctx) override {
    const cv::Mat& frame = bgr_of(ctx, kImage);
    cv::Mat gray;
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    if (const auto at = confident_estimate(ctx, kEstimate, previous_time_))
      memory_->learn(previous_, checked_patch(ctx, *at, patch_, frame.size()));
    FrameKeypoints keypoints = detect_keypoints(*orb_, gray);
    memory_->match(keypoints, frame.size());
    ParticleSet scores = ctx.require(kParticles);
    const double full = ctx.param<double>("full_matches");
    double best = 0;
    for (Particle& p : scores.particles) {
      p.weight = sum_over<int>(keypoints.matched_integral, checked_patch(ctx, {p.x, p.y}, patch_, frame.size()));
      best = std::max(best, p.weight);
    }
    const double level = level_->update(std::min(1.0, best / full));
    for (Particle& p : scores.particles) p.weight = level * std::min(1.0, p.weight / full);
    previous_ = std::move(keypoints);
    previous_time_ = ctx.timestamp();
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
  }

 private:
  int patch_ = 0;
  std::optional<DetectionLevel> level_;
  std::optional<KeypointMemory> memory_;
  cv::Ptr<cv::ORB> orb_;
  FrameKeypoints previous_;  // the previous frame's, where the estimate that arrives next was made
  std::optional<Timestamp> previous_time_;
};

PERCEPT_REGISTER_NODE(ShapeMemoryCue);

}  // namespace percept::tracking
