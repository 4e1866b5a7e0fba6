// `percept simulate SCENE --out DIR`, run as a process, checked against what geometry and the
// conventions say the recording folder must hold: the inter-channel delay of a source at azimuth θ is
// d·cos θ / c (channel 0, the left microphone, lags), the SNR measured on the written file as
// conventions.md defines it is the requested one, truth.csv's angles are the geometry's, and the same
// seed gives the same bytes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "percept/dsp/fft.hpp"
#include "scene/audio_file.hpp"
#include "scene/espeak.hpp"
#include "scene_test_support.hpp"
#include "snr_measurement.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;

using test_support::measured_snr;
using test_support::SceneTest;
using test_support::show;
using test_support::slurp;
using ::testing::HasSubstr;

constexpr int kRate = 16000;
constexpr double kC = 343.0, kD = 0.135;

// Broadband noise with no silence at either end, so the utterance's speaking interval is exactly
// [start, start + seconds).
fs::path write_noise_voice(const fs::path& path, double seconds, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 0.2f);
  std::vector<float> x(static_cast<std::size_t>(seconds * kRate));
  for (float& v : x) v = g(rng);
  write_wav(path, {x}, kRate, SampleFormat::kFloat32);
  return path;
}

// The lag (samples) by which channel 0 trails channel 1 over samples [first, last): the slope of the
// phase of the averaged cross-spectrum X0·conj(X1) = |S|²·e^{−iω·lag}, unwrapped from 100 Hz up to
// 7 kHz and fitted through the origin, weighted by its magnitude.
double measure_lag(const std::vector<float>& x0, const std::vector<float>& x1, std::size_t first, std::size_t last) {
  constexpr std::size_t n = 1024;
  dsp::RealFft fft(n);
  std::vector<float> a(n), b(n);
  std::vector<std::complex<float>> fa(fft.bins()), fb(fft.bins());
  std::vector<std::complex<double>> cross(fft.bins());
  for (std::size_t s = first; s + n <= last; s += n / 2) {
    for (std::size_t i = 0; i < n; ++i) {
      const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / n);
      a[i] = static_cast<float>(w * x0[s + i]);
      b[i] = static_cast<float>(w * x1[s + i]);
    }
    fft.forward(a, fa);
    fft.forward(b, fb);
    for (std::size_t k = 0; k < fft.bins(); ++k) cross[k] += std::complex<double>(fa[k]) * std::conj(std::complex<double>(fb[k]));
  }
  const auto k_lo = static_cast<std::size_t>(100.0 * n / kRate), k_hi = static_cast<std::size_t>(7000.0 * n / kRate);
  double phase = std::arg(cross[k_lo]), previous = phase, num = 0, den = 0;
  for (std::size_t k = k_lo; k <= k_hi; ++k) {
    const double raw = std::arg(cross[k]);
    if (k > k_lo) phase += std::remainder(raw - previous, 2 * std::numbers::pi);
    previous = raw;
    const double w = 2 * std::numbers::pi * static_cast<double>(k) / n, weight = std::abs(cross[k]);
    num += weight * w * phase;
    den += weight * w * w;
  }
  return -num / den;
}

class Simulate : public SceneTest {
 protected:
  CliResult simulate(const fs::path& scene, const fs::path& out, const std::string& extra = "") {
    return percept("simulate '" + scene.string() + "' --out '" + out.string() + "' " + extra);
  }
};

TEST_F(Simulate, DirectPathDelayBetweenChannelsIsDCosThetaOverC) {
  const fs::path voice = write_noise_voice(dir_ / "noise_voice.wav", 1.5, 3);
  for (double azimuth : {5.0, 15.0, 45.0, 90.0, 120.0, 165.0, 175.0}) {
    SCOPED_TRACE(fmt::format("azimuth {}°", azimuth));
    // Anechoic, 3 m away (the far-field formula is then exact to 0.002 sample), head turned 37°.
    const fs::path scene = write(fmt::format("delay_{}.yaml", azimuth), fmt::format(R"yaml(scene: delay
room: {{size: [12, 12, 4], t60: 0}}
head: {{position: [6, 6, 1.5], yaw: 37}}
people:
  - name: s
    position: {{azimuth: {}, distance: 3}}
    utterances:
      - {{start: 1.2, file: noise_voice.wav}}
duration: 3.0
)yaml",
                                                                                    azimuth));
    const CliResult r = simulate(scene, dir_ / "out");
    ASSERT_EQ(r.code, 0) << show(r);
    const MultiAudio audio = read_channels(dir_ / "out" / "audio.wav");
    ASSERT_EQ(audio.channels.size(), 2u);
    ASSERT_EQ(audio.sample_rate, kRate);
    const double expected = kD * std::cos(azimuth * std::numbers::pi / 180.0) / kC * kRate;
    const double lag =
        measure_lag(audio.channels[0], audio.channels[1], static_cast<std::size_t>(1.3 * kRate), static_cast<std::size_t>(2.6 * kRate));
    EXPECT_NEAR(lag, expected, 0.05) << "channel 0 (left) must trail channel 1 (right) by d·cos θ / c";
    fmt::print("azimuth {:5.1f}°: channel 0 lags by {:+.4f} samples, d·cos θ / c = {:+.4f} ({:+.4f})\n", azimuth, lag, expected,
               lag - expected);
  }
}

