// Multichannel audio: `frames` samples per channel, stored channel after channel (planar), stamped
// at its first sample from the sample count (conventions.md: never wall time).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "percept/message_type.hpp"

namespace percept {

struct AudioFrame {
  int sample_rate = 16000;
  int channels = 0;
  std::int64_t first_sample = 0;           // index of the first sample since the stream began
  std::vector<std::string> channel_names;  // channel order, e.g. {"left", "right"}
  std::vector<float> samples;              // channels × frames, planar

  std::size_t frames() const { return channels > 0 ? samples.size() / static_cast<std::size_t>(channels) : 0; }
  std::span<const float> channel(int c) const { return {samples.data() + static_cast<std::size_t>(c) * frames(), frames()}; }
  std::span<float> channel(int c) { return {samples.data() + static_cast<std::size_t>(c) * frames(), frames()}; }

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("sample_rate", sample_rate);
    w.field("channels", channels);
    w.field("frames", static_cast<std::int64_t>(frames()));
    w.field("first_sample", first_sample);
    std::vector<double> rms(static_cast<std::size_t>(channels));
    for (int c = 0; c < channels; ++c) {
      double sum = 0;
      for (float s : channel(c)) sum += static_cast<double>(s) * s;
      rms[static_cast<std::size_t>(c)] = frames() ? std::sqrt(sum / static_cast<double>(frames())) : 0.0;
    }
    w.field("rms", std::span<const double>(rms));
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::AudioFrame, "AudioFrame", "multichannel audio samples, planar float");
