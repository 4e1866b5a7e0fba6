// KSERA cue 1 (seed 001, B2): the colour memory. Scores the patch at every particle by the
// Bhattacharyya similarity of its hue-saturation histogram to the remembered one (color_histogram.hpp
// says why H-S), times the cue's detection level. The memory learns at the filter's previous
// estimate, in the frame it was made on, whenever that estimate is confident; a target known in advance (the robot) starts from
// `reference_bgr` instead of from nothing.
#include <fmt/format.h>

#include <optional>

#include "color_histogram.hpp"
#include "cue_node.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/pose.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class ColorMemoryCue final : public Node, MemoryCuePorts {
 public:
  static NodeContract contract() {
    return with_detection_level(
        with_learning(
            NodeContract("color_memory", "cue: hue-saturation histogram of the target, adapted online, Bhattacharyya similarity")
                .input(kImage)
                .input(kParticles)
                .optional_input(kEstimate)
                .output(kScores)
                .param(ParamSpec::integer("patch", "side of the square patch at a particle").defaults_to(32).range(1, 4096).in_unit("px"))
                .param(ParamSpec::integer("hue_bins", "hue bins").defaults_to(16).range(1, 30))
                .param(ParamSpec::integer("saturation_bins", "saturation bins").defaults_to(8).range(1, 8))
                .param(ParamSpec::integer("min_saturation", "below it a pixel counts as achromatic").defaults_to(40).range(0, 254))
                .param(ParamSpec::real("sigma", "similarity exp(-d^2/(2 sigma^2)) of Bhattacharyya distance d")
                           .defaults_to(0.2)
                           .greater_than(0))
                .param(ParamSpec::real("learning_rate", "share of the new histogram blended into the memory per frame")
                           .defaults_to(0.05)
                           .range(0, 1))
                .param(
                    ParamSpec::real_list("reference_bgr", "known colours b,g,r,b,g,r,... the memory starts from; empty: learn from nothing")
                        .defaults_to(std::vector<double>{}))),
        0.5);
  }
  void open(Context& ctx) override {
    bins_ = {static_cast<int>(ctx.param<std::int64_t>("hue_bins")), static_cast<int>(ctx.param<std::int64_t>("saturation_bins")),
             static_cast<int>(ctx.param<std::int64_t>("min_saturation")), 30};
    patch_ = static_cast<int>(ctx.param<std::int64_t>("patch"));
    memory_.emplace(ctx.param<double>("learning_rate"));
    level_.emplace(detection_level(ctx));
    const auto reference = ctx.param<std::vector<double>>("reference_bgr");
    if (reference.size() % 3 != 0)
      ctx.fail(fmt::format("parameter 'reference_bgr' must hold b,g,r triples, got {} values", reference.size()));
    std::vector<cv::Vec3b> colours;
    for (std::size_t i = 0; i + 2 < reference.size(); i += 3)
      colours.push_back(cv::Vec3b(cv::saturate_cast<uchar>(reference[i]), cv::saturate_cast<uchar>(reference[i + 1]),
                                  cv::saturate_cast<uchar>(reference[i + 2])));
    if (!colours.empty()) memory_->learn(histogram_of_colours(colours, bins_));
  }
  void process(Context& ctx) override {
    if (const auto at = confident_estimate(ctx, kEstimate, previous_time_))
      memory_->learn(patch_histogram(previous_bins_, checked_patch(ctx, *at, patch_, previous_bins_.size()), bins_.count()));
    const cv::Mat bins = hs_bin_image(bgr_of(ctx, kImage), bins_);
    const ParticleSet& particles = ctx.require(kParticles);
    ParticleSet scores = particles;
    double best = 0;
    for (Particle& p : scores.particles) {
      p.weight = memory_->empty()
                     ? 0.0
                     : bhattacharyya_similarity(patch_histogram(bins, checked_patch(ctx, {p.x, p.y}, patch_, bins.size()), bins_.count()),
                                                memory_->model(), ctx.param<double>("sigma"));
      best = std::max(best, p.weight);
    }
    const double level = level_->update(best);
    for (Particle& p : scores.particles) p.weight *= level;
    previous_bins_ = bins;
    previous_time_ = ctx.timestamp();
    ctx.emit(kScores, ctx.timestamp(), std::move(scores));
  }

 private:
  HsBins bins_;
  int patch_ = 0;
  std::optional<ColorMemory> memory_;
  std::optional<DetectionLevel> level_;
  cv::Mat previous_bins_;  // the previous frame's, where the estimate that arrives next was made
  std::optional<Timestamp> previous_time_;
};

PERCEPT_REGISTER_NODE(ColorMemoryCue);

}  // namespace percept::tracking
