#include "scene/audio_file.hpp"

#include <fmt/format.h>
#include <sndfile.h>
#include <algorithm>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>

namespace percept::scene {

namespace {
struct CloseSndfile {
  void operator()(SNDFILE* f) const { sf_close(f); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, CloseSndfile>;
}  // namespace

MonoAudio read_mono(const std::filesystem::path& path) {
  SF_INFO info{};
  SndfilePtr file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) throw std::runtime_error(fmt::format("cannot read '{}' as audio: {}", path.string(), sf_strerror(nullptr)));
  if (info.channels != 1)
    throw std::runtime_error(fmt::format("'{}' has {} channels; voices and noise recordings must be mono", path.string(), info.channels));
  if (info.frames <= 0) throw std::runtime_error(fmt::format("'{}' holds no samples", path.string()));
  MonoAudio out;
  out.sample_rate = info.samplerate;
  out.samples.resize(static_cast<std::size_t>(info.frames));
  const sf_count_t got = sf_readf_float(file.get(), out.samples.data(), info.frames);
  out.samples.resize(static_cast<std::size_t>(std::max<sf_count_t>(0, got)));
  for (std::size_t i = 0; i < out.samples.size(); ++i)
    if (!std::isfinite(out.samples[i])) throw std::runtime_error(fmt::format("'{}' holds a non-finite sample at {}", path.string(), i));
  return out;
}

MultiAudio read_channels(const std::filesystem::path& path) {
  SF_INFO info{};
  SndfilePtr file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) throw std::runtime_error(fmt::format("cannot read '{}' as audio: {}", path.string(), sf_strerror(nullptr)));
  const auto m = static_cast<std::size_t>(info.channels), frames = static_cast<std::size_t>(std::max<sf_count_t>(0, info.frames));
  std::vector<float> interleaved(m * frames);
  const auto got = static_cast<std::size_t>(std::max<sf_count_t>(0, sf_readf_float(file.get(), interleaved.data(), info.frames)));
  MultiAudio out;
  out.sample_rate = info.samplerate;
  out.channels.assign(m, std::vector<float>(got));
  for (std::size_t i = 0; i < got; ++i)
    for (std::size_t c = 0; c < m; ++c) out.channels[c][i] = interleaved[i * m + c];
  return out;
}

float quantize(float x, SampleFormat format) {
  if (format == SampleFormat::kFloat32) return x;
  const long q = std::lrint(static_cast<double>(x) * 32768.0);
  return static_cast<float>(std::clamp<long>(q, -32768, 32767)) / 32768.0f;
}

void write_wav(const std::filesystem::path& path, const std::vector<std::vector<float>>& channels, int sample_rate, SampleFormat format) {
  if (channels.empty()) throw std::runtime_error(fmt::format("'{}': no channels to write", path.string()));
  const std::size_t frames = channels.front().size();
  const std::size_t m = channels.size();
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = static_cast<int>(m);
  info.format = SF_FORMAT_WAV | (format == SampleFormat::kPcm16 ? SF_FORMAT_PCM_16 : SF_FORMAT_FLOAT);
  SndfilePtr file(sf_open(path.c_str(), SFM_WRITE, &info));
  if (!file) throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), sf_strerror(nullptr)));
  sf_command(file.get(), SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  constexpr std::size_t kBlock = 4096;
  std::vector<float> fbuf;
  std::vector<short> sbuf;
  for (std::size_t first = 0; first < frames; first += kBlock) {
    const std::size_t n = std::min(kBlock, frames - first);
    sf_count_t wrote = 0;
    if (format == SampleFormat::kPcm16) {
      // Our own rounding: libsndfile scales by 32767 on writing but by 1/32768 on reading.
      sbuf.resize(n * m);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < m; ++c)
          sbuf[i * m + c] = static_cast<short>(std::lrint(static_cast<double>(quantize(channels[c][first + i], format)) * 32768.0));
      wrote = sf_writef_short(file.get(), sbuf.data(), static_cast<sf_count_t>(n));
    } else {
      fbuf.resize(n * m);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < m; ++c) fbuf[i * m + c] = channels[c][first + i];
      wrote = sf_writef_float(file.get(), fbuf.data(), static_cast<sf_count_t>(n));
    }
    if (wrote != static_cast<sf_count_t>(n))
      throw std::runtime_error(fmt::format("writing '{}' failed: {}", path.string(), sf_strerror(file.get())));
  }
  if (sf_close(file.release()) != 0) throw std::runtime_error(fmt::format("closing '{}' failed", path.string()));
}

}  // namespace percept::scene
