// Writes a recording folder as conventions.md lays it out (audio.wav, truth.csv, microphones.yaml)
// for a far-field source at a fixed head azimuth: silence (sensor noise only) for the gate's
// calibration, then a broadband source delayed between the microphones by d·cos θ / c exactly, then
// silence. The pipeline tests write such folders, and config/recordings/doa_demo/ (the default input
// of pipelines/audio_doa.yaml) is one, checked against this generator by
// AudioDoaPipeline.BundledDemoRecordingIsWhatItsGeneratorWrites.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "audio_test_support.hpp"

namespace percept::testing {

struct RecordingSpec {
  int rate = 16000;
  double seconds = 3.0;
  double source_start = 1.2;  // s; the gate calibrates over the first second
  double source_end = 2.9;
  double azimuth_deg = 65.0;
  double source_sigma = 0.1;    // −20 dBFS
  double sensor_sigma = 0.001;  // −60 dBFS, independent per channel
  unsigned seed = 1;
  int channels = 2;  // 1 writes only the left microphone (a bad recording for the branch)
};

inline Audio render_recording(const RecordingSpec& s) {
  const auto n = static_cast<std::size_t>(std::llround(s.seconds * s.rate));
  std::vector<float> source = gaussian(n, s.source_sigma, s.seed);
  const double ramp = 0.02;  // s: raised-cosine onset and offset, so the delay's circular wrap stays silent
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / s.rate;
    double g = 0.0;
    if (t >= s.source_start && t < s.source_end) {
      g = 1.0;
      if (t < s.source_start + ramp) g = 0.5 - 0.5 * std::cos(M_PI * (t - s.source_start) / ramp);
      if (t > s.source_end - ramp) g = 0.5 - 0.5 * std::cos(M_PI * (s.source_end - t) / ramp);
    }
    source[i] = static_cast<float>(source[i] * g);
  }
  Audio a = pair_from(source, s.azimuth_deg, s.rate);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto sensor = gaussian(n, s.sensor_sigma, s.seed + 100 + static_cast<unsigned>(c));
    for (std::size_t i = 0; i < n; ++i) a.channels[c][i] += sensor[i];
  }
  if (s.channels == 1) a.channels.resize(1);
  return a;
}

inline void write_recording(const std::filesystem::path& dir, const RecordingSpec& s) {
  std::filesystem::create_directories(dir);
  write_wav(dir / "audio.wav", render_recording(s));
  std::ofstream truth(dir / "truth.csv");
  truth << "t,speaker_azimuth_head_deg,speaker_elevation_head_deg,speaker_azimuth_body_deg,speaking,in_view,head_pan_deg\n";
  for (int i = 0; i < static_cast<int>(std::llround(s.seconds * 30)); ++i) {
    const double t = i / 30.0;
    const bool speaking = t >= s.source_start && t < s.source_end;
    truth << fmt::format("{:.6f},{},0,{},{},,0\n", t, s.azimuth_deg, s.azimuth_deg, speaking ? 1 : 0);
  }
  std::ofstream(dir / "microphones.yaml") << "# The microphones of this recording (the format of config/arrays/): head frame, metres.\n"
                                             "name: robot_head\n"
                                             "microphones:\n"
                                             "  - {name: left, position: [-0.0675, 0.0, 0.0]}\n"
                                             "  - {name: right, position: [0.0675, 0.0, 0.0]}\n";
}

}  // namespace percept::testing
