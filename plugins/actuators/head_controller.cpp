// Turns the robot head toward the fused speaker azimuth (issue 9; the seed's experiment 2,
// algorithms.md §A7): once per period, from the FusedEstimate of [T − period, T) and the measured
// pan, the goal is the absolute pan  current pan + gain·(θ̂ − 90°)  (conventions.md: the head
// frame's straight ahead is 90°), clamped to ±pan_range. A correction smaller than `fine_band` is
// within about one bin of the estimate's resolution (10° bins): it gets `fine_gain` instead, which
// damps the limit cycle in which the head would jump between two poses whose estimates fall in
// neighbouring bins. The head holds (the goal stays) when the
// estimate has no evidence or too little confidence, when θ̂ is within the dead band of straight
// ahead, or when the period was `moving` (the measured pan changed by more than moving_threshold
// within it: both sensors then smeared the speaker over the turn).
//
// The command stream is a setpoint profile toward the goal (setpoint_profile.hpp: rate and
// acceleration limits), `control_rate` setpoints per second, each stamped when it takes effect:
// the period's setpoints run from T + latency to T + period + latency. `latency` is the time to
// close the period and compute (the audio frame that closes it ends after T).
//
// Closed loop. The controller is on a cycle (sim_head → sensors → fusion → controller → sim_head)
// whose histograms declare an output lag of one period, so the executor cannot see by itself that
// no command will come before the next period end; the controller says so (advance_bound), which
// lets the head and the sensors run up to there. An estimate that is not on the period grid then
// stops the run with a message naming `period`.
//
// On close (end of stream, SIGINT, a failure elsewhere) it emits a final hold: the last measured pan.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "percept/node.hpp"
#include "percept/plugin.hpp"
#include "setpoint_profile.hpp"

namespace percept::actuators {

class HeadController final : public Node {
 public:
  static constexpr Input<FusedEstimate> kEstimate{"estimate", "one fused estimate per period, stamped at its end (head frame)"};
  static constexpr Input<HeadCommand> kPan{"pan", "the measured pan (pan_deg) of the head, every sample"};
  static constexpr Output<HeadCommand> kCommand{"command", "absolute pan setpoints with the rate limit, stamped when they take effect"};
  static constexpr Output<Event> kDecision{"decision", "per estimate: `steer` (with the goal) or `hold` (with the reason)"};
  static NodeContract contract() {
    return NodeContract("head_controller",
                        "turns the head toward the fused azimuth: P control with dead band, rate and acceleration limits, holds")
        .input(kEstimate)
        .input(kPan)
        .output(kCommand)
        .output(kDecision)
        .param(ParamSpec::real("period", "the estimates' period (the fusion period); one goal per period")
                   .defaults_to(1.0)
                   .range(0.05, 60.0)
                   .in_unit("s"))
        .param(ParamSpec::real("latency", "from a period's end to its first setpoint").defaults_to(0.1).range(0.001, 10.0).in_unit("s"))
        .param(ParamSpec::real("control_rate", "setpoints per second").defaults_to(20.0).range(1.0, 1000.0).in_unit("Hz"))
        .param(ParamSpec::real("gain", "proportional gain on θ̂ − 90°").defaults_to(1.0).range(0.05, 2.0))
        .param(ParamSpec::real("dead_band", "no new goal while |θ̂ − 90°| is below this").defaults_to(5.0).range(0.0, 90.0).in_unit("deg"))
        .param(ParamSpec::real("fine_band", "corrections |θ̂ − 90°| below this use `fine_gain`")
                   .defaults_to(15.0)
                   .range(0.0, 90.0)
                   .in_unit("deg"))
        .param(ParamSpec::real("fine_gain", "proportional gain on small corrections").defaults_to(0.5).range(0.05, 2.0))
        .param(ParamSpec::real("max_rate", "speed limit of the setpoints").defaults_to(60.0).range(1.0, 360.0).in_unit("deg/s"))
        .param(ParamSpec::real("max_acceleration", "acceleration limit of the setpoints")
                   .defaults_to(180.0)
                   .range(1.0, 10000.0)
                   .in_unit("deg/s^2"))
        .param(ParamSpec::real("min_confidence", "hold when the estimate's confidence is below this").defaults_to(0.2).range(0.0, 1.0))
        .param(ParamSpec::real("moving_threshold", "a period whose measured pan changed by more than this is `moving`")
                   .defaults_to(5.0)
                   .range(0.0, 180.0)
                   .in_unit("deg"))
        .param(ParamSpec::real("pan_range", "goals stay within ±pan_range").defaults_to(90.0).range(0.0, 180.0).in_unit("deg"));
  }

