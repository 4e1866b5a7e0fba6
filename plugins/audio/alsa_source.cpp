#include "alsa_source.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "percept/plugin.hpp"

namespace percept::audio {

namespace {

SampleFormat format_from_name(const std::string& name) {
  if (name == "s32") return SampleFormat::kS32;
  if (name == "float") return SampleFormat::kFloat;
  return SampleFormat::kS16;
}

// The errors after which the device is gone rather than hiccuping.
bool device_lost(long error) { return error == -ENODEV || error == -ENXIO || error == -EBADFD || error == -ESHUTDOWN || error == -EIO; }

// A blocking read returns at least one frame; this many empty reads in a row mean a stuck device.
constexpr int kMaxEmptyReads = 1000;

}  // namespace

NodeContract AlsaSource::contract() {
  return NodeContract("alsa_source", "live capture from an ALSA device as overlapping windows")
      .output(kFrames)
      .output(kEvents)
      .param(ParamSpec::text("device", "ALSA PCM name (`arecord -L` lists them)").defaults_to("default"))
      .param(ParamSpec::existing_file("alsa_config", "an ALSA configuration file defining the device; empty: the system's").defaults_to(""))
      .param(ParamSpec::integer("rate", "sample rate, exactly").defaults_to(16000).range(1000, 384000).in_unit("Hz"))
      .param(ParamSpec::integer("channels", "channels to capture, exactly").defaults_to(2).range(1, 64))
      .param(ParamSpec::choice("format", {"s16", "s32", "float"}, "sample format on the device (little-endian)").defaults_to("s16"))
      .param(ParamSpec::integer("period", "frames per device period (one read)").defaults_to(256).range(16, 1 << 16).in_unit("samples"))
      .param(ParamSpec::integer("periods", "periods in the device buffer").defaults_to(4).range(2, 64))
      .param(ParamSpec::integer("window", "samples per frame").defaults_to(1024).range(1, 1 << 22))
      .param(ParamSpec::integer("hop", "samples between frame starts; 0: the window").defaults_to(512).range(0, 1 << 22))
      .param(ParamSpec::real("duration", "stop after this much audio; 0: run until stopped").defaults_to(0.0).at_least(0).in_unit("s"));
}

AlsaSource::AlsaSource() : opener_(open_alsa_capture) {}
AlsaSource::AlsaSource(PcmOpener opener) : opener_(std::move(opener)) {}

void AlsaSource::open(Context& ctx) {
  config_.device = ctx.param<std::string>("device");
  config_.config_file = ctx.param<std::string>("alsa_config");
  config_.rate = ctx.param<int>("rate");
  config_.channels = ctx.param<int>("channels");
  config_.format = format_from_name(ctx.param<std::string>("format"));
  config_.period_frames = ctx.param<int>("period");
  config_.periods = ctx.param<int>("periods");
  window_ = ctx.param<int>("window");
  hop_ = ctx.param<int>("hop");
  if (hop_ == 0) hop_ = window_;
  const double duration = ctx.param<double>("duration");
  limit_ = duration > 0 ? static_cast<std::int64_t>(std::llround(duration * config_.rate)) : 0;
  if (limit_ > 0 && limit_ < window_)
    ctx.fail(fmt::format("duration {} s is {} samples, fewer than one window of {}", duration, limit_, window_));
  try {
    pcm_ = opener_(config_);
  } catch (const std::exception& e) {
    ctx.fail(e.what());
  }
  period_.resize(static_cast<std::size_t>(config_.period_frames) * static_cast<std::size_t>(config_.channels));
}

Timestamp AlsaSource::stamp(std::int64_t sample) const { return sample_time(sample, config_.rate); }

void AlsaSource::read_period(Context& ctx) {
  long want = config_.period_frames;
  if (limit_ > 0) want = static_cast<long>(std::min<std::int64_t>(want, limit_ - captured_));
  for (int empty = 0; empty < kMaxEmptyReads;) {
    const long got = pcm_->read(period_.data(), want);
    if (got > 0) {
      const std::size_t n = static_cast<std::size_t>(got) * static_cast<std::size_t>(config_.channels);
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(period_[i]))
          ctx.fail(fmt::format("capture device '{}' delivered a non-finite sample (channel {}, sample {})", config_.device,
                               i % static_cast<std::size_t>(config_.channels),
                               captured_ + static_cast<std::int64_t>(i / static_cast<std::size_t>(config_.channels))));
      // A hop longer than the window skips samples: they are read and discarded.
      const std::int64_t skipped = std::min<std::int64_t>(skip_, got);
      skip_ -= skipped;
      buffer_.insert(buffer_.end(), period_.begin() + static_cast<std::ptrdiff_t>(skipped) * config_.channels,
                     period_.begin() + static_cast<std::ptrdiff_t>(n));
      captured_ += got;
      return;
    }
    if (got == 0 || got == -EAGAIN || got == -EINTR) {
      ++empty;
      continue;
    }
    const std::string at = fmt::format("at sample {} (t = {} s)", captured_, format_seconds(stamp(captured_)));
    if (device_lost(got))
      ctx.fail(fmt::format("capture device '{}' disappeared {}: {}; the run ends here", config_.device, at,
                           std::strerror(static_cast<int>(-got))));
    if (got != -EPIPE && got != -ESTRPIPE)
      ctx.fail(fmt::format("reading from capture device '{}' failed {}: {}", config_.device, at, std::strerror(static_cast<int>(-got))));
    std::int64_t lost = 0;
    const int r = pcm_->recover(static_cast<int>(got), lost);
    if (r < 0)
      ctx.fail(fmt::format("capture device '{}' could not recover from {} {}: {}", config_.device,
                           got == -EPIPE ? "an overrun" : "a suspend", at, std::strerror(-r)));
    ++overruns_;
    lost = std::max<std::int64_t>(lost, 0);
    lost_ += lost;
    const std::int64_t dropped = static_cast<std::int64_t>(buffer_.size() / static_cast<std::size_t>(config_.channels));
    ctx.warn(fmt::format("{} {} {}: recovered; about {} samples lost, {} buffered samples dropped so that no frame spans the gap",
                         got == -EPIPE ? "overrun" : "suspend", overruns_, at, lost, dropped));
    captured_ += lost;
    buffer_.clear();
    skip_ = 0;
    next_first_ = captured_;
    Timestamp t = std::max(stamp(captured_), last_event_ + 1);
    ctx.emit(kEvents, t,
             Event{got == -EPIPE ? "overrun" : "suspend", fmt::format("{} {}: about {} samples lost, {} dropped",
                                                                      got == -EPIPE ? "overrun" : "suspend", overruns_, lost, dropped)});
    last_event_ = t;
    return;
  }
  ctx.fail(fmt::format("capture device '{}' returned no samples in {} reads in a row", config_.device, kMaxEmptyReads));
}