TEST_F(Simulate, SnrOfTheWrittenFileIsTheRequestedOneWithinHalfADecibel) {
  const std::string speech = (test_support::kSpeech / "cmu_arctic_us_aew_a0001.wav").string();
  if (!fs::exists(speech) || !fs::exists(test_support::kDishes))
    GTEST_SKIP() << "the shared speech or noise data is absent: " << speech << ", " << test_support::kDishes;
  const std::string dishes = test_support::kDishes.string();
  struct Case {
    std::string name, noise;
    double t60, snr;
  };
  const std::vector<Case> cases = {
      {"sensor_10", "  - {type: sensor, snr_db: 10}\n", 0.3, 10.0},
      {"diffuse_5", "  - {type: diffuse, spectrum: pink, snr_db: 5}\n", 0.6, 5.0},
      // The data set's mix at 0 dB: the dishes (half the noise power), diffuse (30%) and sensor noise (20%).
      {"mix_0",
       fmt::format("  - {{type: point, file: '{}', position: [0.8, 4.2, 1.0], offset: 30, snr_db: 3.0103}}\n"
                   "  - {{type: diffuse, snr_db: 5.2288}}\n  - {{type: sensor, snr_db: 6.9897}}\n",
                   dishes),
       0.4, 0.0},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string body = fmt::format(R"yaml(scene: snr
seed: 5
room: {{size: [6, 5, 3], t60: {}}}
head: {{position: [3, 2, 1.2], yaw: 10}}
people:
  - name: s
    position: {{azimuth: 70, distance: 1.7}}
    utterances:
      - {{start: 1.3, file: '{}'}}
)yaml",
                                         c.t60, speech);
    const CliResult noisy = simulate(write(c.name + ".yaml", body + "noise:\n" + c.noise), dir_ / c.name);
    ASSERT_EQ(noisy.code, 0) << show(noisy);
    const CliResult clean = simulate(write(c.name + "_clean.yaml", body), dir_ / (c.name + "_clean"));
    ASSERT_EQ(clean.code, 0) << show(clean);
    const auto snr = measured_snr(dir_ / c.name, dir_ / (c.name + "_clean"));
    ASSERT_EQ(snr.size(), 2u);
    for (std::size_t ch = 0; ch < 2; ++ch) EXPECT_NEAR(snr[ch], c.snr, 0.5) << "channel " << ch;
    fmt::print("{}: requested {} dB, measured {:.3f} / {:.3f} dB\n", c.name, c.snr, snr[0], snr[1]);
    EXPECT_EQ(test_support::json_field(slurp(dir_ / c.name / "conditions.json"), "snr_db"), fmt::format("{}", c.snr));
  }
}

