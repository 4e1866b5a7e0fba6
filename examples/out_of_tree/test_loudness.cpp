// The out-of-tree plugin's own test, built against the installed SDK: the node harness feeds frames
// of known level through the real executor and reads what the plugin measured.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "loudness.hpp"
#include "percept/harness.hpp"

namespace {

// 16 whole periods of a 100-Hz sine at 1.6 kHz, amplitude A.
percept::AudioFrame sine(double amplitude) {
  percept::AudioFrame f;
  f.channels = 1;
  f.samples.resize(256);
  for (std::size_t i = 0; i < f.samples.size(); ++i) f.samples[i] = static_cast<float>(amplitude * std::sin(2 * M_PI * i / 16.0));
  return f;
}

// A sine of amplitude A has RMS A/√2 and peak A: 0.1 is −23.01 dBFS (RMS and peak differ, so one
// cannot pass for the other); silence reads as the floor.
TEST(Loudness, MeasuresTheLevelAndPeakOfEachFrame) {
  setenv("PERCEPT_PLUGIN_PATH", LOUDNESS_PLUGIN_DIR, 1);
  percept::NodeHarness h("loudness", {{"floor_db", "-90"}});
  h.feed("audio", 0, sine(0.1));
  h.feed("audio", 100'000'000, sine(0.0));
  h.run();
  const auto levels = h.values<loudness::Loudness>("level");
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_NEAR(levels[0].rms_dbfs, 20 * std::log10(0.1 / std::sqrt(2.0)), 1e-4);
  EXPECT_NEAR(levels[0].peak, 0.1, 1e-6);
  EXPECT_EQ(levels[1].rms_dbfs, -90.0);
}

}  // namespace
