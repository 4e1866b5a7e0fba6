#include "scene/voices.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "scene/audio_file.hpp"
#include "scene/espeak.hpp"
#include "scene/resample.hpp"

namespace percept::scene {

double rms(std::span<const float> x) {
  if (x.empty()) return 0.0;
  double sum = 0;
  for (float v : x) sum += static_cast<double>(v) * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

std::pair<std::size_t, std::size_t> voiced_span(std::span<const float> x, int sample_rate) {
  const auto frame = static_cast<std::size_t>(std::max(1, sample_rate / 100));
  const std::size_t frames = (x.size() + frame - 1) / frame;
  std::vector<double> level(frames);
  double loudest = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    const std::size_t a = f * frame, b = std::min(x.size(), a + frame);
    level[f] = rms(x.subspan(a, b - a));
    loudest = std::max(loudest, level[f]);
  }
  if (loudest <= 0) return {0, 0};
  const double threshold = loudest * std::pow(10.0, -kSilenceBelowPeakDb / 20.0);
  std::size_t first = 0, last = frames;
  while (first < frames && level[first] < threshold) ++first;
  while (last > first && level[last - 1] < threshold) --last;
  return {first * frame, std::min(x.size(), last * frame)};
}

std::vector<float> load_utterance(const Utterance& u, int sample_rate) {
  MonoAudio audio;
  std::string what;
  if (!u.voice.file.empty()) {
    audio = read_mono(u.voice.file);
    what = fmt::format("'{}'", u.voice.file.string());
  } else {
    audio = synthesize(EspeakRequest{u.voice.text, u.voice.espeak_voice, u.voice.espeak_speed, u.voice.espeak_pitch});
    what = fmt::format("the text \"{}\"", u.voice.text);
  }
  std::vector<float> x = resample(audio.samples, audio.sample_rate, sample_rate);
  const auto [first, last] = voiced_span(x, sample_rate);
  if (first >= last) throw std::runtime_error(fmt::format("{} is silent", what));
  std::vector<float> out(x.begin() + static_cast<std::ptrdiff_t>(first), x.begin() + static_cast<std::ptrdiff_t>(last));
  if (u.duration) out.resize(std::min(out.size(), static_cast<std::size_t>(std::llround(*u.duration * sample_rate))));
  return out;
}

}  // namespace percept::scene