void AlsaSource::process(Context& ctx) {
  if (limit_ > 0 && next_first_ + window_ > limit_) return ctx.stop();
  const std::size_t need = static_cast<std::size_t>(window_) * static_cast<std::size_t>(config_.channels);
  while (buffer_.size() < need) {
    if (limit_ > 0 && captured_ >= limit_) return ctx.stop();  // an overrun near the end left too little
    read_period(ctx);
    if (limit_ > 0 && next_first_ + window_ > limit_) return ctx.stop();
  }
  AudioFrame f;
  f.sample_rate = config_.rate;
  f.channels = config_.channels;
  f.first_sample = next_first_;
  for (int c = 0; c < config_.channels; ++c)
    f.channel_names.push_back(config_.channels == 2 ? (c == 0 ? "left" : "right") : "ch" + std::to_string(c));
  f.samples.resize(need);
  const auto channels = static_cast<std::size_t>(config_.channels);
  for (std::size_t c = 0; c < channels; ++c)
    for (std::size_t i = 0; i < static_cast<std::size_t>(window_); ++i)
      f.samples[c * static_cast<std::size_t>(window_) + i] = buffer_[i * channels + c];
  ctx.emit(kFrames, stamp(next_first_), std::move(f));
  const auto buffered = static_cast<std::int64_t>(buffer_.size() / channels);
  if (hop_ <= buffered) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(hop_) * channels));
  } else {
    buffer_.clear();
    skip_ = hop_ - buffered;
  }
  next_first_ += hop_;
  if (limit_ > 0) ctx.set_progress(static_cast<double>(next_first_) / static_cast<double>(limit_));
}

void AlsaSource::close(Context& ctx) {
  if (overruns_ > 0) ctx.warn(fmt::format("{} overruns on '{}', about {} samples lost in all", overruns_, config_.device, lost_));
  pcm_.reset();
}

PERCEPT_REGISTER_NODE(AlsaSource);

}  // namespace percept::audio
