// wav_source, energy_gate and doa_histogram through the node harness with the real plugin.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <tuple>

#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using ::testing::HasSubstr;

class AudioNodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

// Writes interleaved float samples as a WAV file with libsndfile.
std::filesystem::path write_wav(const std::string& name, int channels, int rate, const std::vector<float>& interleaved,
                                int format = SF_FORMAT_FLOAT) {
  auto path = testing::fresh_temp_dir("wav") / name;
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  EXPECT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / static_cast<std::size_t>(channels)));
  sf_close(f);
  return path;
}

TEST_F(AudioNodes, WavSourceEmitsOverlappingWindowsStampedAtTheirFirstSample) {
  // Channel c of sample n holds n + 1000 c, so every value says where it came from.
  const int n = 4000;
  std::vector<float> data;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) data.push_back(static_cast<float>(i + 1000 * c) / 8192.0f);
  auto path = write_wav("ramp.wav", 2, 16000, data);
  NodeHarness h("wav_source", {{"path", path.string()}, {"window", "1024"}, {"hop", "512"}});
  h.run();
  const auto& frames = h.outputs("frames");
  // Whole windows only: starts 0, 512, ..., 2560 (2560 + 1024 = 3584 <= 4000; 3072 + 1024 > 4000).
  ASSERT_EQ(frames.size(), 6u);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k].get<AudioFrame>();
    EXPECT_EQ(frames[k].timestamp(), static_cast<Timestamp>(k) * 512 * kNanosPerSecond / 16000);
    EXPECT_EQ(f.first_sample, static_cast<std::int64_t>(k * 512));
    ASSERT_EQ(f.frames(), 1024u);
    EXPECT_FLOAT_EQ(f.channel(0)[10], static_cast<float>(k * 512 + 10) / 8192.0f);
    EXPECT_FLOAT_EQ(f.channel(1)[10], static_cast<float>(k * 512 + 10 + 1000) / 8192.0f);
  }
}

TEST_F(AudioNodes, WavSourceWithAHopLongerThanTheWindowSkipsTheSamplesBetween) {
  std::vector<float> data;
  for (int i = 0; i < 20000; ++i) data.push_back(static_cast<float>(i) / 32768.0f);
  auto path = write_wav("ramp_mono.wav", 1, 16000, data);
  NodeHarness h("wav_source", {{"path", path.string()}, {"window", "300"}, {"hop", "1000"}});
  h.run();
  const auto frames = h.values<AudioFrame>("frames");
  ASSERT_EQ(frames.size(), 20u);  // starts 0, 1000, ..., 19000 (+300 ≤ 20000)
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k].first_sample, static_cast<std::int64_t>(k * 1000));
    EXPECT_EQ(frames[k].channel(0)[0], static_cast<float>(k * 1000) / 32768.0f) << "frame " << k;
    EXPECT_EQ(frames[k].channel(0)[299], static_cast<float>(k * 1000 + 299) / 32768.0f) << "frame " << k;
  }
}

