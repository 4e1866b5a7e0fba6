// Reads an audio file through libsndfile (WAV, FLAC, any channel count and sample format) and emits
// frames of `window` samples every `hop` samples, stamped at their first sample from the sample
// count (conventions.md). Only whole windows are emitted; the file's tail shorter than a window is
// reported in the summary as dropped samples, never padded silently.
#include <fmt/format.h>
#include <sndfile.h>

#include <cmath>
#include <vector>

#include "percept/node.hpp"
#include "percept/plugin.hpp"

namespace percept::audio {

class WavSource final : public Node {
 public:
  static constexpr Output<AudioFrame> kFrames{"frames", "windows of `window` samples every `hop` samples"};
  static NodeContract contract() {
    return NodeContract("wav_source", "reads an audio file (libsndfile) as overlapping windows")
        .output(kFrames)
        .param(ParamSpec::path("path", "the audio file (WAV, FLAC, ...)"))
        .param(ParamSpec::integer("window", "samples per frame").defaults_to(1024).range(1, 1 << 22))
        .param(ParamSpec::integer("hop", "samples between frame starts; 0: the window").defaults_to(512).range(0, 1 << 22))
        .param(ParamSpec::integer_list("channels", "file channels to emit, in order (e.g. [1, 0] swaps); empty: all")
                   .defaults_to(std::vector<std::int64_t>{})
                   .at_least(0))
        .param(ParamSpec::integer("expect_channels", "refuse files with another channel count; 0: any").defaults_to(0).at_least(0))
        .param(ParamSpec::integer("expect_rate", "refuse files with another sample rate; 0: any").defaults_to(0).at_least(0).in_unit("Hz"));
  }

  void open(Context& ctx) override {
    path_ = ctx.param<std::string>("path");
    window_ = ctx.param<int>("window");
    hop_ = ctx.param<int>("hop");
    if (hop_ == 0) hop_ = window_;
    SF_INFO info{};
    file_ = sf_open(path_.c_str(), SFM_READ, &info);
    if (file_ == nullptr) ctx.fail(fmt::format("cannot read '{}' as audio: {}", path_, sf_strerror(nullptr)));
    rate_ = info.samplerate;
    file_channels_ = info.channels;
    total_ = info.frames;
    const int expect_channels = ctx.param<int>("expect_channels"), expect_rate = ctx.param<int>("expect_rate");
    if (expect_channels != 0 && expect_channels != file_channels_)
      ctx.fail(fmt::format("'{}' has {} channels, the pipeline expects {}", path_, file_channels_, expect_channels));
    if (expect_rate != 0 && expect_rate != rate_)
      ctx.fail(fmt::format("'{}' is sampled at {} Hz, the pipeline expects {} Hz", path_, rate_, expect_rate));
    for (auto c : ctx.param<std::vector<std::int64_t>>("channels")) {
      if (c >= file_channels_) ctx.fail(fmt::format("channel {} was asked for, but '{}' has channels 0-{}", c, path_, file_channels_ - 1));
      selection_.push_back(static_cast<int>(c));
    }
    if (selection_.empty())
      for (int c = 0; c < file_channels_; ++c) selection_.push_back(c);
    if (total_ < window_) ctx.fail(fmt::format("'{}' has {} samples per channel, fewer than one window of {}", path_, total_, window_));
  }

