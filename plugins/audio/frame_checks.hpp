// Checks every estimator makes on the audio frames it receives, so that bad input stops the run with
// a message naming what is wrong instead of turning into NaN azimuths or a silently wrong geometry.
//
// A stream's format is that of its first frame: a later frame with another sample rate, window
// length or channel count is an error ("mismatched sample rates" = frames whose rate differs from
// the first one), because the FFT plans, the lag-to-angle mapping and the block boundaries were
// all derived from the first.
#pragma once

#include <fmt/format.h>

#include <cmath>

#include "percept/node.hpp"

namespace percept::audio {

// Fails on the first NaN or infinite sample, naming its channel and its index in the stream.
inline void check_finite(Context& ctx, const AudioFrame& f) {
  // x − x is 0 for every finite x and NaN otherwise, so the sum is 0 exactly when all are finite,
  // whatever their size; eight lanes keep the loop vectorizable (it runs on every window twice).
  constexpr std::size_t kLanes = 8;
  float lane[kLanes] = {};
  const float* x = f.samples.data();
  const std::size_t n = f.samples.size();
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) lane[j] += x[i + j] - x[i + j];
  float sum = 0.0f;
  for (; i < n; ++i) sum += x[i] - x[i];
  for (float v : lane) sum += v;
  if (sum == 0.0f) return;
  for (int c = 0; c < f.channels; ++c) {
    const auto ch = f.channel(c);
    for (std::size_t k = 0; k < ch.size(); ++k)
      if (!std::isfinite(ch[k]))
        ctx.fail(fmt::format("non-finite sample ({}) in channel {} at sample {} of the stream (t = {} s)", ch[k], c,
                             f.first_sample + static_cast<std::int64_t>(k), format_seconds(ctx.timestamp())));
  }
}

class FrameFormat {
 public:
  // Records the first frame's format; afterwards fails when a frame differs from it.
  void check(Context& ctx, const AudioFrame& f) {
    if (rate_ == 0) {
      rate_ = f.sample_rate;
      frames_ = f.frames();
      channels_ = f.channels;
      if (rate_ <= 0) ctx.fail(fmt::format("the first frame has a sample rate of {} Hz", rate_));
      return;
    }
    if (f.sample_rate != rate_)
      ctx.fail(
          fmt::format("a frame at t = {} s is sampled at {} Hz, the stream's first frame at {} Hz: every frame of a stream must have "
                      "the same rate (resample the source, or run one pipeline per rate)",
                      format_seconds(ctx.timestamp()), f.sample_rate, rate_));
    if (f.frames() != frames_ || f.channels != channels_)
      ctx.fail(fmt::format("a frame at t = {} s has {} channels × {} samples, the stream's first frame {} × {}",
                           format_seconds(ctx.timestamp()), f.channels, f.frames(), channels_, frames_));
  }
  int rate() const { return rate_; }

 private:
  int rate_ = 0, channels_ = 0;
  std::size_t frames_ = 0;
};

}  // namespace percept::audio
