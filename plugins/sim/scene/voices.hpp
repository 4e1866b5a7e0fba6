// The dry sound of an utterance: a recording or espeak-ng's speech, at the scene's sample rate,
// with its leading and trailing silence cut off so that the utterance's `start` is its first voiced
// sample and its speaking interval (truth.csv `speaking`) ends with its last one.
#pragma once

#include <span>
#include <vector>

#include "scene/scene.hpp"

namespace percept::scene {

// Frames of 10 ms more than this far below the loudest frame count as silence.
inline constexpr double kSilenceBelowPeakDb = 40.0;

// [first, last) of the samples from the first to the last frame within kSilenceBelowPeakDb of the
// loudest 10-ms frame; {0, 0} for a silent signal.
std::pair<std::size_t, std::size_t> voiced_span(std::span<const float> x, int sample_rate);

// Loads (or synthesizes), resamples to `sample_rate`, trims, and cuts to the utterance's duration.
// Throws std::runtime_error naming the file or the text.
std::vector<float> load_utterance(const Utterance& u, int sample_rate);

// Root mean square.
double rms(std::span<const float> x);

}  // namespace percept::scene
