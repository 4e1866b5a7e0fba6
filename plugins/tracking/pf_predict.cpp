// The prediction half of a KSERA particle filter (seed 001, B1, eq. 1's integral): the previous
// posterior (through a back-edge; before the first one, particles uniform over the image) moved by
// the transition model to the current frame. Person (eq. 3): a Gaussian random walk, wide while the
// motion cue's "moving" flag of the previous frame is set (the action a_{t-1}), narrow otherwise.
// Robot: the commanded velocity in force since the previous frame (conventions.md "Ceiling camera"
// motion update, on the floor through the ceiling camera's model when one is given) plus noise.
// `proposals` (a detector's poses, e.g. template_cue's `detections`) draw a share of the particles
// near where the target was seen, so a narrow likelihood is found without waiting for chance.
#include <fmt/format.h>

#include <optional>

#include "cue_node.hpp"
#include "particle_filter.hpp"
#include "percept/messages/actuator_commands.hpp"
#include "percept/messages/flag.hpp"
#include "percept/messages/image.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::tracking {

class PfPredict final : public Node {
 public:
  static constexpr Input<Image> kImage{"image", "the frame the particles are predicted to (its time and size)"};
  static constexpr Input<ParticleSet> kPosterior{"posterior", "the previous posterior (pf_update.particles through a back-edge)"};
  static constexpr Input<Flag> kMoving{"moving", "person model: the motion cue's flag of the previous frame (back-edge)"};
  static constexpr Input<BaseVelocity> kVelocity{"velocity", "robot model: the commanded velocity (back-edge or latest)"};
  static constexpr Input<ParticleSet> kProposals{"proposals", "poses a detector proposes, weighted (a cue's `detections`, back-edge)"};
  static constexpr Output<ParticleSet> kParticles{"particles", "the predicted particles, weights uniform"};
  static NodeContract contract() {
    return NodeContract("pf_predict",
                        "particle filter prediction: the previous posterior moved by the person's or the robot's motion model")
        .input(kImage)
        .input(kPosterior, ParticleSet{})
        .optional_input(kMoving)
        .optional_input(kVelocity)
        .optional_input(kProposals)
        .output(kParticles)
        .param(ParamSpec::choice("model", {"person", "robot"}, "person: (x, y) random walk; robot: (x, y, heading) commanded motion"))
        .param(ParamSpec::integer("particles", "particles of the filter").defaults_to(500).range(1, 1000000))
        .param(ParamSpec::integer("seed", "random seed (the same seed gives the same run)").defaults_to(1).at_least(0))
        .param(ParamSpec::real("sigma_still", "person: random-walk step while not moving").defaults_to(2.0).at_least(0).in_unit("px"))
        .param(ParamSpec::real("sigma_moving", "person: random-walk step while moving").defaults_to(8.0).at_least(0).in_unit("px"))
        .param(ParamSpec::real("position_noise", "robot: position noise per frame").defaults_to(1.5).at_least(0).in_unit("px"))
        .param(ParamSpec::real("heading_noise", "robot: heading noise per frame").defaults_to(0.05).at_least(0).in_unit("rad"))
        .param(ParamSpec::existing_file("camera", "robot: ceiling camera calibration (speed in m/s); empty: speed in px/s").defaults_to(""))
        .param(
            ParamSpec::real("plane_height", "robot: height of the tracked top above the floor").defaults_to(0.58).at_least(0).in_unit("m"))
        .param(
            ParamSpec::real("reseed_fraction", "share of particles redrawn uniformly each frame (recovery)").defaults_to(0.01).range(0, 1))
        .param(ParamSpec::real("proposal_fraction", "share of particles drawn around the proposals when there are any")
                   .defaults_to(0.05)
                   .range(0, 1))
        .param(ParamSpec::real("proposal_spread", "position spread of a draw around a proposal").defaults_to(3.0).at_least(0).in_unit("px"))
        .param(ParamSpec::real("proposal_heading_noise", "robot: heading spread of a draw around a proposal")
                   .defaults_to(0.3)
                   .at_least(0)
                   .in_unit("rad"));
  }

  void open(Context& ctx) override {
    robot_ = ctx.param<std::string>("model") == "robot";
    count_ = static_cast<int>(ctx.param<std::int64_t>("particles"));
    rng_.seed(static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed")));
    if (robot_ && !ctx.param<std::string>("camera").empty()) camera_ = ceiling_camera_of(ctx, {"plane_height"});
    floor_ = {camera_ ? &*camera_ : nullptr, ctx.param<double>("plane_height")};
    noise_ = {ctx.param<double>("position_noise"), ctx.param<double>("heading_noise")};
  }

  void process(Context& ctx) override {
    const Image& image = ctx.require(kImage);
    const ImageArea area{image.pixels.cols(), image.pixels.rows()};
    const ParticleSet& posterior = ctx.require(kPosterior);
    ParticleSet set = posterior.particles.empty() ? uniform_particles(count_, area, robot_, rng_) : posterior;
    const double dt = previous_ ? ns_to_seconds(ctx.timestamp() - *previous_) : 0.0;
    previous_ = ctx.timestamp();
    if (robot_) {
      const BaseVelocity* v = ctx.get(kVelocity);
      commanded_motion(set, {v ? v->speed : 0.0, v ? v->turn_rate : 0.0, dt}, noise_, floor_, area, rng_);
    } else {
      const Flag* moving = ctx.get(kMoving);
      random_walk(set, ctx.param<double>(moving && moving->value ? "sigma_moving" : "sigma_still"), area, rng_);
    }
    reseed_uniform(set, ctx.param<double>("reseed_fraction"), area, robot_, rng_);
    if (const ParticleSet* proposals = ctx.get(kProposals))
      reseed_around(set, *proposals, ctx.param<double>("proposal_fraction"), ctx.param<double>("proposal_spread"),
                    robot_ ? ctx.param<double>("proposal_heading_noise") : 0.0, area, rng_);
    for (Particle& p : set.particles) p.weight = 1.0 / static_cast<double>(set.particles.size());
    ctx.emit(kParticles, ctx.timestamp(), std::move(set));
  }

 private:
  bool robot_ = false;
  int count_ = 0;
  ParticleRng rng_;
  std::optional<CameraModel> camera_;
  FloorProjection floor_;
  MotionNoise noise_;
  std::optional<Timestamp> previous_;
};

PERCEPT_REGISTER_NODE(PfPredict);

}  // namespace percept::tracking
