// The ALSA implementation of PcmCapture: interleaved read/write access, exact rate and channel
// count (a device that cannot give them is refused rather than silently resampled by this code),
// reads of at most one period (a read larger than the device buffer fails outright).
#include <alsa/asoundlib.h>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "pcm_capture.hpp"

namespace percept::audio {

namespace {

snd_pcm_format_t alsa_format(SampleFormat f) {
  switch (f) {
    case SampleFormat::kS16:
      return SND_PCM_FORMAT_S16_LE;
    case SampleFormat::kS32:
      return SND_PCM_FORMAT_S32_LE;
    case SampleFormat::kFloat:
      return SND_PCM_FORMAT_FLOAT_LE;
  }
  return SND_PCM_FORMAT_S16_LE;
}

std::size_t bytes_per_sample(SampleFormat f) { return f == SampleFormat::kS16 ? 2 : 4; }

class AlsaCapture final : public PcmCapture {
 public:
  explicit AlsaCapture(PcmConfig c) : config_(std::move(c)) {}

  // Separate from the constructor so that the destructor closes whatever was opened when it throws.
  void open() {
    const PcmConfig& c = config_;
    const std::string where = fmt::format("capture device '{}'", c.device);
    int r = 0;
    if (!c.config_file.empty()) {
      // A private configuration (e.g. a `type file` PCM in tests) instead of the system's.
      snd_input_t* in = nullptr;
      if ((r = snd_config_top(&config_tree_)) < 0 || (r = snd_input_stdio_open(&in, c.config_file.c_str(), "r")) < 0)
        throw std::runtime_error(fmt::format("cannot read the ALSA configuration '{}': {}", c.config_file, snd_strerror(r)));
      r = snd_config_load(config_tree_, in);
      snd_input_close(in);
      if (r < 0) throw std::runtime_error(fmt::format("the ALSA configuration '{}' does not parse: {}", c.config_file, snd_strerror(r)));
      r = snd_pcm_open_lconf(&pcm_, c.device.c_str(), SND_PCM_STREAM_CAPTURE, 0, config_tree_);
    } else {
      r = snd_pcm_open(&pcm_, c.device.c_str(), SND_PCM_STREAM_CAPTURE, 0);
    }
    if (r < 0) {
      pcm_ = nullptr;
      throw std::runtime_error(fmt::format("cannot open {}: {} (list devices with `arecord -L`)", where, snd_strerror(r)));
    }
    snd_pcm_hw_params_t* hw = nullptr;
    snd_pcm_hw_params_alloca(&hw);
    auto check = [&](int result, const std::string& what) {
      if (result < 0) throw std::runtime_error(fmt::format("{}: {}: {}", where, what, snd_strerror(result)));
    };
    check(snd_pcm_hw_params_any(pcm_, hw), "no hardware configuration");
    check(snd_pcm_hw_params_set_access(pcm_, hw, SND_PCM_ACCESS_RW_INTERLEAVED), "interleaved access is not supported");
    check(snd_pcm_hw_params_set_format(pcm_, hw, alsa_format(c.format)), "the sample format is not supported");
    if (snd_pcm_hw_params_set_channels(pcm_, hw, static_cast<unsigned>(c.channels)) < 0) {
      unsigned lo = 0, hi = 0;
      snd_pcm_hw_params_get_channels_min(hw, &lo);
      snd_pcm_hw_params_get_channels_max(hw, &hi);
      throw std::runtime_error(fmt::format("{} cannot capture {} channels (it offers {}–{})", where, c.channels, lo, hi));
    }
    if (snd_pcm_hw_params_set_rate(pcm_, hw, static_cast<unsigned>(c.rate), 0) < 0) {
      unsigned lo = 0, hi = 0;
      int dir = 0;
      snd_pcm_hw_params_get_rate_min(hw, &lo, &dir);
      snd_pcm_hw_params_get_rate_max(hw, &hi, &dir);
      throw std::runtime_error(
          fmt::format("{} cannot capture at {} Hz (it offers {}–{} Hz; a `plug` device resamples)", where, c.rate, lo, hi));
    }
    snd_pcm_uframes_t period = static_cast<snd_pcm_uframes_t>(c.period_frames);
    int dir = 0;
    check(snd_pcm_hw_params_set_period_size_near(pcm_, hw, &period, &dir), "cannot set the period size");
    snd_pcm_uframes_t buffer = period * static_cast<snd_pcm_uframes_t>(c.periods);
    check(snd_pcm_hw_params_set_buffer_size_near(pcm_, hw, &buffer), "cannot set the buffer size");
    check(snd_pcm_hw_params(pcm_, hw), "the parameters were refused");
    period_ = static_cast<long>(period);
    buffer_ = static_cast<long>(buffer);
    check(snd_pcm_prepare(pcm_), "cannot prepare");
  }

