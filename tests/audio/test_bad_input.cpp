// Bad input across the audio nodes (issue 5): mono where two channels are needed, frames whose sample
// rate differs from the stream's first, NaN and Inf samples, truncated and non-audio files, a window
// larger than the file, a microphone distance of zero. Each is a clear error naming what is wrong,
// or a documented behaviour pinned here; none crashes. (Errors the per-node suites already pin —
// wav_source's channel and rate expectations, gcc_block's, srp_phat's geometry — are not repeated.)
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "audio_test_support.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using testing::Audio;
using ::testing::HasSubstr;

const std::string kHead = std::string(PERCEPT_SOURCE_DIR) + "/config/arrays/robot_head.yaml";

class BadAudioInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

void expect_run_error(NodeHarness& h, const std::string& what) {
  try {
    h.run();
    ADD_FAILURE() << "expected an error containing: " << what;
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

const Audio& pair() {
  static const Audio a = testing::pair_from(testing::gaussian(8192, 0.1, 41), 70);
  return a;
}

// Every estimator refuses a frame whose rate differs from the first frame's, naming both rates.
TEST_F(BadAudioInput, FramesWhoseRateDiffersFromTheFirstAreRefusedByEveryEstimator) {
  for (const std::string type : {"gcc_phat", "gcc_block", "srp_phat"}) {
    SCOPED_TRACE(type);
    NodeHarness h(type,
                  type == "srp_phat" ? std::map<std::string, std::string>{{"geometry", kHead}} : std::map<std::string, std::string>{});
    h.feed("frames", 0, testing::frame_of(pair(), 0, 1024));
    AudioFrame other = testing::frame_of(pair(), 512, 1024);
    other.sample_rate = 44100;
    h.feed("frames", testing::stamp_of(512, 16000), other);
    expect_run_error(h, "is sampled at 44100 Hz, the stream's first frame at 16000 Hz");
  }
}

TEST_F(BadAudioInput, FramesThatChangeLengthAreRefused) {
  NodeHarness h("gcc_phat");
  h.feed("frames", 0, testing::frame_of(pair(), 0, 1024));
  h.feed("frames", testing::stamp_of(512, 16000), testing::frame_of(pair(), 512, 512));
  expect_run_error(h, "has 2 channels × 512 samples, the stream's first frame 2 × 1024");
}

// NaN or Inf in a frame (from any source: a device in float format, another plugin) stops the node
// that sees it, naming channel and sample, instead of turning into a NaN azimuth or a dead gate.
TEST_F(BadAudioInput, NonFiniteSamplesAreRefusedByEveryNodeThatReadsSamples) {
  for (const float bad : {NAN, INFINITY, -INFINITY}) {
    for (const std::string type : {"gcc_phat", "gcc_block", "srp_phat", "energy_gate"}) {
      SCOPED_TRACE(type);
      NodeHarness h(type,
                    type == "srp_phat" ? std::map<std::string, std::string>{{"geometry", kHead}} : std::map<std::string, std::string>{});
      h.feed("frames", 0, testing::frame_of(pair(), 0, 1024));
      AudioFrame f = testing::frame_of(pair(), 512, 1024);
      f.channel(1)[10] = bad;
      h.feed("frames", testing::stamp_of(512, 16000), f);
      expect_run_error(h, fmt::format("non-finite sample ({}) in channel 1 at sample 522", bad));
    }
  }
}

TEST_F(BadAudioInput, ANonFiniteAzimuthIsRefusedByTheHistogram) {
  NodeHarness h("doa_histogram");
  DirectionEstimate d;
  d.azimuth_head_deg = NAN;
  h.feed("direction", seconds_to_ns(0.5), d);
  expect_run_error(h, "the direction estimate at t = 0.5 s has a non-finite azimuth");
}

// The period a failure cuts short is not emitted: its histogram would look like a whole second's.
TEST_F(BadAudioInput, APeriodCutShortByAFailureIsNotEmitted) {
  NodeHarness h("doa_histogram");
  DirectionEstimate d;
  d.azimuth_head_deg = 40;
  h.feed("direction", seconds_to_ns(0.5), d);
  h.feed("direction", seconds_to_ns(1.2), d);
  d.azimuth_head_deg = NAN;
  h.feed("direction", seconds_to_ns(1.5), d);
  expect_run_error(h, "non-finite azimuth");
  const auto histograms = h.outputs("histogram");
  ASSERT_EQ(histograms.size(), 1u);  // [0, 1) only; [1, 2) saw 1.2 s but not its end
  EXPECT_EQ(histograms.front().timestamp(), kNanosPerSecond);
}

TEST_F(BadAudioInput, InfinityInAFileIsRefusedLikeNan) {
  Audio a;
  a.channels.assign(2, std::vector<float>(3000, 0.0f));
  a.channels[1][2500] = INFINITY;
  auto path = testing::fresh_temp_dir("inf") / "inf.wav";
  testing::write_wav(path, a, false);
  NodeHarness h("wav_source", {{"path", path.string()}});
  expect_run_error(h, "non-finite sample (channel 1, sample 2500)");
}

std::string file_bytes(const std::filesystem::path& p) { return testing::read_file(p); }

// A WAV file cut short inside its data (an interrupted copy or recording): libsndfile reads the
// samples that are there, and wav_source emits the whole windows they hold, exact, then ends.
TEST_F(BadAudioInput, AFileCutInsideItsDataGivesTheWholeWindowsItHolds) {
  const auto dir = testing::fresh_temp_dir("truncated");
  Audio ramp;
  ramp.channels.assign(2, std::vector<float>(3000));
  for (std::size_t n = 0; n < 3000; ++n) ramp.channels[0][n] = static_cast<float>(n) / 32768.0f, ramp.channels[1][n] = -ramp.channels[0][n];
  testing::write_wav(dir / "full.wav", ramp);
  const std::string bytes = file_bytes(dir / "full.wav");
  const std::size_t header = bytes.size() - 3000 * 4;
  std::ofstream(dir / "cut.wav", std::ios::binary) << bytes.substr(0, header + 2000 * 4 + 3);  // 2000 frames and 3 bytes
  NodeHarness h("wav_source", {{"path", (dir / "cut.wav").string()}});
  ::testing::internal::CaptureStderr();
  h.run();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(warnings, HasSubstr("is cut short: its header declares 12000 bytes of samples, the file holds 8003"));
  const auto frames = h.values<AudioFrame>("frames");
  ASSERT_EQ(frames.size(), 2u);  // windows at 0 and 512 end by 2000; the one at 1024 does not
  NodeHarness whole("wav_source", {{"path", (dir / "full.wav").string()}});
  ::testing::internal::CaptureStderr();
  whole.run();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "an intact file is not cut short";
  EXPECT_EQ(frames[1].channel(0)[1023], 1535.0f / 32768.0f);
  EXPECT_EQ(frames[1].channel(1)[1023], -1535.0f / 32768.0f);
}

TEST_F(BadAudioInput, AFileCutInsideItsHeaderOrEmptyIsNotAudio) {
  const auto dir = testing::fresh_temp_dir("truncated_header");
  testing::write_wav(dir / "full.wav", pair());
  std::ofstream(dir / "cut.wav", std::ios::binary) << file_bytes(dir / "full.wav").substr(0, 20);
  std::ofstream(dir / "empty.wav", std::ios::binary);
  std::ofstream(dir / "image.wav", std::ios::binary) << "\x89PNG\r\n\x1a\n" << std::string(200, '\0');
  for (const std::string name : {"cut.wav", "image.wav"}) {
    NodeHarness h("wav_source", {{"path", (dir / name).string()}});
    expect_run_error(h, "cannot read '" + (dir / name).string() + "' as audio");
  }
  NodeHarness h("wav_source", {{"path", (dir / "empty.wav").string()}});
  expect_run_error(h, "'" + (dir / "empty.wav").string() + "' is empty (0 bytes): parameter 'path' must name an audio file");
}

TEST_F(BadAudioInput, AWindowLargerThanTheFileIsRefusedBeforeAnyFrame) {
  auto path = testing::fresh_temp_dir("short") / "short.wav";
  Audio a;
  a.channels.assign(2, std::vector<float>(800, 0.01f));
  testing::write_wav(path, a);
  NodeHarness h("wav_source", {{"path", path.string()}});
  expect_run_error(h, "has 800 samples per channel, fewer than one window of 1024");
}

TEST_F(BadAudioInput, AMonoFileWhereTwoChannelsAreNeededFailsAtTheEstimator) {
  // Without expect_channels (the pipeline sets it), the estimator names the problem.
  auto path = testing::fresh_temp_dir("mono") / "mono.wav";
  Audio a;
  a.channels = {testing::gaussian(4096, 0.1, 42)};
  testing::write_wav(path, a);
  auto check = [&](const std::string& estimator, const std::string& what) {
    try {
      testing::run_yaml(fmt::format(R"(pipeline: mono
nodes:
  mic: {{type: wav_source, params: {{path: "{}"}}}}
  doa: {{type: {}, inputs: {{frames: mic.frames}}{}}}
)",
                                    path.string(), estimator, estimator == "srp_phat" ? ", params: {geometry: \"" + kHead + "\"}" : ""));
      ADD_FAILURE() << estimator << ": a mono file must fail";
    } catch (const RunError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what)) << estimator;
    }
  };
  check("gcc_phat", "needs at least 2 channels, got 1");
  check("gcc_block", "needs at least 2 channels, got 1");
  check("srp_phat", "frames have 1 channels, the geometry 'robot_head' has 2 microphones");
}

