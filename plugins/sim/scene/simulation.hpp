// Renders a scene's sound at its microphones: every person's utterances along their trajectory and
// every point noise source through the room (image-source RIRs, acoustics/renderer.hpp), diffuse
// noise by coherence mixing (diffuse_noise.hpp), sensor noise per channel, all summed.
//
// Levels. A person's `level_db` is the RMS of their speech 1 m in front of the mouth in free field
// (the renderer's direct path has amplitude 1/(4πr)); a point noise source's likewise; a babble
// source's is each talker's. A diffuse or sensor source's `level_db` is its RMS at each microphone.
// An `snr_db` scales a source after rendering so that, conventions.md, on every channel the target's
// speech power over the samples where the target speaks, over this source's power on the same
// samples, is the SNR. For sound through the air that is one gain per channel: near the head the
// speech and the noise arrive with different level differences between the microphones (a talker
// 1 m away at 5° is 1.2 dB louder on the right), and a single gain would leave the channels' SNRs
// that far apart. The per-channel gains change the noise's level difference by as much, never its
// timing, which is what localization measures. A `level_db` source keeps its physical levels.
//
// Deterministic: the same scene and seed give the same samples, bit for bit. Each random part draws
// from its own stream (random.hpp), named after the part.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "acoustics/room.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

struct Interval {
  double begin = 0, end = 0;  // s, [begin, end)
};

struct NoiseReport {
  std::string name;
  NoiseKind kind = NoiseKind::kSensor;
  std::optional<double> snr_db, level_db;  // as the scene asks
  std::vector<double> snr_measured_db;     // per channel: the target's speech over this source alone
  std::optional<double> offset_s;          // point noise: where in the recording playback started
};

struct Simulation {
  int sample_rate = 16000;
  double duration = 0;                    // s
  std::vector<Vec3> microphones;          // room frame, channel order
  std::vector<std::vector<float>> audio;  // per channel, exactly the samples audio.wav holds
  std::vector<Interval> speaking;         // the target's speaking intervals
  acoustics::ShoeboxRoom room;
  std::vector<double> speech_power;  // per channel, over the speaking samples (linear, full scale 1)
  std::vector<double> noise_power;   // all noise sources together, over the same samples
  std::vector<NoiseReport> noise;
  double peak = 0;  // largest |sample| of the mix

  std::size_t samples() const { return audio.empty() ? 0 : audio.front().size(); }
  // 10·log10(speech / noise) per channel; empty when nobody speaks or there is no noise.
  std::vector<double> snr_measured_db() const;
};

// Throws InvalidScene (scene_parser.hpp) when a voice or recording cannot be loaded, utterances
// overlap, or the duration is unknown; std::runtime_error when the mix would clip. A scene without
// sound (Scene::has_audio) gives its duration and no channels.
Simulation simulate(const Scene& scene, std::uint64_t seed);

// The requested total SNR of every noise source with `snr_db` together, if any has one.
std::optional<double> requested_snr_db(const Scene& scene);

}  // namespace percept::scene
