// A fifth cue, beyond the seed's four: a rigid target's known look from above (top_view_template.hpp),
// scored at each particle's position and heading. The robot is ours and its top is known, a light
// disc with a red heading marker (config/ksera/robot_top.png), so its filter need not learn it from a
// moving blob as the memories do, and it finds the robot also when the robot stands still, where the
// motion cue has nothing to see. Weight = detection level × max(0, correlation).
#include <fmt/format.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "cue_node.hpp"
#include "percept/plugin.hpp"
#include "top_view_template.hpp"

namespace percept::tracking {

class TemplateCue final : public Node, CuePorts {
 public:
  static constexpr Output<ParticleSet> kDetections{
      "detections", "every `search_every` frames the best poses over the whole frame, weight = correlation (to pf_predict.proposals)"};
  static NodeContract contract() {
    return with_detection_level(
        NodeContract("template_cue",
                     "cue: correlation of a rigid target's known top view (an image) with the frame at each particle's pose")
            .input(kImage)
            .input(kParticles)
            .output(kScores)
            .output(kDetections)
            .param(ParamSpec::existing_file("template", "the target seen from above, heading along +x, transparent around it (PNG)"))
            .param(ParamSpec::real("template_width", "the template image's width on the target").greater_than(0).in_unit("m"))
            .param(ParamSpec::real("plane_height", "height of the target's top above the floor").defaults_to(0.58).at_least(0).in_unit("m"))
            .param(ParamSpec::existing_file("camera", "ceiling camera calibration (YAML)"))
            .param(ParamSpec::integer("step", "template pixels between sample points").defaults_to(4).range(1, 64).in_unit("px"))
            .param(ParamSpec::integer("search_every", "frames between searches of the whole frame; 0: never").defaults_to(0).at_least(0))
            .param(ParamSpec::integer("search_step", "grid step of the search").defaults_to(6).range(1, 256).in_unit("px"))
            .param(ParamSpec::integer("search_headings", "headings tried at each grid point").defaults_to(12).range(1, 360))
            .param(ParamSpec::integer("search_count", "most poses a search reports").defaults_to(5).range(1, 1000))
            .param(
                ParamSpec::real("search_separation", "least distance between reported poses").defaults_to(20.0).at_least(0).in_unit("px"))
            .param(ParamSpec::real("search_min", "least correlation of a reported pose").defaults_to(0.5).range(-1, 1)),
        0.5);
  }
  void open(Context& ctx) override {
    const std::string file = ctx.param<std::string>("template");
    const cv::Mat image = cv::imread(file, cv::IMREAD_UNCHANGED);
    if (image.empty()) ctx.fail(fmt::format("parameter 'template': '{}' is not an image OpenCV can read", file));
    try {
      template_.emplace(image, ctx.param<double>("template_width"), static_cast<int>(ctx.param<std::int64_t>("step")));
    } catch (const std::invalid_argument& e) {
      ctx.fail(fmt::format("parameter 'template': '{}': {}", file, e.what()));
    }
    camera_.emplace(ceiling_camera_of(ctx, {"plane_height"}));
    level_.emplace(detection_level(ctx));
  }
  void process(Context& ctx) override {
    const cv::Mat& frame = bgr_of(ctx, kImage);
    if (frame.cols != camera_->width() || frame.rows != camera_->height())
      ctx.fail(fmt::format("the frame is {}x{}, but parameter 'camera' is calibrated for {}x{}", frame.cols, frame.rows, camera_->width(),
                           camera_->height()));
    ParticleSet scores = ctx.require(kParticles);
    const double height = ctx.param<double>("plane_height");
    double best = 0;
    for (Particle& p : scores.particles) {
      p.weight = std::max(0.0, template_->score(frame, *camera_, height, p.x, p.y, p.heading));
      best = std::max(best, p.weight);
    }
    const double level = level_->update(best);
    for (Particle& p : scores.particles) p.weight *= level;
    ParticleSet detections;
    if (const auto every = ctx.param<std::int64_t>("search_every"); every > 0 && frames_++ % every == 0)
      detections.particles = template_->search(frame, *camera_,
                                               {.plane_height_m = height,
                                                .step_px = static_cast<int>(ctx.param<std::int64_t>("search_step")),
                                                .headings = static_cast<int>(ctx.param<std::int64_t>("search_headings")),
                                                .count = static_cast<int>(ctx.param<std::int64_t>("search_count")),
                                                .separation_px = ctx.param<double>("search_separation"),
                                                .min_score = ctx.param<double>("search_min")});
    ctx.emit(kDetections, ctx.timestamp(), std::move(detections));
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
  }

 private:
  std::optional<TopViewTemplate> template_;
  std::optional<CameraModel> camera_;
  std::optional<DetectionLevel> level_;
  std::int64_t frames_ = 0;
};

PERCEPT_REGISTER_NODE(TemplateCue);

}  // namespace percept::tracking
