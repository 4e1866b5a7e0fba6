// gcc_block: cross-spectra summed over each 1-s block, one direction and one angle likelihood per
// block, stamped at the block's end like doa_histogram's periods.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "audio_test_support.hpp"
#include "percept/harness.hpp"

namespace percept {
namespace {

using testing::Audio;
using ::testing::HasSubstr;

class GccBlock : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

int argmax(const std::vector<double>& v) { return static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin()); }

TEST_F(GccBlock, OneDirectionAndOneLikelihoodPerSecondAtEveryBinCentre) {
  const auto noise = testing::gaussian(3 * 16000, 0.1, 21);
  for (int bin = 0; bin < 18; ++bin) {
    const double theta = 5.0 + 10.0 * bin;
    NodeHarness h("gcc_block");
    testing::feed_windows(h, testing::pair_from(noise, theta), 1024, 512);
    h.run();
    const auto& hist = h.outputs("histogram");
    const auto& dirs = h.outputs("direction");
    // Windows start every 32 ms up to 2.912 s: blocks end at 1, 2 and 3 s (the last one partial).
    ASSERT_EQ(hist.size(), 3u);
    ASSERT_EQ(dirs.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(hist[k].timestamp(), seconds_to_ns(1.0 + static_cast<double>(k)));
      EXPECT_EQ(dirs[k].timestamp(), hist[k].timestamp());
      const auto& p = hist[k].get<AngleHistogram>();
      EXPECT_TRUE(p.has_evidence);
      double sum = 0;
      for (double v : p.probability) sum += v;
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_EQ(argmax(p.probability), bin) << "θ = " << theta;
      const double allowed = (theta >= 35 && theta <= 145) ? 0.5 : (theta >= 15 && theta <= 165 ? 2.0 : 6.0);
      EXPECT_NEAR(dirs[k].get<DirectionEstimate>().azimuth_head_deg, theta, allowed);
    }
  }
}

TEST_F(GccBlock, PeakHistogramPutsTheWholeBlockInTheBinOfItsPeak) {
  NodeHarness h("gcc_block", {{"histogram", "peak"}});
  testing::feed_windows(h, testing::pair_from(testing::gaussian(16000, 0.1, 22), 125.0), 1024, 512);
  h.run();
  const auto hists = h.values<AngleHistogram>("histogram");
  ASSERT_EQ(hists.size(), 1u);
  for (int b = 0; b < 18; ++b) EXPECT_EQ(hists[0].probability[static_cast<std::size_t>(b)], b == 12 ? 1.0 : 0.0);
}

// Seconds 0 and 2 voiced with a source at 35°; second 1 carries a louder source at 145° but the gate
// is closed for all of it; in second 3 the gate is open only for the windows of the 35° source.
TEST_F(GccBlock, OnlyGatedWindowsCountAndAClosedBlockHasNoEvidence) {
  const auto a = testing::pair_from(testing::gaussian(4 * 16000, 0.1, 23), 35.0);
  const auto b = testing::pair_from(testing::gaussian(4 * 16000, 0.3, 24), 145.0);
  NodeHarness h("gcc_block");
  for (std::size_t start = 0; start + 1024 <= a.length(); start += 512) {
    const double t = static_cast<double>(start) / 16000;
    const bool second_one = t >= 1.0 && t < 2.0;
    const bool interfered = second_one || (t >= 3.0 && (start / 512) % 2 == 1);
    const Audio& src = interfered ? b : a;
    h.feed("frames", testing::stamp_of(start, 16000), testing::frame_of(src, start, 1024));
    h.feed("voice", testing::stamp_of(start, 16000), Flag{!interfered});
  }
  h.run();
  const auto& hist = h.outputs("histogram");
  ASSERT_EQ(hist.size(), 4u);
  EXPECT_FALSE(hist[1].get<AngleHistogram>().has_evidence);
  for (double p : hist[1].get<AngleHistogram>().probability) EXPECT_EQ(p, 0.0) << "no evidence is not a flat vector";
  const auto& dirs = h.outputs("direction");
  ASSERT_EQ(dirs.size(), 3u) << "no direction for the closed block";
  EXPECT_EQ(dirs[0].timestamp(), seconds_to_ns(1.0));
  EXPECT_EQ(dirs[1].timestamp(), seconds_to_ns(3.0));
  EXPECT_EQ(dirs[2].timestamp(), seconds_to_ns(4.0));
  for (const auto& d : dirs) EXPECT_NEAR(d.get<DirectionEstimate>().azimuth_head_deg, 35.0, 0.5);
}

// The point of summing first: at −12 dB SNR (independent noise on each microphone) per-window peaks
// scatter, while the block's summed correlation still peaks at the source.
TEST_F(GccBlock, SummingFindsASourceThatPerWindowPeaksOftenMiss) {
  const double theta = 65.0;
  Audio a = testing::pair_from(testing::gaussian(5 * 16000, 0.025, 25), theta);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto noise = testing::gaussian(a.length(), 0.1, 26 + static_cast<unsigned>(c));
    for (std::size_t n = 0; n < a.length(); ++n) a.channels[c][n] += noise[n];
  }
  NodeHarness block("gcc_block");
  testing::feed_windows(block, a, 1024, 512);
  block.run();
  NodeHarness frames("gcc_phat");
  testing::feed_windows(frames, a, 1024, 512);
  frames.run();
  std::size_t hits = 0;
  const auto per_window = frames.values<DirectionEstimate>("direction");
  for (const auto& d : per_window) hits += std::fabs(d.azimuth_head_deg - theta) < 5.0 ? 1 : 0;
  const double per_window_rate = static_cast<double>(hits) / static_cast<double>(per_window.size());
  const auto blocks = block.values<DirectionEstimate>("direction");
  ASSERT_EQ(blocks.size(), 5u);
  for (const auto& d : blocks) EXPECT_NEAR(d.azimuth_head_deg, theta, 2.0);
  for (const auto& p : block.values<AngleHistogram>("histogram")) EXPECT_EQ(argmax(p.probability), 6);
  EXPECT_LT(per_window_rate, 0.8) << "the condition should be hard for single windows";
  RecordProperty("per_window_within_5deg", std::to_string(per_window_rate));
}