TEST_F(Simulate, TruthAnglesAndSpeakingFollowTheGeometry) {
  write_noise_voice(dir_ / "voice.wav", 1.5, 4);
  const fs::path scene = write("truth.yaml", R"yaml(scene: truth
room: {size: [6, 5, 3], t60: 0.2}
head: {position: [3, 2.5, 1.1], yaw: -20}
people:
  - name: walker
    target: true
    trajectory:
      - {t: 0, position: [1, 4, 1.1]}
      - {t: 2, position: [5, 4.5, 1.6]}
      - {t: 4, position: [4.5, 1.0, 1.1]}
    utterances:
      - {start: 1.0, file: voice.wav}
duration: 4.5
)yaml");
  const CliResult r = simulate(scene, dir_ / "out");
  ASSERT_EQ(r.code, 0) << show(r);
  const auto truth = test_support::read_csv_columns(dir_ / "out" / "truth.csv");
  EXPECT_TRUE(
      slurp(dir_ / "out" / "truth.csv")
          .starts_with("t,speaker_azimuth_head_deg,speaker_elevation_head_deg,speaker_azimuth_body_deg,speaking,in_view,head_pan_deg\n"));
  ASSERT_EQ(truth.at("t").size(), 135u) << "30 rows per second for t < 4.5 s";
  struct P {
    double t, x, y, z;
  };
  const std::vector<P> path = {{0, 1, 4, 1.1}, {2, 5, 4.5, 1.6}, {4, 4.5, 1.0, 1.1}};
  for (std::size_t k = 0; k < 135; ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    const double t = static_cast<double>(k) / 30.0;
    EXPECT_NEAR(std::stod(truth.at("t")[k]), t, 1e-9);
    const std::size_t seg = t < 2 ? 0 : 1;
    const double u = std::min(1.0, (t - path[seg].t) / (path[seg + 1].t - path[seg].t));  // held after the last waypoint
    const double x = path[seg].x + u * (path[seg + 1].x - path[seg].x), y = path[seg].y + u * (path[seg + 1].y - path[seg].y),
                 z = path[seg].z + u * (path[seg + 1].z - path[seg].z);
    // The room-frame bearing from the head, minus the head's yaw, wrapped to (−180°, 180°].
    double azimuth = std::atan2(y - 2.5, x - 3.0) * 180 / std::numbers::pi + 20.0;
    if (azimuth > 180) azimuth -= 360;
    const double elevation = std::atan2(z - 1.1, std::hypot(x - 3.0, y - 2.5)) * 180 / std::numbers::pi;
    EXPECT_NEAR(std::stod(truth.at("speaker_azimuth_head_deg")[k]), azimuth, 1e-4);
    EXPECT_NEAR(std::stod(truth.at("speaker_elevation_head_deg")[k]), elevation, 1e-4);
    EXPECT_NEAR(std::stod(truth.at("speaker_azimuth_body_deg")[k]), azimuth, 1e-4) << "head pan 0: body = head";
    EXPECT_EQ(truth.at("speaking")[k], t >= 1.0 && t < 2.5 ? "1" : "0");
    EXPECT_EQ(truth.at("in_view")[k], "") << "no camera: unknown";
    EXPECT_EQ(std::stod(truth.at("head_pan_deg")[k]), 0.0);
  }
}

TEST_F(Simulate, SameSeedGivesByteIdenticalFilesAndAnotherSeedOtherNoise) {
  const fs::path scene = fs::path(PERCEPT_SOURCE_DIR) / "config" / "scenes" / "speaker_static.yaml";
  if (!fs::exists(test_support::kDishes) || !fs::exists(test_support::kSpeech))
    GTEST_SKIP() << "the shared noise or speech data is absent under " << test_support::kData;
  ASSERT_EQ(simulate(scene, dir_ / "a", "--seed 11").code, 0);
  ASSERT_EQ(simulate(scene, dir_ / "b", "--seed 11").code, 0);
  ASSERT_EQ(simulate(scene, dir_ / "c", "--seed 12").code, 0);
  for (const char* f : {"audio.wav", "microphones.yaml", "truth.csv", "conditions.json", "scene.yaml"}) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(fs::exists(dir_ / "a" / f));
    EXPECT_TRUE(slurp(dir_ / "a" / f) == slurp(dir_ / "b" / f)) << "same scene and seed: the same bytes";
  }
  EXPECT_FALSE(slurp(dir_ / "a" / "audio.wav") == slurp(dir_ / "c" / "audio.wav")) << "another seed draws other sensor noise";
  EXPECT_EQ(slurp(dir_ / "a" / "truth.csv"), slurp(dir_ / "c" / "truth.csv")) << "the truth does not depend on the noise";
  EXPECT_EQ(slurp(dir_ / "a" / "scene.yaml"), slurp(scene)) << "the scene is copied byte for byte";
  EXPECT_EQ(test_support::json_field(slurp(dir_ / "c" / "conditions.json"), "seed"), "12");
  // Without --seed the scene's own `seed: 1` counts.
  ASSERT_EQ(simulate(scene, dir_ / "d").code, 0);
  EXPECT_EQ(test_support::json_field(slurp(dir_ / "d" / "conditions.json"), "seed"), "1");
}