// 16-bit WAV is read as integers and converted by wav_source itself: the samples must be exactly
// libsndfile's own float conversion, for every window, hop (shorter and longer than the window) and
// channel selection, extreme values included.
TEST_F(AudioNodes, WavSourceReadsSixteenBitPcmExactlyAsLibsndfileConvertsIt) {
  const int channels = 3, n = 40000;
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> sample(-32768, 32767);
  std::vector<short> pcm(static_cast<std::size_t>(n * channels));
  for (auto& v : pcm) v = static_cast<short>(sample(rng));
  pcm[0] = -32768;
  pcm[1] = 32767;
  auto path = testing::fresh_temp_dir("pcm16") / "pcm16.wav";
  SF_INFO info{};
  info.samplerate = 16000;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* out = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(out, nullptr);
  sf_writef_short(out, pcm.data(), n);
  sf_close(out);
  SF_INFO read_info{};
  SNDFILE* in = sf_open(path.c_str(), SFM_READ, &read_info);
  ASSERT_NE(in, nullptr);
  std::vector<float> expected(pcm.size());
  ASSERT_EQ(sf_readf_float(in, expected.data(), n), n);
  sf_close(in);
  for (const auto& [window, hop, selection] : std::vector<std::tuple<int, int, std::vector<int>>>{
           {1024, 512, {0, 1, 2}}, {1000, 300, {2, 0}}, {300, 1500, {1}}, {4096, 4096, {2, 1}}}) {
    std::string list = "[";
    for (int c : selection) list += (list.size() > 1 ? ", " : "") + std::to_string(c);
    list += "]";
    NodeHarness h("wav_source",
                  {{"path", path.string()}, {"window", std::to_string(window)}, {"hop", std::to_string(hop)}, {"channels", list}});
    h.run();
    const auto frames = h.values<AudioFrame>("frames");
    ASSERT_EQ(frames.size(), static_cast<std::size_t>((n - window) / hop + 1)) << window << "/" << hop;
    for (const auto& f : frames)
      for (std::size_t c = 0; c < selection.size(); ++c) {
        const auto got = f.channel(static_cast<int>(c));
        for (std::size_t i = 0; i < got.size(); ++i) {
          const float want = expected[static_cast<std::size_t>((f.first_sample + static_cast<std::int64_t>(i)) * channels + selection[c])];
          ASSERT_EQ(std::memcmp(&got[i], &want, sizeof(float)), 0) << "frame at " << f.first_sample << " channel " << c << " sample " << i;
        }
      }
  }
}

TEST_F(AudioNodes, WavSourceSelectsAndReordersChannels) {
  std::vector<float> data;
  for (int i = 0; i < 2048; ++i) data.insert(data.end(), {0.1f, 0.2f, 0.3f});
  auto path = write_wav("three.wav", 3, 16000, data);
  NodeHarness h("wav_source", {{"path", path.string()}, {"channels", "[2, 0]"}, {"hop", "0"}});
  h.run();
  ASSERT_EQ(h.outputs("frames").size(), 2u);
  const auto& f = h.outputs("frames")[0].get<AudioFrame>();
  EXPECT_EQ(f.channels, 2);
  EXPECT_FLOAT_EQ(f.channel(0)[0], 0.3f);
  EXPECT_FLOAT_EQ(f.channel(1)[0], 0.1f);
}

