// sim_microphones turning with the head (issue 9): with `head_pan` connected and the head still it
// still emits exactly the samples `percept simulate` writes, and with the head turned the speaker's
// inter-channel delay is the analytic one for the new head-frame azimuth, τ = d·cos θ / c
// (conventions.md), θ = body azimuth − pan.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "percept/harness.hpp"
#include "scene/audio_file.hpp"
#include "sim/scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::SceneTest;
using test_support::show;

constexpr int kRate = 16000;

class SimMicrophonesFollow : public SceneTest {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }

  fs::path scene(const std::string& head = "{position: [2.5, 1.5, 1.2], yaw: 0}") {
    std::mt19937 rng(5);
    std::normal_distribution<float> g(0.0f, 0.2f);
    std::vector<float> x(static_cast<std::size_t>(1.5 * kRate));
    for (float& v : x) v = g(rng);
    write_wav(dir_ / "voice.wav", {x}, kRate, SampleFormat::kFloat32);
    return write("scene.yaml", R"yaml(scene: follow
seed: 3
duration: 3.0
room: {size: [5, 4, 3], t60: 0.2}
head: )yaml" + head + R"yaml(
people:
  - {name: s, position: {azimuth: 60, distance: 1.5}, utterances: [{start: 1.2, file: voice.wav}]}
noise:
  - {type: sensor, snr_db: 40}
)yaml");
  }

  // Every frame's samples, channel-planar, concatenated at hop = window (no overlap).
  static std::vector<std::vector<float>> frames_to_channels(const NodeHarness& h) {
    std::vector<std::vector<float>> out(2);
    for (const auto& p : h.outputs("frames")) {
      const auto& f = p.get<AudioFrame>();
      for (std::size_t c = 0; c < 2; ++c)
        out[c].insert(out[c].end(), f.samples.begin() + static_cast<std::ptrdiff_t>(c * f.frames()),
                      f.samples.begin() + static_cast<std::ptrdiff_t>((c + 1) * f.frames()));
    }
    return out;
  }

  // Channel 0 lags channel 1 by this many samples (cross-correlation peak, parabolic refinement).
  static double lag_samples(const std::vector<std::vector<float>>& ch, std::size_t from, std::size_t to) {
    double best = -1e30;
    int best_lag = 0;
    std::vector<double> r(21);
    for (int lag = -10; lag <= 10; ++lag) {
      double s = 0;
      for (std::size_t i = from; i < to; ++i)
        s += static_cast<double>(ch[0][i]) * ch[1][static_cast<std::size_t>(static_cast<long>(i) - lag)];
      r[static_cast<std::size_t>(lag + 10)] = s;
      if (s > best) best = s, best_lag = lag;
    }
    const std::size_t k = static_cast<std::size_t>(best_lag + 10);
    const double a = r[k - 1], b = r[k], c = r[k + 1];
    return best_lag + 0.5 * (a - c) / (a - 2 * b + c);
  }
};

TEST_F(SimMicrophonesFollow, ConnectedButStillHeadEmitsExactlyTheSimulatedSamples) {
  const fs::path s = scene();
  const auto r = percept("simulate '" + s.string() + "' --out '" + (dir_ / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << show(r);
  const MultiAudio file = read_channels(dir_ / "rec" / "audio.wav");
  NodeHarness h("sim_microphones", {{"scene", s.string()}, {"window", "512"}, {"hop", "512"}});
  h.back_edge("head_pan");
  for (int k = 0; k < 300; ++k) h.feed("head_pan", seconds_to_ns(k * 0.01), HeadCommand{});
  h.run();
  const auto ch = frames_to_channels(h);
  ASSERT_EQ(ch[0].size(), file.channels[0].size() / 512 * 512);
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t i = 0; i < ch[c].size(); ++i) ASSERT_EQ(ch[c][i], file.channels[c][i]) << "channel " << c << ", sample " << i;
}

TEST_F(SimMicrophonesFollow, HeadPanIsTheAbsolutePanSimHeadReportsNotAnOffsetToTheScenes) {
  // The scene starts the head at 30°; a head_pan of 30° (what sim_head with `initial_pan: 30`
  // reports) is the same still head, so the samples are the recording's.
  const fs::path s = scene("{position: [2.5, 1.5, 1.2], yaw: 0, pan: 30}");
  const auto r = percept("simulate '" + s.string() + "' --out '" + (dir_ / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << show(r);
  const MultiAudio file = read_channels(dir_ / "rec" / "audio.wav");
  NodeHarness h("sim_microphones", {{"scene", s.string()}, {"window", "512"}, {"hop", "512"}});
  h.back_edge("head_pan");
  h.feed("head_pan", 0, HeadCommand{30.0, 0.0, 90.0});
  h.run();
  const auto ch = frames_to_channels(h);
  ASSERT_FALSE(ch[0].empty());
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t i = 0; i < ch[c].size(); ++i) ASSERT_EQ(ch[c][i], file.channels[c][i]) << "channel " << c << ", sample " << i;
}

TEST_F(SimMicrophonesFollow, TurnedHeadHearsTheSpeakerAtBodyAzimuthMinusPan) {
  const fs::path s = scene();
  const double d = 0.135, c = 343.0;
  for (const double pan : {0.0, 30.0, -25.0}) {
    NodeHarness h("sim_microphones", {{"scene", s.string()}, {"window", "512"}, {"hop", "512"}});
    h.back_edge("head_pan");
    h.feed("head_pan", 0, HeadCommand{pan, 0.0, 90.0});  // from the second frame on; the speaker starts at 1.2 s
    h.run();
    const auto ch = frames_to_channels(h);
    const double theta = (60.0 - pan) * std::numbers::pi / 180.0;
    const double expected = d * std::cos(theta) / c * kRate;
    EXPECT_NEAR(lag_samples(ch, static_cast<std::size_t>(1.3 * kRate), static_cast<std::size_t>(2.6 * kRate)), expected, 0.25)
        << "pan " << pan << "°: head-frame azimuth " << 60.0 - pan << "°";
  }
}

}  // namespace
}  // namespace percept::scene
