// GCC-PHAT direction of arrival (algorithms.md §A1; seed 000 §4.1, eqs. 1–3): per window the time
// difference of every microphone pair, and for pair (0, 1) the azimuth θ = arccos(c·τ/d), c·τ/d
// clamped to [−1, 1]. The weighting (PHAT by default, or none, SCOT, ROTH, PHAT-β) and the
// interpolation factor are parameters so their effect can be compared with --variant.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "frame_checks.hpp"
#include "gcc.hpp"
#include "gcc_params.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class GccPhat final : public Node {
 public:
  static constexpr Input<AudioFrame> kFrames{"frames", "windows of two or more channels"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "azimuth from the pair (0, 1), one per window"};
  static constexpr Output<TimeDifferences> kTdoa{"tdoa", "time difference of every pair (i < j), one set per window"};
  static NodeContract contract() {
    NodeContract c("gcc_phat", "direction of arrival by generalized cross-correlation (GCC-PHAT and variants)");
    c.input(kFrames).output(kDirection).output(kTdoa);
    c.param(ParamSpec::real("noise_calibration",
                            "the first this many seconds hold noise only (conventions.md: every recording opens with a silent second): "
                            "learnt, then each frequency bin weighted by its speech presence against it; 0: off")
                .defaults_to(0.0)
                .at_least(0)
                .in_unit("s"));
    return declare_gcc_params(c);
  }

  void open(Context& ctx) override {
    options_ = gcc_options_from(ctx);
    pair_ = pair_geometry_from(ctx);
    noise_calibration_end_ = seconds_to_ns(ctx.param<double>("noise_calibration"));
  }

  void process(Context& ctx) override {
    const AudioFrame& f = ctx.require(kFrames);
    if (f.channels < 2) ctx.fail(fmt::format("needs at least 2 channels, got {} (check the source's channel selection)", f.channels));
    format_.check(ctx, f);
    check_finite(ctx, f);
    if (!gcc_) {
      rate_ = f.sample_rate;
      options_.max_lag_samples = pair_.lag_limit(0, 1, rate_);
      try {
        gcc_ = std::make_unique<Gcc>(static_cast<int>(f.frames()), rate_, options_);
      } catch (const std::invalid_argument& e) {
        ctx.fail(e.what());
      }
    }
    std::vector<std::span<const float>> channels;
    for (int c = 0; c < f.channels; ++c) channels.push_back(f.channel(c));
    gcc_->analyze(channels, ns_to_seconds(ctx.timestamp()));
    // The same windows as energy_gate's calibration: those stamped before its end.
    if (ctx.timestamp() < noise_calibration_end_) gcc_->learn_noise();
    TimeDifferences tdoa;
    LagEstimate front;
    for (int i = 0; i < f.channels; ++i)
      for (int j = i + 1; j < f.channels; ++j) {
        const LagEstimate e = i == 0 && j == 1 ? gcc_->lag(i, j) : gcc_->lag(i, j, pair_.lag_limit(i, j, rate_));
        if (i == 0 && j == 1) front = e;
        tdoa.pairs.push_back(TimeDifference{i, j, e.lag_samples / rate_, e.peak});
      }
    DirectionEstimate d;
    const double x = std::clamp(pair_.lag_sign * pair_.speed_of_sound * front.lag_samples / rate_ / pair_.mic_distance, -1.0, 1.0);
    d.azimuth_head_deg = std::acos(x) * 180.0 / M_PI;
    d.confidence = std::clamp(front.peak, 0.0, 1.0) * front.sharpness;
    d.evidence = "audio";
    ctx.emit(kDirection, ctx.timestamp(), d);
    ctx.emit(kTdoa, ctx.timestamp(), std::move(tdoa));
  }

 private:
  GccOptions options_;
  PairGeometry pair_;
  int rate_ = 0;
  Timestamp noise_calibration_end_ = 0;
  FrameFormat format_;
  std::unique_ptr<Gcc> gcc_;
};

PERCEPT_REGISTER_NODE(GccPhat);

}  // namespace percept::audio