  ~AlsaCapture() override {
    if (pcm_ != nullptr) snd_pcm_close(pcm_);
    if (config_tree_ != nullptr) snd_config_delete(config_tree_);
  }

  long read(float* out, long frames) override {
    frames = std::min(frames, period_);
    const std::size_t samples = static_cast<std::size_t>(frames) * static_cast<std::size_t>(config_.channels);
    // Cleared first: a `type file` PCM past the end of its file returns full reads but writes nothing.
    raw_.assign(samples * bytes_per_sample(config_.format), 0);
    const snd_pcm_sframes_t got = snd_pcm_readi(pcm_, raw_.data(), static_cast<snd_pcm_uframes_t>(frames));
    if (got < 0) return static_cast<long>(got);
    const std::size_t n = static_cast<std::size_t>(got) * static_cast<std::size_t>(config_.channels);
    switch (config_.format) {
      case SampleFormat::kS16:
        for (std::size_t i = 0; i < n; ++i) {
          std::int16_t v;
          std::memcpy(&v, raw_.data() + 2 * i, 2);
          out[i] = static_cast<float>(v) / 32768.0f;
        }
        break;
      case SampleFormat::kS32:
        for (std::size_t i = 0; i < n; ++i) {
          std::int32_t v;
          std::memcpy(&v, raw_.data() + 4 * i, 4);
          out[i] = static_cast<float>(static_cast<double>(v) / 2147483648.0);
        }
        break;
      case SampleFormat::kFloat:
        std::memcpy(out, raw_.data(), 4 * n);
        break;
    }
    return static_cast<long>(got);
  }

  int recover(int error, std::int64_t& lost_frames) override {
    lost_frames = 0;
    if (error == -EPIPE) {
      // At an overrun the buffer was full: those frames are discarded by the prepare, and the frames
      // arriving between the overrun (the trigger timestamp) and now are never captured.
      snd_pcm_status_t* status = nullptr;
      snd_pcm_status_alloca(&status);
      if (snd_pcm_status(pcm_, status) == 0) {
        lost_frames = static_cast<std::int64_t>(snd_pcm_status_get_avail(status));
        snd_htimestamp_t trigger{}, now{};
        snd_pcm_status_get_trigger_htstamp(status, &trigger);
        snd_pcm_status_get_htstamp(status, &now);
        const double gap = static_cast<double>(now.tv_sec - trigger.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - trigger.tv_nsec);
        if (trigger.tv_sec != 0 && gap > 0 && gap < 3600) lost_frames += std::llround(gap * config_.rate);
      }
    }
    return snd_pcm_recover(pcm_, error, 1);
  }

  std::string describe() const override {
    return fmt::format("'{}': {} Hz, {} channels, {} frames per period, buffer {} frames", config_.device, config_.rate, config_.channels,
                       period_, buffer_);
  }

 private:
  PcmConfig config_;
  snd_pcm_t* pcm_ = nullptr;
  snd_config_t* config_tree_ = nullptr;
  long period_ = 0, buffer_ = 0;
  std::vector<unsigned char> raw_;
};

}  // namespace

std::unique_ptr<PcmCapture> open_alsa_capture(const PcmConfig& config) {
  auto capture = std::make_unique<AlsaCapture>(config);
  capture->open();
  return capture;
}

}  // namespace percept::audio