TEST_F(Simulate, Pcm16FilesHoldTheFloatSamplesRoundedTo16Bits) {
  write_noise_voice(dir_ / "voice.wav", 1.0, 5);
  const std::string body = R"yaml(scene: fmt
seed: 2
room: {size: [5, 4, 3], t60: 0.3}
head: {position: [2.5, 2, 1.2]}
people:
  - {name: s, position: {azimuth: 120, distance: 1.2}, utterances: [{start: 1.1, file: voice.wav}]}
noise:
  - {type: sensor, snr_db: 25}
)yaml";
  ASSERT_EQ(simulate(write("f.yaml", body), dir_ / "float").code, 0);
  ASSERT_EQ(simulate(write("p.yaml", body + "sample_format: pcm16\n"), dir_ / "pcm").code, 0);
  const MultiAudio f = read_channels(dir_ / "float" / "audio.wav"), p = read_channels(dir_ / "pcm" / "audio.wav");
  ASSERT_EQ(f.channels.size(), p.channels.size());
  ASSERT_EQ(f.channels[0].size(), p.channels[0].size());
  for (std::size_t c = 0; c < f.channels.size(); ++c)
    for (std::size_t i = 0; i < f.channels[c].size(); ++i) {
      const double expected = std::clamp(std::nearbyint(static_cast<double>(f.channels[c][i]) * 32768.0), -32768.0, 32767.0) / 32768.0;
      ASSERT_EQ(p.channels[c][i], static_cast<float>(expected)) << "channel " << c << " sample " << i;
    }
}

TEST_F(Simulate, EspeakUtteranceIsSpokenAtItsStart) {
  if (!espeak_available()) GTEST_SKIP() << "espeak-ng is not installed (apt-get install espeak-ng)";
  const fs::path scene = write("espeak.yaml", R"yaml(scene: tts
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2]}
people:
  - name: robot_voice
    position: {azimuth: 90, distance: 1.0}
    utterances:
      - {start: 1.5, text: "Hello, this is a test.", voice: en-us, speed: 175}
)yaml");
  const CliResult r = simulate(scene, dir_ / "out");
  ASSERT_EQ(r.code, 0) << show(r);
  const auto truth = test_support::read_csv_columns(dir_ / "out" / "truth.csv");
  std::size_t first = truth.at("t").size();
  for (std::size_t k = 0; k < truth.at("t").size(); ++k)
    if (truth.at("speaking")[k] == "1") {
      first = k;
      break;
    }
  ASSERT_LT(first, truth.at("t").size());
  EXPECT_EQ(first, 45u) << "the first row at or after 1.5 s";
  const MultiAudio a = read_channels(dir_ / "out" / "audio.wav");
  double before = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(1.4 * kRate); ++i)
    before = std::max(before, static_cast<double>(std::fabs(a.channels[0][i])));
  EXPECT_EQ(before, 0.0) << "silence before the utterance (no noise in this scene)";
}

TEST_F(Simulate, TextWithoutEspeakIsAClearErrorAtTheUtterance) {
  const fs::path scene = write("tts.yaml", R"yaml(scene: tts
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2]}
people:
  - name: s
    position: {azimuth: 90, distance: 1.0}
    utterances:
      - {start: 1.5, text: "Hello"}
)yaml");
  // An empty PATH: no espeak-ng to be found, as on a machine without the package.
  const std::string command = "PATH=/nonexistent '" + std::string(PERCEPT_CLI) + "' simulate '" + scene.string() + "' --out '" +
                              (dir_ / "out").string() + "' 2>'" + (dir_ / "err.txt").string() + "'";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_THAT(slurp(dir_ / "err.txt"), HasSubstr("tts.yaml:8:9: error: espeak-ng is not installed, so the text \"Hello\" cannot be spoken; "
                                                 "install it (`apt-get install espeak-ng`)"));
}

TEST_F(Simulate, InvalidSceneExitsWithTwoAndListsProblemsWithPositions) {
  const fs::path scene = write("bad.yaml", "scene: bad\nroom: {size: [6, 5, 3], t60: 0.4}\nhead: {position: [3, 2, 1.2]}\nnoize: []\n");
  const CliResult r = simulate(scene, dir_ / "out");
  EXPECT_EQ(r.code, 2) << show(r);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:4:1: error: unknown key 'noize' in the scene; did you mean 'noise'?"));
  EXPECT_THAT(r.err, HasSubstr("1 error"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "audio.wav")) << "nothing is written for an invalid scene";
  const CliResult usage = percept("simulate --out '" + (dir_ / "x").string() + "'");
  EXPECT_EQ(usage.code, 2) << show(usage);
  EXPECT_THAT(usage.err, HasSubstr("either a scene file or --dataset audio"));
}

