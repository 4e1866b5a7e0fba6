// GCC-PHAT direction of arrival (algorithms.md §A1; seed 000 §4.1, eqs. 1–3): per window the time
// difference of every microphone pair, and for pair (0, 1) the azimuth θ = arccos(c·τ/d), c·τ/d
// clamped to [−1, 1]. The weighting (PHAT by default, or none, SCOT, ROTH, PHAT-β) and the
// interpolation factor are parameters so their effect can be compared with --variant.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "gcc.hpp"
#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class GccPhat final : public Node {
 public:
  static constexpr Input<AudioFrame> kFrames{"frames", "windows of two or more channels"};
  static constexpr Output<DirectionEstimate> kDirection{"direction", "azimuth from the pair (0, 1), one per window"};
  static constexpr Output<TimeDifferences> kTdoa{"tdoa", "time difference of every pair (i < j), one set per window"};
  static NodeContract contract() {
    return NodeContract("gcc_phat", "direction of arrival by generalized cross-correlation (GCC-PHAT and variants)")
        .input(kFrames)
        .output(kDirection)
        .output(kTdoa)
        .param(
            ParamSpec::choice("weighting", {"phat", "none", "scot", "roth", "phat_beta"}, "cross-spectrum weighting").defaults_to("phat"))
        .param(ParamSpec::real("beta", "PHAT-β exponent").defaults_to(0.7).range(0, 1))
        .param(ParamSpec::choice("window_function", {"hann", "hamming", "rect"}, "taper applied to each window").defaults_to("hann"))
        .param(ParamSpec::real("min_freq", "lowest frequency used").defaults_to(0.0).at_least(0).in_unit("Hz"))
        .param(ParamSpec::real("max_freq", "highest frequency used; 0: Nyquist").defaults_to(0.0).at_least(0).in_unit("Hz"))
        .param(ParamSpec::integer("interpolation", "zero-padding factor of the inverse FFT (lag resolution 1/factor sample)")
                   .defaults_to(16)
                   .range(1, 64))
        .param(ParamSpec::real("mic_distance", "distance between microphones 0 and 1").defaults_to(0.135).greater_than(0).in_unit("m"))
        .param(ParamSpec::real("speed_of_sound", "speed of sound").defaults_to(343.0).range(300, 400).in_unit("m/s"))
        .param(ParamSpec::real("max_lag", "largest |lag| searched; 0: the physical limit d/c")
                   .defaults_to(0.0)
                   .at_least(0)
                   .in_unit("samples"));
  }

  void open(Context& ctx) override {
    options_.weighting = weighting_from_name(ctx.param<std::string>("weighting"));
    options_.beta = ctx.param<double>("beta");
    options_.window = ctx.param<std::string>("window_function");
    options_.min_freq_hz = ctx.param<double>("min_freq");
    options_.max_freq_hz = ctx.param<double>("max_freq");
    options_.interpolation = ctx.param<int>("interpolation");
    distance_ = ctx.param<double>("mic_distance");
    c_ = ctx.param<double>("speed_of_sound");
    max_lag_ = ctx.param<double>("max_lag");
  }

  void process(Context& ctx) override {
    const AudioFrame& f = *ctx.get(kFrames);
    if (f.channels < 2) ctx.fail(fmt::format("needs at least 2 channels, got {} (check the source's channel selection)", f.channels));
    if (!gcc_) {
      rate_ = f.sample_rate;
      options_.max_lag_samples = max_lag_ > 0 ? max_lag_ : distance_ / c_ * rate_;
      try {
        gcc_ = std::make_unique<Gcc>(static_cast<int>(f.frames()), rate_, options_);
      } catch (const std::invalid_argument& e) {
        ctx.fail(e.what());
      }
    }
    if (static_cast<int>(f.frames()) != gcc_->window() || f.sample_rate != rate_)
      ctx.fail(fmt::format("frames changed from {} samples at {} Hz to {} at {} Hz", gcc_->window(), rate_, f.frames(), f.sample_rate));
    std::vector<std::span<const float>> channels;
    for (int c = 0; c < f.channels; ++c) channels.push_back(f.channel(c));
    gcc_->analyze(channels);
    TimeDifferences tdoa;
    LagEstimate front;
    for (int i = 0; i < f.channels; ++i)
      for (int j = i + 1; j < f.channels; ++j) {
        const LagEstimate e = gcc_->lag(i, j);
        if (i == 0 && j == 1) front = e;
        tdoa.pairs.push_back(TimeDifference{i, j, e.lag_samples / rate_, e.peak});
      }
    DirectionEstimate d;
    const double x = std::clamp(c_ * front.lag_samples / rate_ / distance_, -1.0, 1.0);
    d.azimuth_head_deg = std::acos(x) * 180.0 / M_PI;
    d.confidence = std::clamp(front.peak, 0.0, 1.0) * front.sharpness;
    d.evidence = "audio";
    ctx.emit(kDirection, ctx.timestamp(), d);
    ctx.emit(kTdoa, ctx.timestamp(), std::move(tdoa));
  }

 private:
  GccOptions options_;
  double distance_ = 0.135, c_ = 343.0, max_lag_ = 0;
  int rate_ = 0;
  std::unique_ptr<Gcc> gcc_;
};

PERCEPT_REGISTER_NODE(GccPhat);

}  // namespace percept::audio
