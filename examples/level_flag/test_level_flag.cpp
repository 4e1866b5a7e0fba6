// The example plugin's test: the node harness feeds frames of known level and reads the flags.
#include <gtest/gtest.h>

#include <cmath>

#include "percept/harness.hpp"

namespace {

percept::AudioFrame sine_frame(double amplitude) {
  percept::AudioFrame f;
  f.channels = 1;
  f.samples.resize(1600);
  for (std::size_t i = 0; i < f.samples.size(); ++i) f.samples[i] = static_cast<float>(amplitude * std::sin(2 * M_PI * 100 * i / 16000.0));
  return f;
}

// A sine of amplitude A has RMS A/sqrt(2): A = 0.1 gives -23.0 dBFS, A = 0.01 gives -43.0 dBFS.
TEST(LevelFlag, FlagsFramesAboveTheThresholdOnly) {
  setenv("PERCEPT_PLUGIN_PATH", EXAMPLE_PLUGIN_DIR, 1);
  percept::NodeHarness h("level_flag", {{"threshold_db", "-30"}});
  h.feed("audio", 0, sine_frame(0.1));
  h.feed("audio", 100'000'000, sine_frame(0.01));
  h.run();
  auto flags = h.values<percept::Flag>("loud");
  ASSERT_EQ(flags.size(), 2u);
  EXPECT_TRUE(flags[0].value);
  EXPECT_FALSE(flags[1].value);
}

}  // namespace