TEST_F(BadAudioInput, AWindowTooShortForTheLagRangeIsRefused) {
  // The head's pair reaches ±6.3 samples at 16 kHz; a 8-sample window cannot hold that search.
  for (const std::string type : {"gcc_phat", "gcc_block"}) {
    NodeHarness h(type);
    testing::feed_windows(h, pair(), 8, 8);
    expect_run_error(h, "a window of 8 samples cannot hold lags of ±6.3 samples");
  }
}

TEST_F(BadAudioInput, ABandWithoutFrequencyBinsNamesItsLimits) {
  NodeHarness h("gcc_phat", {{"min_freq", "9000"}});
  testing::feed_windows(h, pair(), 1024, 512);
  expect_run_error(h, "the band min_freq 9000 Hz to max_freq (Nyquist) Hz holds no frequency bin");
}

TEST_F(BadAudioInput, AChannelSelectedTwiceIsRefused) {
  auto path = testing::fresh_temp_dir("twice") / "pair.wav";
  testing::write_wav(path, pair());
  NodeHarness h("wav_source", {{"path", path.string()}, {"channels", "[0, 0]"}});
  expect_run_error(h, "parameter 'channels' names channel 0 twice");
}

TEST_F(BadAudioInput, AZeroMicrophoneDistanceIsRefusedBeforeRunning) {
  for (const std::string type : {"gcc_phat", "gcc_block"}) {
    try {
      NodeHarness(type, {{"mic_distance", "0"}}).run();
      ADD_FAILURE() << type;
    } catch (const InvalidPipeline& e) {
      EXPECT_THAT(e.what(), HasSubstr("mic_distance")) << type;
    }
  }
}

}  // namespace
}  // namespace percept
