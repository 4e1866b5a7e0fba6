// KSERA cue 3 (seed 001, B2): motion by background subtraction (OpenCV's MOG2). A particle scores the
// foreground share of its patch relative to the best particle's (or to `full_fraction` when even the
// best has less), times the cue's detection level: relative, so that the score peaks where the patch
// is centred on the moving blob instead of saturating on a plateau around it (a plateau lets the
// weighted mean drift toward the side the particles come from: a lag behind a walking person). The
// "moving" flag for the person's random walk (B1, eq. 3) is the foreground share expected under the
// predicted particles: high when the particles sit on a moving target, low when it stands still.
// A second filter reuses the first one's mask through `foreground` instead of subtracting again.
//
// `hold` takes the filter's own track (a back-edge): the background is not learnt inside its box, so a
// person who sits down stays foreground instead of fading into the background within MOG2's history
// (selective update). The frame is classified as it is and learnt with the held boxes painted over
// by the background model's own image.
//
// Before subtracting, each frame is scaled to the first frame's mean brightness (a camera's
// auto-gain), and a frame so brightened is smoothed against its amplified noise: when the lamps go
// down to a quarter, the picture stays the picture, so MOG2 neither floods at the switch nor loses a
// person who is then a few grey levels from the floor. On the KSERA val/ night recordings the
// foreground's best 40-px patch lay on the target in 71-74% of the frames without either, 91-93% with
// both. Frames at their normal light are not smoothed: on small objects (the synthetic 320x240 scene
// of tests/) a blurred mask let the robot's filter start on the walking person.
//
// `sudden_area` tells a change of the room (furniture moved at once) from a mover by how it
// appears: sudden_changes.hpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/background_segm.hpp>
#include <optional>
#include <vector>

#include "cue_node.hpp"
#include "percept/messages/flag.hpp"
#include "percept/messages/pose.hpp"
#include "percept/plugin.hpp"
#include "sudden_changes.hpp"