TEST_F(GccBlock, BinsOutsideWhatAPairCanSeeAreUnobserved) {
  NodeHarness h("gcc_block", {{"min_deg", "-90"}, {"max_deg", "270"}, {"bins", "36"}});
  testing::feed_windows(h, testing::pair_from(testing::gaussian(16000, 0.1, 27), 95.0), 1024, 512);
  h.run();
  const auto hist = h.values<AngleHistogram>("histogram").at(0);
  for (int b = 0; b < 36; ++b) {
    const bool seen = b >= 9 && b < 27;  // bins covering 0°–180°
    EXPECT_EQ(hist.observed[static_cast<std::size_t>(b)], seen ? 1 : 0) << "bin " << b;
    if (!seen) {
      EXPECT_EQ(hist.probability[static_cast<std::size_t>(b)], 0.0);
    }
  }
  EXPECT_EQ(argmax(hist.probability), 18);  // 90°–100°
}

TEST_F(GccBlock, BadInputIsAClearError) {
  auto expect_error = [](NodeHarness h, const std::string& what) {
    try {
      h.run();
      ADD_FAILURE() << "expected: " << what;
    } catch (const RunError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  const auto a = testing::pair_from(testing::gaussian(4096, 0.1, 28), 90);
  {
    NodeHarness h("gcc_block");
    AudioFrame mono;
    mono.channels = 1;
    mono.samples.assign(1024, 0.1f);
    h.feed("frames", 0, mono);
    expect_error(std::move(h), "needs at least 2 channels, got 1");
  }
  {
    NodeHarness h("gcc_block");
    h.feed("frames", 0, testing::frame_of(a, 0, 1024));
    AudioFrame other = testing::frame_of(a, 512, 1024);
    other.sample_rate = 48000;
    h.feed("frames", testing::stamp_of(512, 16000), other);
    expect_error(std::move(h), "sampled at 48000 Hz, the stream's first frame at 16000 Hz");
  }
  EXPECT_THROW(NodeHarness("gcc_block", {{"mic_distance", "0"}}).run(), InvalidPipeline);
}

}  // namespace
}  // namespace percept
