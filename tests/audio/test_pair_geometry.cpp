// The microphone geometry of the pair estimators (gcc_phat, gcc_block): every pair of a larger array
// is searched as far as its own microphones are apart, and a geometry that lists the right microphone
// first mirrors the azimuth instead of reading it backwards (conventions.md: channel 0 is the left one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "audio_test_support.hpp"
#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using testing::Audio;

const std::string kArrays = std::string(PERCEPT_SOURCE_DIR) + "/config/arrays/";

class PairGeometry : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

TEST_F(PairGeometry, EveryPairOfASquareArrayIsSearchedAsFarAsItsOwnMicrophonesAllow) {
  // A square 0.1 m on a side, counter-clockwise from the front left, and a plane wave from the front
  // left along the diagonal: it reaches microphone 0 first, 1 and 3 three samples later
  // (0.1·cos 45° / c = 3.3 at 16 kHz, rounded), 2 six samples later. Pair (0, 2), the diagonal, lags
  // 6 samples, beyond the 4.7 that pair (0, 1)'s side allows, within its own 6.6.
  const auto square = testing::fresh_temp_dir("geometry") / "square_ccw.yaml";
  std::ofstream(square) << "name: square_ccw\nmicrophones:\n  - {name: front_left, position: [-0.05, 0.05, 0]}\n"
                           "  - {name: back_left, position: [-0.05, -0.05, 0]}\n  - {name: back_right, position: [0.05, -0.05, 0]}\n"
                           "  - {name: front_right, position: [0.05, 0.05, 0]}\n";
  const auto source = testing::gaussian(8192, 0.1, 3);
  Audio a;
  a.rate = 16000;
  for (int d : {0, 3, 6, 3}) a.channels.push_back(testing::delayed(source, d));
  NodeHarness h("gcc_phat", {{"geometry", square.string()}, {"interpolation", "1"}});
  testing::feed_windows(h, a, 1024, 512);
  ::testing::internal::CaptureStderr();
  h.run();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  ASSERT_FALSE(h.values<TimeDifferences>("tdoa").empty());
  const std::map<std::pair<int, int>, int> expected = {{{0, 1}, -3}, {{0, 2}, -6}, {{0, 3}, -3}, {{1, 2}, -3}, {{1, 3}, 0}, {{2, 3}, 3}};
  for (const auto& set : h.values<TimeDifferences>("tdoa"))
    for (const auto& p : set.pairs)
      EXPECT_NEAR(p.tau_s * 16000, expected.at({p.mic_a, p.mic_b}), 0.05) << "pair (" << p.mic_a << ", " << p.mic_b << ")";
  // Its pair (0, 1) runs front to back, so `direction` is not the head's azimuth: the node says so.
  EXPECT_THAT(warnings, ::testing::HasSubstr("not along the head's x axis"));
}

TEST_F(PairGeometry, AGeometryWithTheRightMicrophoneFirstMirrorsTheAzimuth) {
  const auto swapped = testing::fresh_temp_dir("geometry") / "right_first.yaml";
  std::ofstream(swapped) << "name: right_first\nmicrophones:\n  - {name: right, position: [0.0675, 0, 0]}\n"
                            "  - {name: left, position: [-0.0675, 0, 0]}\n";
  // A talker at 60° as the head's pair hears it (channel 0 left); fed with the channels swapped, as a
  // file recorded right-first would be, the geometry that says so gives 60° again.
  Audio a = testing::pair_from(testing::gaussian(8192, 0.1, 5), 60);
  std::swap(a.channels[0], a.channels[1]);
  for (const std::string type : {"gcc_phat", "gcc_block"}) {
    NodeHarness h(type, {{"geometry", swapped.string()}, {"interpolation", "16"}});
    testing::feed_windows(h, a, 1024, 512);
    ::testing::internal::CaptureStderr();
    h.run();
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << type;
    ASSERT_FALSE(h.values<DirectionEstimate>("direction").empty()) << type;
    for (const auto& d : h.values<DirectionEstimate>("direction")) EXPECT_NEAR(d.azimuth_head_deg, 60.0, 2.0) << type;
  }
}

}  // namespace
}  // namespace percept