  void process(Context& ctx) override {
    // Keep `window` samples of every file channel; read `hop` new ones per frame after the first.
    const auto fc = static_cast<std::size_t>(file_channels_);
    while (buffered() < static_cast<std::size_t>(window_)) {
      if (start_ > 0) {  // move the unread tail to the front before the buffer grows
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_ * fc));
        start_ = 0;
      }
      // Whole hops, and at least kChunk frames per read: one system call per 4096 frames, not per hop.
      const sf_count_t want = hop_ * std::max<sf_count_t>(1, kChunk / hop_);
      const std::size_t old_size = buffer_.size();
      buffer_.resize(old_size + static_cast<std::size_t>(want) * fc);
      const sf_count_t got = sf_readf_float(file_, buffer_.data() + old_size, want);
      buffer_.resize(old_size + static_cast<std::size_t>(std::max<sf_count_t>(got, 0)) * fc);
      if (got <= 0) return ctx.stop();
      check_chunk(ctx, buffer_.data() + old_size, static_cast<std::size_t>(got) * fc);
      read_ += got;
      const auto skipped = std::min<std::size_t>(skip_, static_cast<std::size_t>(got));  // a hop longer than the window
      start_ += skipped;
      skip_ -= skipped;
    }
    AudioFrame f;
    f.sample_rate = rate_;
    f.channels = static_cast<int>(selection_.size());
    f.first_sample = next_first_;
    for (int c : selection_) f.channel_names.push_back(names(c));
    f.samples.resize(static_cast<std::size_t>(window_) * selection_.size());
    const float* in = buffer_.data() + start_ * fc;
    for (std::size_t out = 0; out < selection_.size(); ++out) {
      float* dst = f.samples.data() + out * static_cast<std::size_t>(window_);
      const auto channel = static_cast<std::size_t>(selection_[out]);
      for (std::size_t i = 0; i < static_cast<std::size_t>(window_); ++i) dst[i] = in[i * fc + channel];
    }
    const Timestamp t = static_cast<Timestamp>((static_cast<__int128>(next_first_) * kNanosPerSecond) / rate_);
    ctx.emit(kFrames, t, std::move(f));
    const std::size_t used = std::min(buffered(), static_cast<std::size_t>(hop_));
    start_ += used;
    skip_ = static_cast<std::size_t>(hop_) - used;
    next_first_ += hop_;
    ctx.set_progress(total_ > 0 ? static_cast<double>(read_) / static_cast<double>(total_) : 1.0);
  }

  void close(Context&) override {
    if (file_ != nullptr) sf_close(file_);
    file_ = nullptr;
  }
  ~WavSource() override {
    if (file_ != nullptr) sf_close(file_);
  }

 private:
  std::string names(int c) const {
    if (file_channels_ == 2) return c == 0 ? "left" : "right";
    return "ch" + std::to_string(c);
  }
  std::size_t buffered() const { return buffer_.size() / static_cast<std::size_t>(file_channels_) - start_; }

  // Fails on a NaN or infinite sample, naming it; x − x is 0 exactly for finite x (see frame_checks.hpp).
  void check_chunk(Context& ctx, const float* x, std::size_t n) const {
    constexpr std::size_t kLanes = 8;
    float lane[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
      for (std::size_t j = 0; j < kLanes; ++j) lane[j] += x[i + j] - x[i + j];
    float sum = 0.0f;
    for (; i < n; ++i) sum += x[i] - x[i];
    for (float v : lane) sum += v;
    if (sum == 0.0f) return;
    for (i = 0; i < n; ++i)
      if (!std::isfinite(x[i]))
        ctx.fail(fmt::format("'{}' holds a non-finite sample (channel {}, sample {})", path_, i % static_cast<std::size_t>(file_channels_),
                             read_ + static_cast<std::int64_t>(i / static_cast<std::size_t>(file_channels_))));
  }

  std::string path_;
  SNDFILE* file_ = nullptr;
  int window_ = 1024, hop_ = 512, rate_ = 0, file_channels_ = 0;
  std::int64_t total_ = 0, read_ = 0, next_first_ = 0;
  std::vector<int> selection_;
  std::vector<float> buffer_;  // interleaved, as the file stores it; frames before start_ are used up
  std::size_t start_ = 0;
  std::size_t skip_ = 0;  // frames still to pass over before the next window (hop > window)
  static constexpr sf_count_t kChunk = 4096;
};

PERCEPT_REGISTER_NODE(WavSource);

}  // namespace percept::audio
