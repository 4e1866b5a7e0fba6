// Reads an audio file through libsndfile (WAV, FLAC, any channel count and sample format) and emits
// frames of `window` samples every `hop` samples, stamped at their first sample from the sample
// count (conventions.md). Only whole windows are emitted; the file's tail shorter than a window is
// reported in the summary as dropped samples, never padded silently.
#include <fmt/format.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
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
        .param(ParamSpec::existing_file("path", "the audio file (WAV, FLAC, ...)"))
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
    std::error_code ec;
    if (std::filesystem::is_regular_file(path_, ec) && std::filesystem::file_size(path_, ec) == 0 && !ec)
      ctx.fail(fmt::format("'{}' is empty (0 bytes): parameter 'path' must name an audio file (WAV, FLAC, ...)", path_));
    SF_INFO info{};
    file_ = sf_open(path_.c_str(), SFM_READ, &info);
    if (file_ == nullptr) ctx.fail(fmt::format("cannot read '{}' as audio: {}", path_, sf_strerror(nullptr)));
    rate_ = info.samplerate;
    file_channels_ = info.channels;
    total_ = info.frames;
    warn_if_cut_short(ctx);
    const int expect_channels = ctx.param<int>("expect_channels"), expect_rate = ctx.param<int>("expect_rate");
    if (expect_channels != 0 && expect_channels != file_channels_)
      ctx.fail(fmt::format("'{}' has {} channels, but parameter 'expect_channels' is {} (0 accepts any)", path_, file_channels_,
                           expect_channels));
    if (expect_rate != 0 && expect_rate != rate_)
      ctx.fail(fmt::format("'{}' is sampled at {} Hz, but parameter 'expect_rate' is {} Hz (0 accepts any)", path_, rate_, expect_rate));
    for (auto c : ctx.param<std::vector<std::int64_t>>("channels")) {
      if (c < 0 || c >= file_channels_)
        ctx.fail(fmt::format("parameter 'channels' asks for channel {}, but '{}' has channels 0-{}", c, path_, file_channels_ - 1));
      // A channel twice is one microphone correlated with itself: every direction reads broadside.
      if (std::find(selection_.begin(), selection_.end(), c) != selection_.end())
        ctx.fail(fmt::format("parameter 'channels' names channel {} twice: expected each file channel at most once", c));
      selection_.push_back(static_cast<int>(c));
    }
    if (selection_.empty())
      for (int c = 0; c < file_channels_; ++c) selection_.push_back(c);
    planar_.assign(selection_.size(), {});
    // 16-bit PCM in WAV: read the integers and convert them here, once per sample, as libsndfile's
    // own float read would (s·(1/32768), exact), but straight into the planar buffers; and no
    // finiteness check is needed.
    const int type = info.format & SF_FORMAT_TYPEMASK;
    pcm16_ = (info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_PCM_16 &&
             (type == SF_FORMAT_WAV || type == SF_FORMAT_WAVEX || type == SF_FORMAT_RF64);
    if (total_ < window_) ctx.fail(fmt::format("'{}' has {} samples per channel, fewer than one window of {}", path_, total_, window_));
  }

  void process(Context& ctx) override {
    // Keep `window` samples of every selected channel, planar; read `hop` new ones per frame after the
    // first. Each sample is converted and de-interleaved once, when read; a frame is then one copy
    // per channel.
    while (buffered() < static_cast<std::size_t>(window_)) {
      if (start_ > 0) {  // move the unread tail to the front before the buffers grow
        for (auto& p : planar_) p.erase(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(start_));
        start_ = 0;
      }
      // Whole hops, and at least kChunk frames per read: one system call per 16384 frames, not per hop.
      const sf_count_t want = hop_ * std::max<sf_count_t>(1, kChunk / hop_);
      const sf_count_t got = read_chunk(want);
      if (got <= 0) {
        if (!bad_sample_.empty()) ctx.fail(bad_sample_);  // every whole window before it has been emitted
        return ctx.stop();
      }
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
    f.samples.reserve(static_cast<std::size_t>(window_) * selection_.size());
    for (const auto& p : planar_) {
      const auto first = p.begin() + static_cast<std::ptrdiff_t>(start_);
      f.samples.insert(f.samples.end(), first, first + window_);
    }
    const Timestamp t = sample_time(next_first_, rate_);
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
  std::size_t buffered() const { return planar_.front().size() - start_; }

  // libsndfile reads a file cut inside its data (an interrupted copy or recording) up to where it
  // ends and says so only in its log ("data : 12000 (should be 8000)"): pass that on.
  void warn_if_cut_short(Context& ctx) {
    std::string log(4096, '\0');
    sf_command(file_, SFC_GET_LOG_INFO, log.data(), static_cast<int>(log.size()));
    static const std::regex kCut(R"(data\s*:\s*(\d+)\s*\(should be (\d+)\))");
    std::smatch m;
    const std::string text = log.substr(0, log.find('\0'));
    if (std::regex_search(text, m, kCut) && std::stoll(m[1]) > std::stoll(m[2]))
      ctx.warn(
          fmt::format("'{}' is cut short: its header declares {} bytes of samples, the file holds {}; reading the {} samples per "
                      "channel that are there",
                      path_, m[1].str(), m[2].str(), total_));
  }

  // Up to `want` frames appended to every planar buffer; the count read (0 at the end, < 0 on error).
  // A non-finite sample ends the reading before its frame (bad_sample_ says where).
  sf_count_t read_chunk(sf_count_t want) {
    if (!bad_sample_.empty()) return 0;
    const auto fc = static_cast<std::size_t>(file_channels_);
    const std::size_t old = planar_.front().size();
    sf_count_t got = 0;
    if (pcm16_) {
      pcm_.resize(static_cast<std::size_t>(want) * fc);
      got = sf_readf_short(file_, pcm_.data(), want);
    } else {
      interleaved_.resize(static_cast<std::size_t>(want) * fc);
      got = sf_readf_float(file_, interleaved_.data(), want);
      if (got > 0) got = finite_frames(interleaved_.data(), got);
    }
    if (got <= 0) return got;
    const auto n = static_cast<std::size_t>(got);
    for (std::size_t out = 0; out < planar_.size(); ++out) {
      auto& p = planar_[out];
      p.resize(old + n);
      float* dst = p.data() + old;
      const auto channel = static_cast<std::size_t>(selection_[out]);
      if (pcm16_) {
        constexpr float kScale = 1.0f / 32768.0f;  // libsndfile's normalization of 16-bit samples
        const short* src = pcm_.data() + channel;
        if (fc == 2) {  // the common case, with a constant stride the compiler vectorizes
          for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<float>(src[2 * i]) * kScale;
        } else {
          for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<float>(src[i * fc]) * kScale;
        }
      } else {
        const float* src = interleaved_.data() + channel;
        for (std::size_t i = 0; i < n; ++i) dst[i] = src[i * fc];
      }
    }
    return got;
  }

  // The frames before the first NaN or infinite sample (all `frames` when there is none, the common
  // case, found at once: x − x is 0 exactly for finite x, see frame_checks.hpp); a bad one is named in bad_sample_.
  sf_count_t finite_frames(const float* x, sf_count_t frames) {
    const std::size_t n = static_cast<std::size_t>(frames) * static_cast<std::size_t>(file_channels_);
    constexpr std::size_t kLanes = 8;
    float lane[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
      for (std::size_t j = 0; j < kLanes; ++j) lane[j] += x[i + j] - x[i + j];
    float sum = 0.0f;
    for (; i < n; ++i) sum += x[i] - x[i];
    for (float v : lane) sum += v;
    if (sum == 0.0f) return frames;
    i = 0;
    while (i < n && std::isfinite(x[i])) ++i;
    const auto frame = static_cast<sf_count_t>(i / static_cast<std::size_t>(file_channels_));
    bad_sample_ = fmt::format("'{}' holds a non-finite sample (channel {}, sample {})", path_, i % static_cast<std::size_t>(file_channels_),
                              read_ + frame);
    return frame;
  }

  std::string path_;
  SNDFILE* file_ = nullptr;
  int window_ = 1024, hop_ = 512, rate_ = 0, file_channels_ = 0;
  std::int64_t total_ = 0, read_ = 0, next_first_ = 0;
  std::vector<int> selection_;
  bool pcm16_ = false;                      // read as 16-bit integers (read_chunk)
  std::string bad_sample_;                  // the first non-finite sample, once read
  std::vector<short> pcm_;                  // one chunk as the file stores it, interleaved
  std::vector<float> interleaved_;          // the same for other formats, as floats
  std::vector<std::vector<float>> planar_;  // per selected channel; frames before start_ are used up
  std::size_t start_ = 0;
  std::size_t skip_ = 0;  // frames still to pass over before the next window (hop > window)
  static constexpr sf_count_t kChunk = 16384;
};

PERCEPT_REGISTER_NODE(WavSource);

}  // namespace percept::audio
