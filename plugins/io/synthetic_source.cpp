// A synthetic audio source for tests and demos: a sine, white noise, an impulse train or silence on
// every channel, each channel delayed by its own (fractional, for sines and impulses) delay, in
// frames of `frame` samples stamped at their first sample. Every frame is whole (as wav_source's
// windows): a tail shorter than a frame is not emitted, since estimators expect one frame size.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::io {

class SyntheticSource final : public Node {
 public:
  static constexpr Output<AudioFrame> kFrames{"frames", "consecutive frames of `frame` samples"};
  static NodeContract contract() {
    return NodeContract("synthetic_source", "emits a synthetic multichannel test signal (sine, noise, impulses, silence)")
        .output(kFrames)
        .param(ParamSpec::choice("signal", {"sine", "noise", "impulses", "silence"}, "what to emit").defaults_to("sine"))
        .param(ParamSpec::integer("sample_rate", "samples per second").defaults_to(16000).range(1000, 384000).in_unit("Hz"))
        .param(ParamSpec::integer("channels", "number of channels").defaults_to(2).range(1, 64))
        .param(ParamSpec::integer("frame", "samples per frame").defaults_to(1024).range(1, 1 << 20))
        .param(ParamSpec::real("duration", "length of the signal").defaults_to(1.0).greater_than(0).in_unit("s"))
        .param(ParamSpec::real("frequency", "sine frequency, or impulses per second").defaults_to(440.0).greater_than(0).in_unit("Hz"))
        .param(ParamSpec::real("amplitude", "peak amplitude (noise: standard deviation)").defaults_to(0.5).range(0, 1))
        .param(ParamSpec::real_list("channel_delays", "delay of each channel (noise: rounded to whole samples); missing ones are 0")
                   .defaults_to(std::vector<double>{})
                   .range(0, 1)
                   .in_unit("s"))
        .param(ParamSpec::integer("seed", "random seed (noise)").defaults_to(1).at_least(0));
  }

  void open(Context& ctx) override {
    signal_ = ctx.param<std::string>("signal");
    rate_ = ctx.param<int>("sample_rate");
    channels_ = ctx.param<int>("channels");
    frame_ = ctx.param<int>("frame");
    total_ = static_cast<std::int64_t>(std::llround(ctx.param<double>("duration") * rate_));
    if (total_ < frame_)
      ctx.fail(fmt::format("duration {} s holds {} samples at {} Hz, fewer than one frame of {}: expected a duration of at least {} s",
                           ctx.param<double>("duration"), total_, rate_, frame_, static_cast<double>(frame_) / rate_));
    frequency_ = ctx.param<double>("frequency");
    amplitude_ = ctx.param<double>("amplitude");
    delays_ = ctx.param<std::vector<double>>("channel_delays");
    if (static_cast<int>(delays_.size()) > channels_) ctx.fail("channel_delays has more entries than there are channels");
    delays_.resize(static_cast<std::size_t>(channels_), 0.0);
    rng_.seed(static_cast<std::uint64_t>(ctx.param<std::int64_t>("seed")));
    // Noise is delayed by whole samples: only the last `largest delay` samples need be kept.
    for (double d : delays_) keep_ = std::max<std::size_t>(keep_, static_cast<std::size_t>(std::llround(d * rate_)) + 1);
  }

  void process(Context& ctx) override {
    if (next_ + frame_ > total_) {
      ctx.stop();
      return;
    }
    const auto n = static_cast<std::size_t>(frame_);
    AudioFrame f;
    f.sample_rate = rate_;
    f.channels = channels_;
    f.first_sample = next_;
    for (int c = 0; c < channels_; ++c) f.channel_names.push_back(channels_ == 2 ? (c == 0 ? "left" : "right") : "ch" + std::to_string(c));
    f.samples.resize(n * static_cast<std::size_t>(channels_));
    for (std::size_t i = 0; i < n; ++i) {
      const double noise = signal_ == "noise" ? gauss_(rng_) : 0.0;
      history_.push_back(noise);
      if (history_.size() > keep_) {
        history_.pop_front();
        ++history_first_;
      }
      for (int c = 0; c < channels_; ++c)
        f.channel(c)[i] = static_cast<float>(sample(next_ + static_cast<std::int64_t>(i), delays_[static_cast<std::size_t>(c)]));
    }
    const Timestamp t = sample_time(next_, rate_);
    next_ += static_cast<std::int64_t>(n);
    ctx.emit(kFrames, t, std::move(f));
    ctx.set_progress(static_cast<double>(next_) / static_cast<double>(total_));
  }

 private:
  double sample(std::int64_t index, double delay) const {
    const double t = static_cast<double>(index) / rate_ - delay;
    if (signal_ == "sine") return amplitude_ * std::sin(2.0 * M_PI * frequency_ * t);
    if (signal_ == "impulses") {
      // A band-limited click (sinc) at every 1/frequency, so fractional delays stay exact.
      const double period = 1.0 / frequency_;
      const double phase = t - std::round(t / period) * period;
      const double x = phase * rate_;
      return std::fabs(x) < 1e-12 ? amplitude_ : amplitude_ * std::sin(M_PI * x) / (M_PI * x) * (std::fabs(x) < 32 ? 1.0 : 0.0);
    }
    if (signal_ == "noise") {
      const std::int64_t back = std::llround(delay * rate_);
      const std::int64_t i = index - back;
      if (i < 0) return 0.0;
      return amplitude_ * history_[static_cast<std::size_t>(i - history_first_)];
    }
    return 0.0;
  }

  std::string signal_;
  int rate_ = 16000, channels_ = 2, frame_ = 1024;
  std::int64_t total_ = 0, next_ = 0;
  double frequency_ = 440, amplitude_ = 0.5;
  std::vector<double> delays_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::deque<double> history_;  // the noise of samples history_first_, ...: the last keep_ of them
  std::int64_t history_first_ = 0;
  std::size_t keep_ = 1;
};

PERCEPT_REGISTER_NODE(SyntheticSource);

}  // namespace percept::io
