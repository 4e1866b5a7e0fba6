// conventions.md's signal-to-noise ratio measured on written recordings, for the simulator's tests.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/audio_file.hpp"
#include "scene_test_support.hpp"

namespace percept::scene::test_support {

// Speech power over the rows where truth.csv says the target speaks, over the noise power on the
// same rows, per channel: conventions.md's SNR, measured on the written files. The noise is the
// difference between the recording and the same scene without its noise sources.
inline std::vector<double> measured_snr(const fs::path& noisy, const fs::path& clean) {
  const MultiAudio a = read_channels(noisy / "audio.wav"), b = read_channels(clean / "audio.wav");
  const auto truth = test_support::read_csv_columns(clean / "truth.csv");
  std::vector<double> out;
  for (std::size_t c = 0; c < a.channels.size(); ++c) {
    double speech = 0, noise = 0;
    const std::vector<std::string>& times = truth.at("t");
    for (std::size_t r = 0; r + 1 < times.size(); ++r) {  // each row covers the time up to the next
      if (truth.at("speaking")[r] != "1") continue;
      const auto first = static_cast<std::size_t>(std::lround(std::stod(times[r]) * b.sample_rate)),
                 last = static_cast<std::size_t>(std::lround(std::stod(times[r + 1]) * b.sample_rate));
      for (std::size_t i = first; i < last && i < a.channels[c].size(); ++i) {
        const double s = b.channels[c][i], n = static_cast<double>(a.channels[c][i]) - s;
        speech += s * s;
        noise += n * n;
      }
    }
    out.push_back(10 * std::log10(speech / noise));
  }
  return out;
}

}  // namespace percept::scene::test_support