TEST_F(AudioNodes, WavSourceRefusesBadFilesWithClearErrors) {
  auto dir = testing::fresh_temp_dir("bad_audio");
  std::ofstream(dir / "not_audio.wav") << "this is text, not RIFF";
  auto expect_error = [](std::map<std::string, std::string> params, const std::string& what) {
    try {
      NodeHarness(std::string("wav_source"), std::move(params)).run();
      ADD_FAILURE() << "expected an error containing: " << what;
    } catch (const RunError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  expect_error({{"path", (dir / "not_audio.wav").string()}}, "cannot read");
  expect_error({{"path", (dir / "missing.wav").string()}}, "cannot read");
  auto mono = write_wav("mono.wav", 1, 16000, std::vector<float>(3000, 0.0f));
  expect_error({{"path", mono.string()}, {"expect_channels", "2"}}, "has 1 channels, but parameter 'expect_channels' is 2");
  expect_error({{"path", mono.string()}, {"expect_rate", "48000"}}, "sampled at 16000 Hz, but parameter 'expect_rate' is 48000 Hz");
  expect_error({{"path", mono.string()}, {"window", "4096"}}, "fewer than one window of 4096");
  expect_error({{"path", mono.string()}, {"channels", "[1]"}}, "parameter 'channels' asks for channel 1");
  std::vector<float> with_nan(3000, 0.0f);
  with_nan[2000] = NAN;
  auto nan = write_wav("nan.wav", 1, 16000, with_nan);
  expect_error({{"path", nan.string()}, {"hop", "1024"}}, "non-finite sample (channel 0, sample 2000)");
}

// A bad sample fails the run only where it lies: every whole window before it has been emitted
// (libsndfile is read 16384 samples at a time, so a whole chunk was lost before).
TEST_F(AudioNodes, WavSourceEmitsEveryWindowBeforeANonFiniteSample) {
  std::vector<float> samples(30000, 0.25f);
  samples[20000] = NAN;
  auto path = write_wav("late_nan.wav", 1, 16000, samples);
  NodeHarness h(std::string("wav_source"), {{"path", path.string()}, {"window", "1024"}, {"hop", "1024"}});
  EXPECT_THROW(h.run(), RunError);
  // Windows [0, 1024), ..., [18432, 19456) end before sample 20000; [19456, 20480) holds it.
  ASSERT_EQ(h.outputs("frames").size(), 19u);
  EXPECT_EQ(h.values<AudioFrame>("frames").back().first_sample, 18432);
}

AudioFrame noise_frame(std::mt19937& rng, double sigma, std::int64_t first) {
  std::normal_distribution<float> g(0.0f, static_cast<float>(sigma));
  AudioFrame f;
  f.channels = 2;
  f.first_sample = first;
  f.samples.resize(2048);
  for (auto& s : f.samples) s = g(rng);
  return f;
}

TEST_F(AudioNodes, EnergyGateStaysClosedOnStationaryNoiseAndOpensAtOnset) {
  std::mt19937 rng(3);
  NodeHarness h("energy_gate", {{"margin_db", "10"}});
  // 3 s of noise at sigma 0.01 (-40 dB), then 1 s at sigma 0.1 (-20 dB: 20 dB above the floor).
  for (int k = 0; k < 125; ++k) {
    const Timestamp t = static_cast<Timestamp>(k) * 32'000'000;
    h.feed("frames", t, noise_frame(rng, k < 94 ? 0.01 : 0.1, k * 512));
  }
  h.run();
  const auto flags = h.values<Flag>("voice");
  ASSERT_EQ(flags.size(), 125u);
  for (int k = 0; k < 94; ++k) EXPECT_FALSE(flags[static_cast<std::size_t>(k)].value) << "window " << k;
  for (int k = 94; k < 125; ++k) EXPECT_TRUE(flags[static_cast<std::size_t>(k)].value) << "window " << k;
}

TEST_F(AudioNodes, EnergyGateWithoutCalibrationWindowsFailsClearly) {
  std::mt19937 rng(3);
  NodeHarness h("energy_gate", {{"calibration", "0.5"}});
  h.feed("frames", seconds_to_ns(2.0), noise_frame(rng, 0.01, 32000));
  EXPECT_THROW(
      {
        try {
          h.run();
        } catch (const RunError& e) {
          EXPECT_THAT(e.what(), HasSubstr("noise floor was never measured"));
          throw;
        }
      },
      RunError);
}

DirectionEstimate at_deg(double deg) {
  DirectionEstimate d;
  d.azimuth_head_deg = deg;
  d.confidence = 1;
  return d;
}

TEST_F(AudioNodes, DoaHistogramCountsGatedEstimatesPerSecondAndSaysNoEvidence) {
  NodeHarness h("doa_histogram");
  // Second 0: four windows at 95° (bin 9), two of them gated out, one at 180° (bin 17, closed edge).
  // Second 1: nothing passes the gate. Second 2: one estimate at 5° (bin 0).
  const std::vector<std::tuple<double, double, bool>> windows{{0.0, 95, true},  {0.2, 95, false}, {0.4, 95, true},  {0.6, 95, false},
                                                              {0.8, 180, true}, {1.1, 40, false}, {1.5, 40, false}, {2.5, 5, true}};
  for (const auto& [t, deg, voice] : windows) {
    h.feed("direction", seconds_to_ns(t), at_deg(deg));
    h.feed("voice", seconds_to_ns(t), Flag{voice});
  }
  h.run();
  const auto& out = h.outputs("histogram");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].timestamp(), seconds_to_ns(1.0)) << "stamped at the end of the period it covers";
  const auto& first = out[0].get<AngleHistogram>();
  EXPECT_TRUE(first.has_evidence);
  EXPECT_NEAR(first.probability[9], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(first.probability[17], 1.0 / 3.0, 1e-12);
  const auto& second = out[1].get<AngleHistogram>();
  EXPECT_FALSE(second.has_evidence);
  for (double p : second.probability) EXPECT_EQ(p, 0.0) << "no evidence is not a flat vector";
  EXPECT_EQ(out[2].timestamp(), seconds_to_ns(3.0)) << "the last, partial period is flushed at end of stream";
  EXPECT_DOUBLE_EQ(out[2].get<AngleHistogram>().probability[0], 1.0);
}

TEST_F(AudioNodes, DoaHistogramWeighsEachEstimateByItsConfidenceWhenAsked) {
  // Two weak windows at 95° (bin 9) and one confident window at 40° (bin 4). Counted, bin 9 would win
  // 2:1 (the test above counts); weighed, bin 4 holds 0.9 of the 1.3 in the period.
  NodeHarness h("doa_histogram", {{"weighting", "confidence"}});
  for (const auto& [t, deg, confidence] : std::vector<std::tuple<double, double, double>>{{0.1, 95, 0.2}, {0.3, 95, 0.2}, {0.5, 40, 0.9}}) {
    DirectionEstimate d = at_deg(deg);
    d.confidence = confidence;
    h.feed("direction", seconds_to_ns(t), d);
  }
  h.run();
  const AngleHistogram weighed = h.values<AngleHistogram>("histogram").at(0);
  EXPECT_NEAR(weighed.probability[9], 0.4 / 1.3, 1e-12);
  EXPECT_NEAR(weighed.probability[4], 0.9 / 1.3, 1e-12);
}

TEST_F(AudioNodes, DoaHistogramRefusesANonFiniteConfidenceWhenWeighingByIt) {
  NodeHarness h("doa_histogram", {{"weighting", "confidence"}});
  DirectionEstimate d = at_deg(90);
  d.confidence = std::numeric_limits<double>::quiet_NaN();
  h.feed("direction", seconds_to_ns(0.1), d);
  try {
    h.run();
    FAIL() << "a NaN confidence was accepted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("needs a finite value ≥ 0"));
  }
}

TEST_F(AudioNodes, DoaHistogramMarksOnlyTheEstimatorsRangeObserved) {
  // A pair reports [0°, 180°]; on a full-circle histogram of 10° bins, the 18 bins behind the head
  // can never hold a vote and must not read as evidence against a speaker there.
  const std::map<std::string, std::string> full_circle{
      {"bins", "36"}, {"min_deg", "-180"}, {"max_deg", "180"}, {"observed_deg", "[0, 180]"}};
  NodeHarness h("doa_histogram", full_circle);
  h.feed("direction", seconds_to_ns(0.1), at_deg(95));
  h.feed("direction", seconds_to_ns(0.2), at_deg(180));  // the range is closed: bin 35, [170°, 180°)
  h.run();
  const AngleHistogram first = h.values<AngleHistogram>("histogram").at(0);
  for (std::size_t b = 0; b < 36; ++b) EXPECT_EQ(first.observed[b] != 0, b >= 18) << "bin " << b;
  EXPECT_DOUBLE_EQ(first.probability[27], 0.5);
  EXPECT_DOUBLE_EQ(first.probability[35], 0.5);

  NodeHarness behind("doa_histogram", full_circle);
  behind.feed("direction", seconds_to_ns(0.1), at_deg(-30));
  try {
    behind.run();
    FAIL() << "an estimate outside observed_deg was counted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("outside `observed_deg` [0, 180]"));
  }
}

TEST_F(AudioNodes, DoaHistogramRefusesAnObservedRangeOutsideItsBins) {
  NodeHarness h("doa_histogram", {{"observed_deg", "[-90, -10]"}});
  h.feed("direction", seconds_to_ns(0.1), at_deg(95));
  try {
    h.run();
    FAIL() << "an observed range beside the histogram was accepted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("overlaps no bin of the histogram's [0, 180]"));
  }
}

TEST_F(AudioNodes, DoaHistogramRefusesAGapLongerThanAPeriod) {
  NodeHarness h("doa_histogram");
  h.feed("direction", seconds_to_ns(0.1), at_deg(90));
  h.feed("direction", seconds_to_ns(2.5), at_deg(90));
  EXPECT_THROW(h.run(), RunError);
}

}  // namespace
}  // namespace percept
