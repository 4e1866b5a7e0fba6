// Audio files through libsndfile: the recordings a scene plays (voices, noise) and the audio.wav a
// simulation writes. Written files carry no PEAK chunk, whose time stamp would make two runs differ.
#pragma once

#include <filesystem>
#include <vector>

#include "scene/scene.hpp"

namespace percept::scene {

struct MonoAudio {
  std::vector<float> samples;
  int sample_rate = 0;
};

// Reads a mono file (any format libsndfile reads) as floats in [−1, 1]; throws std::runtime_error
// naming the file for an unreadable, empty, non-mono or non-finite one.
MonoAudio read_mono(const std::filesystem::path& path);

// Reads every channel of a file (planar) with its sample rate; throws std::runtime_error naming it.
struct MultiAudio {
  std::vector<std::vector<float>> channels;
  int sample_rate = 0;
};
MultiAudio read_channels(const std::filesystem::path& path);

// The sample a file of `format` holds for x: float32 keeps it; pcm16 rounds to 1/32768 steps,
// clamped to [−1, 1 − 1/32768], which is exactly what a reader gets back.
float quantize(float x, SampleFormat format);

// Writes interleaved-on-disk WAV from planar channels (all the same length), quantized as above.
// Throws std::runtime_error naming the path on failure.
void write_wav(const std::filesystem::path& path, const std::vector<std::vector<float>>& channels, int sample_rate, SampleFormat format);

}  // namespace percept::scene