  void open(Context& ctx) override {
    period_ = seconds_to_ns(ctx.param<double>("period"));
    latency_ = seconds_to_ns(ctx.param<double>("latency"));
    if (latency_ >= period_)
      ctx.fail(fmt::format("`latency` ({} s) must be shorter than `period` ({} s): a period's setpoints would overlap the next one's",
                           format_seconds(latency_), format_seconds(period_)));
    step_ = seconds_to_ns(1.0 / ctx.param<double>("control_rate"));
    gain_ = ctx.param<double>("gain");
    dead_band_ = ctx.param<double>("dead_band");
    fine_band_ = ctx.param<double>("fine_band");
    fine_gain_ = ctx.param<double>("fine_gain");
    max_rate_ = ctx.param<double>("max_rate");
    min_confidence_ = ctx.param<double>("min_confidence");
    moving_threshold_ = ctx.param<double>("moving_threshold");
    pan_range_ = ctx.param<double>("pan_range");
    profile_.emplace(max_rate_, ctx.param<double>("max_acceleration"));
    next_estimate_ = period_;
  }

  void process(Context& ctx) override {
    const Timestamp t = ctx.timestamp();
    if (const HeadCommand* pan = ctx.get(kPan)) {
      if (!pan_) profile_->reset(pan->pan_deg);
      pan_ = pan->pan_deg;
      last_pan_time_ = t;
      // The pan range of the current period [next_estimate_ − period, next_estimate_].
      period_min_ = std::min(period_min_, pan->pan_deg);
      period_max_ = std::max(period_max_, pan->pan_deg);
    }
    if (const FusedEstimate* e = ctx.get(kEstimate)) {
      if (t < next_estimate_)
        ctx.fail(
            fmt::format("an estimate stamped {} s arrived, but with `period` = {} s the next one is due at {} s: set `period` to the "
                        "fusion rule's period",
                        format_seconds(t), format_seconds(period_), format_seconds(next_estimate_)));
      decide(ctx, *e, t);
      next_estimate_ = t + period_;
      period_min_ = period_max_ = pan_.value_or(0.0);
    }
    // Nothing is commanded before the next period's first setpoint (see "Closed loop" above).
    ctx.advance_bound(kCommand.name, std::max(next_command_, next_estimate_ + latency_));
  }

  void close(Context& ctx) override {
    if (!pan_) return;
    HeadCommand hold;
    hold.pan_deg = *pan_;
    hold.max_rate_deg_s = max_rate_;
    // After a stop the inputs may have moved on past the last set: no earlier than promised downstream.
    ctx.emit(kCommand, std::max({next_command_, next_estimate_ + latency_, last_pan_time_ + 1, ctx.earliest_stamp(kCommand)}), hold);
    ctx.emit(kDecision, std::max({last_decision_ + 1, last_pan_time_ + 1, ctx.earliest_stamp(kDecision)}),
             Event{"hold", fmt::format("final hold at {:.2f}°", *pan_)});
  }

 private:
  void decide(Context& ctx, const FusedEstimate& e, Timestamp t) {
    if (!pan_) return;  // no pan measured yet: nothing to steer from
    const double pan = *pan_;
    std::string reason;
    if (!e.has_estimate() || e.evidence == "none")
      reason = "no evidence";
    else if (e.confidence < min_confidence_)
      reason = fmt::format("confidence {:.2f} < {:.2f}", e.confidence, min_confidence_);
    else if (period_max_ - period_min_ > moving_threshold_)
      reason = fmt::format("moving: the pan changed by {:.1f}° in the period", period_max_ - period_min_);
    else if (std::fabs(e.azimuth_head_deg - 90.0) < dead_band_)
      reason = fmt::format("in the dead band: θ̂ = {:.1f}°", e.azimuth_head_deg);
    if (reason.empty()) {
      const double offset = e.azimuth_head_deg - 90.0;
      goal_ = std::clamp(pan + (std::fabs(offset) < fine_band_ ? fine_gain_ : gain_) * offset, -pan_range_, pan_range_);
      ctx.emit(kDecision, t,
               Event{"steer", fmt::format("θ̂ = {:.1f}° ({}, confidence {:.2f}) at pan {:.1f}°: goal {:.1f}°", e.azimuth_head_deg,
                                          e.evidence, e.confidence, pan, *goal_)});
    } else {
      ctx.emit(kDecision, t, Event{"hold", reason});
    }
    last_decision_ = t;
    if (!goal_) goal_ = pan;
    // This period's setpoints, from T + latency to T + period + latency.
    const double dt = static_cast<double>(step_) * 1e-9;
    for (Timestamp s = std::max(t + latency_, next_command_); s < t + period_ + latency_; s += step_) {
      profile_->step(*goal_, dt);
      HeadCommand c;
      c.pan_deg = profile_->position_deg();
      c.max_rate_deg_s = max_rate_;
      ctx.emit(kCommand, s, c);
      next_command_ = s + step_;
    }
  }

  Timestamp period_ = 0, latency_ = 0, step_ = 0;
  double gain_ = 1, dead_band_ = 5, fine_band_ = 15, fine_gain_ = 0.5, max_rate_ = 60, min_confidence_ = 0.2, moving_threshold_ = 5,
         pan_range_ = 90;
  std::optional<SetpointProfile> profile_;
  std::optional<double> pan_, goal_;
  double period_min_ = std::numeric_limits<double>::infinity(), period_max_ = -std::numeric_limits<double>::infinity();
  Timestamp next_estimate_ = 0, next_command_ = 0, last_pan_time_ = 0, last_decision_ = 0;
};

PERCEPT_REGISTER_NODE(HeadController);

}  // namespace percept::actuators
