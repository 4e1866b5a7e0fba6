// The audio data set (`percept simulate --dataset audio`): recording folders in train/, val/ and
// test/, one speaker each at a bin-centre azimuth (5°, 15°, …, 175°) with the mouth at the
// microphones' height, over T60 ∈ {0, 0.2, 0.4, 0.6} s × SNR ∈ {30, 20, 10, 0} dB.
//
// The splits are kept apart: each has its own rooms, head and speaker placements, utterances (the six
// CMU ARCTIC recordings, two per split, one of each talker) and stretch of the household noise
// recording (train its first 58%, val the next 21%, test the last 21%), and its own random streams.
// The noise of a recording at SNR S is the dishes recording played from a point in the room (half the
// noise power), pink diffuse noise (30%) and sensor noise (20%): together exactly S.
//
// Every recording's scene is written as a scene file into its folder (scene.yaml, with paths relative
// to that folder) and simulated from there, so `percept simulate DIR/test/<name>/scene.yaml` remakes
// it. Each target speaker is silent for the first 1.25-1.75 s.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::scene {

struct AudioDatasetOptions {
  std::filesystem::path out;
  std::filesystem::path data;  // the shared data folder: audio/speech/ and audio/noise/
  std::uint64_t seed = 1;
  bool quick = false;  // a small subset for CI: every cell, fewer angles (see audio_dataset.cpp)
  int jobs = 1;        // recordings simulated at once; the files do not depend on it
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct AudioDatasetSummary {
  std::size_t recordings = 0;
  double audio_seconds = 0;
};

// The grid and where each split's material comes from.
inline constexpr double kDatasetT60s[] = {0.0, 0.2, 0.4, 0.6};
inline constexpr double kDatasetSnrs[] = {30.0, 20.0, 10.0, 0.0};
inline constexpr const char* kDatasetSplits[] = {"train", "val", "test"};

// Throws std::runtime_error (a missing corpus file names the --data folder to pass).
AudioDatasetSummary make_audio_dataset(const AudioDatasetOptions& options);

}  // namespace percept::scene
