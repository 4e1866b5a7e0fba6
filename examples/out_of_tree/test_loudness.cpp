// The out-of-tree plugin's own test, built against the installed SDK: the node harness feeds frames
// of known level through the real executor and reads what the plugin measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "loudness.hpp"
#include "percept/harness.hpp"

namespace {

percept::AudioFrame square_wave(float amplitude) {
  percept::AudioFrame f;
  f.channels = 1;
  f.samples.resize(1600);
  for (std::size_t i = 0; i < f.samples.size(); ++i) f.samples[i] = (i / 40) % 2 == 0 ? amplitude : -amplitude;
  return f;
}

// A square wave of amplitude A has RMS A and peak A: 0.1 is −20 dBFS; silence reads as the floor.
TEST(Loudness, MeasuresTheLevelAndPeakOfEachFrame) {
  setenv("PERCEPT_PLUGIN_PATH", LOUDNESS_PLUGIN_DIR, 1);
  percept::NodeHarness h("loudness", {{"floor_db", "-90"}});
  h.feed("audio", 0, square_wave(0.1f));
  h.feed("audio", 100'000'000, square_wave(0.0f));
  h.run();
  const auto levels = h.values<loudness::Loudness>("level");
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_NEAR(levels[0].rms_dbfs, -20.0, 1e-5);
  EXPECT_NEAR(levels[0].peak, 0.1, 1e-7);
  EXPECT_EQ(levels[1].rms_dbfs, -90.0);
}

}  // namespace
