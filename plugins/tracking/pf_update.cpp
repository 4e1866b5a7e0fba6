// The update half of a KSERA particle filter (seed 001, B1, eqs. 1-2): the predicted particles
// weighted by the cues' combination (sigma_pi, or one cue alone), the weighted-mean estimate with its
// spread, then systematic resampling into the posterior that pf_predict reads back.
//
// `exclude` keeps one filter off another's target: the person's filter takes the robot filter's
// track, and particles inside that box (grown by `exclusion_margin`) lose their weight, so the moving
// robot, which the motion cue sees as well as the person, cannot capture the person's particles.
// When two filters exclude each other, `exclude_only_surer` gives a contested target to the filter
// more sure of it: a box whose track is less confident than this filter's own last track is not
// excluded. Without it, a robot filter that strays onto the person pushes the person's filter off its
// own target and onto the robot, and each then keeps the other out: the two swap for good.
//
// The track's box follows the ground truth's convention (the silhouette's bounding box): with a
// `camera`, the estimate is taken to be at `tracked_height` (the cues see the shoulders and head, or
// the robot's top), that point's feet are the track's floor position (metres, room frame), and the box is centred half-way between that
// point's feet on the floor and its top at `target_height` in the image; a ceiling camera sees a standing person's head well outside their
// feet, so the raw estimate would sit off the silhouette's centre.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "cue_node.hpp"
#include "particle_filter.hpp"
#include "percept/messages/tracks.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class PfUpdate final : public Node {
 public:
  static constexpr Input<ParticleSet> kPredicted{"predicted", "pf_predict's particles"};
  static constexpr Input<ParticleSet> kWeights{"weights", "the same particles in the same order, weight = the cues' score"};
  static constexpr Input<Tracks> kExclude{"exclude", "another filter's tracks whose boxes this filter must stay out of"};
  static constexpr Output<Tracks> kTracks{"tracks", "the estimate as one box (empty while the filter is not sure)"};
  static constexpr Output<ParticleSet> kParticles{"particles", "the resampled posterior (to pf_predict through a back-edge)"};
  static constexpr Output<Pose2D> kPose{"pose",
                                        "the weighted mean (x, y in pixels; heading, the circular mean, for the robot) every frame"};
  static constexpr Output<ParticleSet> kWeighted{"weighted", "the predicted particles with their normalized weights (overlay)"};
  static NodeContract contract() {
    return NodeContract("pf_update", "particle filter update: weighted-mean estimate as a track, systematic resampling")
        .input(kPredicted)
        .input(kWeights)
        .optional_input(kExclude)
        .output(kTracks)
        .output(kParticles)
        .output(kPose)
        .output(kWeighted)
        .param(ParamSpec::integer("id", "the track id (MOTChallenge: person 1, robot 100)").defaults_to(1).at_least(1))
        .param(
            ParamSpec::real_list("box_size", "width and height of the track's box").defaults_to(std::vector<double>{40, 40}).in_unit("px"))
        .param(
            ParamSpec::real("min_confidence", "emit a track when this share of the weight is inside its box").defaults_to(0.5).range(0, 1))
        .param(ParamSpec::integer("seed", "random seed of the resampling").defaults_to(2).at_least(0))
        .param(ParamSpec::existing_file("camera", "ceiling camera calibration for the box's geometry; empty: box centred on the estimate")
                   .defaults_to(""))
        .param(ParamSpec::real("tracked_height", "with camera: height above the floor of what the cues track")
                   .defaults_to(1.4)
                   .at_least(0)
                   .in_unit("m"))
        .param(ParamSpec::real("target_height", "with camera: height of the target's top").defaults_to(1.7).at_least(0).in_unit("m"))
        .param(ParamSpec::real("exclusion_margin", "grows each excluded box on every side").defaults_to(10.0).at_least(0).in_unit("px"))
        .param(ParamSpec::boolean("exclude_only_surer",
                                  "stay out of an excluded box only when its track is at least as confident as this filter's last one")
                   .defaults_to(false));
  }

  void open(Context& ctx) override {
    box_ = ctx.param<std::vector<double>>("box_size");
    if (box_.size() != 2 || box_[0] <= 0 || box_[1] <= 0)
      ctx.fail(fmt::format("parameter 'box_size' must be [width, height] with both > 0, got {} values", box_.size()));
    rng_.seed(static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed")));
    if (!ctx.param<std::string>("camera").empty()) camera_ = ceiling_camera_of(ctx, {"tracked_height", "target_height"});
  }

  void process(Context& ctx) override {
    const ParticleSet& predicted = ctx.require(kPredicted);
    const ParticleSet& scored = ctx.require(kWeights);
    if (predicted.particles.empty()) ctx.fail("the predicted particle set is empty: pf_predict needs `particles` >= 1");
    if (scored.particles.size() != predicted.particles.size())
      ctx.fail(fmt::format("'weights' has {} particles but 'predicted' has {}: connect the cue or sigma_pi that scored these particles",
                           scored.particles.size(), predicted.particles.size()));
    std::vector<double> raw(scored.particles.size());
    for (std::size_t i = 0; i < raw.size(); ++i) raw[i] = scored.particles[i].weight;
    if (const Tracks* exclude = ctx.get(kExclude))
      suppress_excluded(predicted, *exclude, ctx.param<double>("exclusion_margin"),
                        ctx.param<bool>("exclude_only_surer") ? std::optional<double>(last_confidence_) : std::nullopt, raw);
    const std::vector<double> w = normalized_weights(raw);
    const Estimate e = weighted_mean(predicted, w, box_[0], box_[1]);
    Tracks tracks;
    if (e.mass_in_box >= ctx.param<double>("min_confidence")) tracks.items.push_back(track_at(ctx, e.x, e.y, e.mass_in_box));
    last_confidence_ = tracks.items.empty() ? 0.0 : e.mass_in_box;
    ParticleSet weighted = predicted;
    for (std::size_t i = 0; i < w.size(); ++i) weighted.particles[i].weight = w[i];
    ctx.emit(kTracks, ctx.timestamp(), std::move(tracks));
    ctx.emit(kParticles, ctx.timestamp(), systematic_resample(predicted, w, rng_));
    ctx.emit(kPose, ctx.timestamp(), Pose2D{e.x, e.y, e.heading, "image"});
    ctx.emit(kWeighted, ctx.timestamp(), std::move(weighted));
  }

 private:
  Track track_at(const Context& ctx, double x, double y, double confidence) const {
    Track t{static_cast<int>(ctx.param<std::int64_t>("id")), {}, confidence, std::nullopt};
    if (camera_) {
      const FloorPoint feet = camera_->floor_of({x, y}, ctx.param<double>("tracked_height"));
      const PixelPoint centre = silhouette_centre(*camera_, feet, ctx.param<double>("target_height"));
      x = centre.u;
      y = centre.v;
      t.floor = FloorPosition{feet.x, feet.y};
    }
    t.box = Box{x - box_[0] / 2, y - box_[1] / 2, box_[0], box_[1]};
    return t;
  }

  // Zeroes the weights inside every excluded box (grown by `margin`), or, given `own_confidence`,
  // inside those whose track is at least that sure.
  static void suppress_excluded(const ParticleSet& set, const Tracks& exclude, double margin, std::optional<double> own_confidence,
                                std::vector<double>& raw) {
    for (const Track& t : exclude.items) {
      if (own_confidence && t.confidence < *own_confidence) continue;
      for (std::size_t i = 0; i < raw.size(); ++i) {
        const Particle& p = set.particles[i];
        if (p.x >= t.box.x - margin && p.x <= t.box.x + t.box.width + margin && p.y >= t.box.y - margin &&
            p.y <= t.box.y + t.box.height + margin)
          raw[i] = 0.0;
      }
    }
  }

  std::vector<double> box_;
  ParticleRng rng_;
  std::optional<CameraModel> camera_;
  double last_confidence_ = 0.0;
};

PERCEPT_REGISTER_NODE(PfUpdate);

}  // namespace percept::tracking
