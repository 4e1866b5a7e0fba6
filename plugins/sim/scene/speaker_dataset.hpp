// The speaker data set (`percept simulate --dataset speaker`): recording folders with audio and the
// head camera, in train/, val/ and test/, for training and scoring the audio-visual localizer
// (seed 000, algorithms.md §A6-A7).
//
// - train/: the training phase (§A6): the head still, one recording per speaker and bin centre
//   (5°, 15°, …, 175°), by day and by night.
// - val/ and test/: the experiment's conditions (§A7), each its own recording: day, night, five
//   backgrounds, clutter, occlusion (30-60% of the face), SNR 20, 10 and 0 dB, a moving speaker.
//   The difficulty of each condition is fixed here, before anything is tuned on it, and written
//   into conditions.json (lighting.hpp's presets; occluders; noise).
//
// Kept apart: each split has its own faces (train: the VOC photos 2007_007763 and 2008_002079; val:
// 2008_001322; test: 2008_001009, astronaut, messi), background photos, rooms, utterances (the CMU
// ARCTIC split of the audio data set), stretch of the noise recording and random streams. Every
// recording opens with at least 1.25 s of the speaker's silence.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::scene {

struct SpeakerDatasetOptions {
  std::filesystem::path out;
  std::filesystem::path data;  // the shared data folder
  std::uint64_t seed = 1;
  bool quick = false;  // a small subset (every condition, fewer angles, short recordings) for CI
  int jobs = 1;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct SpeakerDatasetSummary {
  std::size_t recordings = 0;
  double seconds = 0;
};

// The conditions of val/ and test/, in order.
const std::vector<std::string>& speaker_conditions();

// Throws std::runtime_error (a missing file names what provides it).
SpeakerDatasetSummary make_speaker_dataset(const SpeakerDatasetOptions& options);

}  // namespace percept::scene