namespace percept::tracking {

class MotionCue final : public Node, CuePorts {
 public:
  static constexpr Input<Image> kForegroundIn{"foreground", "another motion_cue's mask of the same frame, instead of subtracting here"};
  static constexpr Input<Tracks> kHold{"hold", "tracks whose boxes the background must not learn (the filter's own, back-edge)"};
  static constexpr Output<Flag> kMoving{"moving", "the target moves (to pf_predict's `moving`, through a back-edge)"};
  static constexpr Output<Image> kForeground{"foreground", "the foreground mask (8 bits, 255 = moving), at the frame's size"};
  static NodeContract contract() {
    return with_detection_level(
        NodeContract("motion_cue", "cue: foreground share of each particle's patch (MOG2 background subtraction), and the moving flag")
            .input(kImage)
            .input(kParticles)
            .optional_input(kForegroundIn)
            .optional_input(kHold)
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
            .param(ParamSpec::boolean("normalize_gain", "scale each frame to the first frame's mean brightness before subtracting")
                       .defaults_to(true))
            .param(ParamSpec::integer("blur",
                                      "Gaussian smoothing of a brightened frame, kernel side at the subtraction's scale (odd; 1: none)")
                       .defaults_to(5)
                       .range(1, 31)
                       .in_unit("px"))
            .param(ParamSpec::real("blur_from_gain", "smooth only frames the normalization brightens at least this much")
                       .defaults_to(1.5)
                       .at_least(1))
            .param(ParamSpec::real("hold_margin", "grows each held box on every side").defaults_to(10.0).at_least(0).in_unit("px"))
            .param(ParamSpec::real("full_fraction", "foreground share of a patch that scores the full value when no particle has more")
                       .defaults_to(0.3)
                       .range(0.01, 1))
            .param(ParamSpec::real("sudden_area",
                                   "a region this large that turns foreground in one frame, farther than `sudden_reach` from the last "
                                   "frame's foreground, is a change of the room, not a mover: foreground only where the frame then differs "
                                   "from it (0: off)")
                       .defaults_to(0.0)
                       .at_least(0)
                       .in_unit("px"))
            .param(ParamSpec::real("sudden_reach", "how far a walker gets from the last frame's foreground in one frame")
                       .defaults_to(6.0)
                       .at_least(1)
                       .in_unit("px"))
            .param(ParamSpec::real("sudden_difference",
                                   "how far (any channel) a pixel of a sudden change must get from its picture to be foreground")
                       .defaults_to(25.0)
                       .range(1, 255)
                       .in_unit("grey levels"))
            .param(ParamSpec::real("sudden_max_fraction", "a sudden change over more of the frame is a light switch, left to MOG2")
                       .defaults_to(0.1)
                       .range(0, 1))
            .param(ParamSpec::real("moving_fraction", "expected foreground share under the particles that sets `moving`")
                       .defaults_to(0.1)
                       .range(0, 1)),
        0.5);
  }
  void open(Context& ctx) override {
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    level_.emplace(detection_level(ctx));
    blur_ = static_cast<int>(ctx.param<std::int64_t>("blur"));
    if (blur_ % 2 == 0) ctx.fail(fmt::format("parameter 'blur' must be odd (a kernel centred on the pixel), got {}", blur_));
    if (ctx.connected(kForegroundIn.name) && ctx.connected(kHold.name))
      ctx.fail(
          "input 'hold' needs this node's own background model, but 'foreground' is connected: hold the boxes on the motion_cue that "
          "subtracts");
    if (ctx.connected(kForegroundIn.name) && ctx.param<double>("sudden_area") > 0)
      ctx.fail(
          "parameter 'sudden_area' needs this node's own background model, but 'foreground' is connected: set it on the motion_cue "
          "that subtracts");
    if (!ctx.connected(kForegroundIn.name)) {
      subtractor_ = cv::createBackgroundSubtractorMOG2(static_cast<int>(ctx.param<std::int64_t>("history")),
                                                       ctx.param<double>("var_threshold"), false);
      if (const double area = ctx.param<double>("sudden_area"); area > 0) {
        const double scale = ctx.param<double>("scale");
        sudden_.emplace(SuddenChangeOptions{.min_area = area * scale * scale,
                                            .reach = std::max(1, static_cast<int>(std::lround(ctx.param<double>("sudden_reach") * scale))),
                                            .difference = ctx.param<double>("sudden_difference"),
                                            .max_age = ctx.param<std::int64_t>("history"),
                                            .max_fraction = ctx.param<double>("sudden_max_fraction")});
      }
    }
  }
  void process(Context& ctx) override {
    const cv::Mat& frame = bgr_of(ctx, kImage);
    cv::Mat mask = foreground(ctx, frame);
    cv::Mat integral;
    cv::integral(mask, integral, CV_32S);
    ParticleSet scores = ctx.require(kParticles);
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
    ctx.emit(kForeground, ctx.timestamp(), Image{ReadOnlyMat(std::move(mask)), ctx.require(kImage).capture_time, "foreground"});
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
    double gain = 1.0;
    if (ctx.param<bool>("normalize_gain")) {
      const cv::Scalar m = cv::mean(small);
      const double brightness = std::max(1.0, (m[0] + m[1] + m[2]) / 3.0);
      if (!reference_brightness_) reference_brightness_ = brightness;
      gain = std::min(kMaxGain, *reference_brightness_ / brightness);
      small.convertTo(small, -1, gain);
    }
    if (blur_ > 1 && gain >= ctx.param<double>("blur_from_gain")) cv::GaussianBlur(small, small, cv::Size(blur_, blur_), 0);
    // MOG2's own learning schedule (a running mean, then 1/history), counted here: a held frame calls
    // apply() twice, and MOG2 would count it twice.
    ++frames_;
    const double rate = 1.0 / static_cast<double>(std::min(2 * frames_, ctx.param<std::int64_t>("history")));
    const std::vector<cv::Rect> held = held_boxes(ctx, scale, small.size());
    if (held.empty()) {
      subtractor_->apply(small, mask_small, rate);
    } else {
      subtractor_->apply(small, mask_small, 0.0);
      cv::Mat background, learnt = small.clone(), unused;
      subtractor_->getBackgroundImage(background);
      for (const cv::Rect& r : held) background(r).copyTo(learnt(r));
      subtractor_->apply(learnt, unused, rate);
    }
    if (sudden_) mask_small = sudden_->filter(small, mask_small);
    cv::resize(mask_small, mask, frame.size(), 0, 0, cv::INTER_NEAREST);
    return mask;
  }

  // The held boxes in the subtraction's pixels, clipped to the frame (empty boxes dropped).
  std::vector<cv::Rect> held_boxes(const Context& ctx, double scale, cv::Size size) const {
    std::vector<cv::Rect> out;
    const Tracks* hold = ctx.get(kHold);
    if (!hold) return out;
    const double m = ctx.param<double>("hold_margin");
    for (const Track& t : hold->items) {
      const cv::Rect r =
          cv::Rect(cv::Point(static_cast<int>(std::floor((t.box.x - m) * scale)), static_cast<int>(std::floor((t.box.y - m) * scale))),
                   cv::Point(static_cast<int>(std::ceil((t.box.x + t.box.width + m) * scale)),
                             static_cast<int>(std::ceil((t.box.y + t.box.height + m) * scale)))) &
          cv::Rect(cv::Point(0, 0), size);
      if (!r.empty()) out.push_back(r);
    }
    return out;
  }

  // A frame gone black is not brightened beyond this: it would be noise alone.
  static constexpr double kMaxGain = 16.0;

  int patch_ = 0, blur_ = 1;
  std::int64_t frames_ = 0;
  std::optional<double> reference_brightness_;
  std::optional<DetectionLevel> level_;
  cv::Ptr<cv::BackgroundSubtractorMOG2> subtractor_;
  std::optional<SuddenChanges> sudden_;
};

PERCEPT_REGISTER_NODE(MotionCue);

}  // namespace percept::tracking
