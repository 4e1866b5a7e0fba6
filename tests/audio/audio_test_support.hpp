// Helpers shared by the audio tests: multichannel signals, WAV files and frames for the harness.
// Signals are made from mt19937 (whose output the standard fixes) with a Box-Muller transform written
// here, so a recording written by these helpers is the same on every machine.
#pragma once

#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "percept/dsp/fft.hpp"
#include "percept/harness.hpp"

namespace percept::testing {

inline const std::string kSharedAudio = std::string(PERCEPT_SOURCE_DIR) + "/../shared/data/audio";

struct Audio {
  int rate = 16000;
  std::vector<std::vector<float>> channels;
  std::size_t length() const { return channels.empty() ? 0 : channels[0].size(); }
};

// Gaussian samples of standard deviation `sigma`, reproducible across standard libraries.
inline std::vector<float> gaussian(std::size_t n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  auto uniform = [&] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };  // (0, 1)
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; i += 2) {
    const double r = std::sqrt(-2.0 * std::log(uniform())), phi = 2.0 * M_PI * uniform();
    x[i] = static_cast<float>(sigma * r * std::cos(phi));
    if (i + 1 < n) x[i + 1] = static_cast<float>(sigma * r * std::sin(phi));
  }
  return x;
}

// `x` delayed by `delay` samples (any real value), exactly for a band-limited periodic signal: a
// phase ramp over one FFT of the whole signal. Keep the signal's ends silent, as the delay is circular.
inline std::vector<float> delayed(const std::vector<float>& x, double delay) {
  const std::size_t n = x.size();
  dsp::RealFft fft(n);
  std::vector<std::complex<float>> spectrum(fft.bins());
  fft.forward(x, spectrum);
  for (std::size_t k = 0; k < spectrum.size(); ++k) {
    const double phase = -2.0 * M_PI * static_cast<double>(k) * delay / static_cast<double>(n);
    spectrum[k] *= std::complex<float>(static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)));
  }
  if (n % 2 == 0) spectrum.back() = std::complex<float>(spectrum.back().real(), 0.0f);
  std::vector<float> y(n);
  fft.inverse(spectrum, y);
  return y;
}

// The lag of channel 0 behind channel 1 for a far-field source at head azimuth θ (conventions.md).
inline double lag_for(double theta_deg, int rate = 16000, double distance = 0.135, double c = 343.0) {
  return distance * std::cos(theta_deg * M_PI / 180.0) / c * rate;
}

// Two channels of `source` as the head's microphones hear a far-field source at `theta_deg`.
inline Audio pair_from(const std::vector<float>& source, double theta_deg, int rate = 16000) {
  Audio a;
  a.rate = rate;
  a.channels = {delayed(source, lag_for(theta_deg, rate)), source};
  return a;
}

inline std::vector<float> interleave(const Audio& a) {
  std::vector<float> out;
  out.reserve(a.length() * a.channels.size());
  for (std::size_t n = 0; n < a.length(); ++n)
    for (const auto& ch : a.channels) out.push_back(ch[n]);
  return out;
}

// Writes `a` as a WAV file: 16-bit PCM (rounded by this code, so reading it back gives exactly
// round(x·32768)/32768) or 32-bit float.
inline void write_wav(const std::filesystem::path& path, const Audio& a, bool pcm16 = true) {
  SF_INFO info{};
  info.samplerate = a.rate;
  info.channels = static_cast<int>(a.channels.size());
  info.format = SF_FORMAT_WAV | (pcm16 ? SF_FORMAT_PCM_16 : SF_FORMAT_FLOAT);
  std::filesystem::create_directories(path.parent_path());
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << path << ": " << sf_strerror(nullptr);
  const auto data = interleave(a);
  const auto frames = static_cast<sf_count_t>(a.length());
  if (pcm16) {
    std::vector<short> pcm(data.size());
    for (std::size_t i = 0; i < data.size(); ++i)
      pcm[i] = static_cast<short>(std::clamp<long>(std::lround(static_cast<double>(data[i]) * 32768.0), -32768, 32767));
    EXPECT_EQ(sf_writef_short(f, pcm.data(), frames), frames);
  } else {
    EXPECT_EQ(sf_writef_float(f, data.data(), frames), frames);
  }
  sf_close(f);
}

inline Audio read_wav(const std::string& path) {
  Audio a;
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (f == nullptr) return a;
  std::vector<float> data(static_cast<std::size_t>(info.frames * info.channels));
  sf_readf_float(f, data.data(), info.frames);
  sf_close(f);
  a.rate = info.samplerate;
  a.channels.assign(static_cast<std::size_t>(info.channels), std::vector<float>(static_cast<std::size_t>(info.frames)));
  for (sf_count_t n = 0; n < info.frames; ++n)
    for (int c = 0; c < info.channels; ++c)
      a.channels[static_cast<std::size_t>(c)][static_cast<std::size_t>(n)] = data[static_cast<std::size_t>(n * info.channels + c)];
  return a;
}

// The frame of `a` starting at `start`, as wav_source would emit it.
inline AudioFrame frame_of(const Audio& a, std::size_t start, int window) {
  AudioFrame f;
  f.sample_rate = a.rate;
  f.channels = static_cast<int>(a.channels.size());
  f.first_sample = static_cast<std::int64_t>(start);
  for (const auto& ch : a.channels)
    f.samples.insert(f.samples.end(), ch.begin() + static_cast<std::ptrdiff_t>(start),
                     ch.begin() + static_cast<std::ptrdiff_t>(start) + window);
  return f;
}

inline Timestamp stamp_of(std::size_t sample, int rate) { return static_cast<Timestamp>(sample) * kNanosPerSecond / rate; }

// Feeds every whole window of `a` to `input`.
inline void feed_windows(NodeHarness& h, const Audio& a, int window, int hop, const std::string& input = "frames") {
  for (std::size_t start = 0; start + static_cast<std::size_t>(window) <= a.length(); start += static_cast<std::size_t>(hop))
    h.feed(input, stamp_of(start, a.rate), frame_of(a, start, window));
}

}  // namespace percept::testing