TEST_F(Simulate, MicrophonesYamlDescribesTheRobotHead) {
  write_noise_voice(dir_ / "voice.wav", 1.0, 6);
  const fs::path scene = write("mics.yaml", R"yaml(scene: mics
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2], yaw: 90}
people:
  - {name: s, position: {azimuth: 30, distance: 1.2}, utterances: [{start: 1.1, file: voice.wav}]}
)yaml");
  ASSERT_EQ(simulate(scene, dir_ / "out").code, 0);
  const std::string text = slurp(dir_ / "out" / "microphones.yaml");
  EXPECT_THAT(text, HasSubstr("speed_of_sound: 343\n"));
  EXPECT_THAT(text, HasSubstr("distance: 0.135"));
  EXPECT_THAT(text, HasSubstr("{channel: 0, name: left, position: [-0.0675, 0, 0], room_position: [2.5, 1.9325, 1.2]}"));
  EXPECT_THAT(text, HasSubstr("{channel: 1, name: right, position: [0.0675, 0, 0], room_position: [2.5, 2.0675, 1.2]}"));
}

TEST_F(Simulate, MicrophoneNamesThatAreNoPlainYamlAreQuotedInMicrophonesYaml) {
  write_noise_voice(dir_ / "voice.wav", 1.0, 6);
  const fs::path scene = write("names.yaml", R"yaml(scene: names
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2]}
microphones: {positions: [[-0.07, 0, 0], [0.07, 0, 0], [0, 0.07, 0]], names: ["left, front}", "right: x", "null"]}
people:
  - {name: s, position: {azimuth: 30, distance: 1.2}, utterances: [{start: 1.1, file: voice.wav}]}
)yaml");
  ASSERT_EQ(simulate(scene, dir_ / "out").code, 0);
  const YAML::Node mics = YAML::LoadFile((dir_ / "out" / "microphones.yaml").string())["microphones"];
  ASSERT_EQ(mics.size(), 3u);
  EXPECT_EQ(mics[0]["name"].as<std::string>(), "left, front}");
  EXPECT_EQ(mics[1]["name"].as<std::string>(), "right: x");
  ASSERT_FALSE(mics[2]["name"].IsNull()) << "a microphone named null read back as no name";
  EXPECT_EQ(mics[2]["name"].as<std::string>(), "null");
}

TEST_F(Simulate, ASceneSimulatedOverAnEarlierRecordingReplacesItAndAFailureLeavesNothing) {
  // The first recording has a camera, whose people wear the shared data set's face photos.
  if (!fs::exists(test_support::kData / "faces" / "images" / "2008_001009.jpg") ||
      !fs::exists("/usr/share/doc/opencv-doc/examples/data/home.jpg"))
    GTEST_SKIP() << "the face photos (../shared/data/faces) or opencv-doc's samples are absent";
  write_noise_voice(dir_ / "voice.wav", 1.0, 6);
  const fs::path out = dir_ / "rec";
  const fs::path with_camera = write("camera.yaml", R"yaml(scene: camera
duration: 2.5
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2]}
camera: {image_size: [160, 120], fps: 10}
people:
  - {name: s, position: {azimuth: 100, distance: 1.2}, utterances: [{start: 1.1, file: voice.wav}]}
)yaml");
  ASSERT_EQ(simulate(with_camera, out).code, 0);
  ASSERT_TRUE(fs::exists(out / "video.avi") && fs::exists(out / "faces.csv"));
  const fs::path audio_only = write("audio.yaml", R"yaml(scene: audio
room: {size: [5, 4, 3], t60: 0}
head: {position: [2.5, 2, 1.2]}
people:
  - {name: s, position: {azimuth: 30, distance: 1.2}, utterances: [{start: 1.1, file: voice.wav}]}
)yaml");
  write(out.filename().string() + "/notes.txt", "mine\n");
  const CliResult r = simulate(audio_only, out);
  ASSERT_EQ(r.code, 0) << show(r);
  for (const char* stale : {"video.avi", "faces.csv", "head_camera.yaml"})
    EXPECT_FALSE(fs::exists(out / stale)) << stale << " of the earlier scene would pass for this one's";
  EXPECT_TRUE(fs::exists(out / "audio.wav"));
  EXPECT_EQ(slurp(out / "notes.txt"), "mine\n") << "a file the simulator never writes is not its to remove";

  // A simulation that fails after it has written its files (here: they cannot be moved in, as the
  // output is a file) leaves no staging folder beside it for `percept train` to find.
  write("a_file", "not a folder\n");
  const CliResult failed = simulate(audio_only, dir_ / "a_file");
  EXPECT_EQ(failed.code, 1) << show(failed);
  EXPECT_THAT(failed.err, HasSubstr("cannot create the output folder")) << show(failed);
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_FALSE(entry.path().filename().string().ends_with(".part")) << entry.path() << " was left behind";
}

}  // namespace
}  // namespace percept::scene
