// A simulated robot head's pan joint on simulated time (issue 9): first-order dynamics toward the
// latest HeadCommand (pan_joint.hpp: τ, rate limit, range), read through an encoder with Gaussian
// noise of a fixed seed, published as HeadCommand packets (pan_deg: the measured pan, the convention
// the sim and fusion nodes share) at a fixed rate. It closes the loop: its `command` control input
// is a back-edge from head_controller, and its pan feeds sim_head_camera and sim_microphones
// through back-edges and the controller and fusion directly.
//
// Startup. A controller that answers once per period cannot command before its first period has
// ended, and the executor would wait for it before every sample (the loop stalls). `startup` says
// how long the head holds its initial pan without waiting: set it to the controller's first command
// time (head_controller: period + latency).
#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <random>

#include "pan_joint.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::actuators {

class SimHead final : public Node {
 public:
  static constexpr Input<HeadCommand> kCommand{"command", "absolute pan targets with a rate limit (a back-edge from the controller)"};
  static constexpr Output<HeadCommand> kPan{"pan", "the measured pan (pan_deg, positive to the left) at every sample"};
  static NodeContract contract() {
    return NodeContract("sim_head", "a simulated pan joint: first-order dynamics, rate and range limits, encoder noise, on simulated time")
        .source()
        .input(kCommand, HeadCommand{})
        .output(kPan)
        .param(ParamSpec::real("duration", "simulated time to run").greater_than(0.0).in_unit("s"))
        .param(ParamSpec::real("rate", "samples per second").defaults_to(100.0).range(1.0, 10000.0).in_unit("Hz"))
        .param(ParamSpec::real("time_constant", "of the first-order response").defaults_to(0.2).range(0.001, 10.0).in_unit("s"))
        .param(ParamSpec::real("max_rate", "the joint's speed limit").defaults_to(90.0).range(0.1, 1000.0).in_unit("deg/s"))
        .param(ParamSpec::real("range", "the pan stays within ±range").defaults_to(90.0).range(0.0, 180.0).in_unit("deg"))
        .param(ParamSpec::real("encoder_noise", "standard deviation of the measured pan's noise")
                   .defaults_to(0.2)
                   .range(0.0, 10.0)
                   .in_unit("deg"))
        .param(ParamSpec::integer("seed", "of the encoder noise").defaults_to(9).at_least(0))
        .param(ParamSpec::real("initial_pan", "the pan at t = 0").defaults_to(0.0).range(-180.0, 180.0).in_unit("deg"))
        .param(ParamSpec::real("startup", "the head holds its initial pan this long without waiting for commands")
                   .defaults_to(0.0)
                   .at_least(0.0)
                   .in_unit("s"));
  }

  void open(Context& ctx) override {
    rate_ = ctx.param<double>("rate");
    samples_ = static_cast<std::int64_t>(std::floor(ctx.param<double>("duration") * rate_)) + 1;
    startup_samples_ = static_cast<std::int64_t>(std::ceil(ctx.param<double>("startup") * rate_ - 1e-9));
    joint_.emplace(PanJointLimits{ctx.param<double>("time_constant"), ctx.param<double>("max_rate"), ctx.param<double>("range")},
                   ctx.param<double>("initial_pan"));
    noise_sigma_ = ctx.param<double>("encoder_noise");
    rng_.seed(static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed")));
    max_rate_ = ctx.param<double>("max_rate");
  }

  void process(Context& ctx) override {
    // The first call emits the whole startup interval: no command can be stamped inside it.
    const std::int64_t last = std::min(samples_, std::max(next_ + 1, next_ == 0 ? startup_samples_ : 0));
    const Packet& command = ctx.input(kCommand);
    const HeadCommand& c = command.get<HeadCommand>();
    const bool commanded = command.timestamp() != kTimestampMin;  // the declared initial value is no command
    for (; next_ < last; ++next_) {
      if (next_ > 0) {
        if (commanded)
          joint_->step(c.pan_deg, c.max_rate_deg_s, 1.0 / rate_);
        else
          joint_->step(joint_->pan_deg(), max_rate_, 1.0 / rate_);
      }
      HeadCommand measured;
      measured.pan_deg = joint_->pan_deg() + (noise_sigma_ > 0 ? noise_sigma_ * unit_normal_(rng_) : 0.0);
      measured.max_rate_deg_s = max_rate_;
      ctx.emit(kPan, time_of(next_), measured);
    }
    if (next_ >= samples_) return ctx.stop();
    // The next sample reads the commands stamped strictly before it.
    ctx.advance_bound(kPan.name, time_of(next_));
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(samples_));
  }

 private:
  Timestamp time_of(std::int64_t k) const { return static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / rate_)); }

  double rate_ = 100.0, max_rate_ = 90.0;
  std::int64_t samples_ = 0, startup_samples_ = 0, next_ = 0;
  std::optional<PanJoint> joint_;
  std::mt19937_64 rng_;
  double noise_sigma_ = 0.0;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
};

PERCEPT_REGISTER_NODE(SimHead);

}  // namespace percept::actuators
