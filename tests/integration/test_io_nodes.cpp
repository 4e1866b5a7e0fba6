// The generic io nodes, driven through the node harness with the real plugin library.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "percept/harness.hpp"
#include "pipeline_runner.hpp"

namespace percept {
namespace {

using ::testing::ElementsAre;

class IoNodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

TEST_F(IoNodes, ThrottleLetsThroughAtMostOnePacketPerPeriod) {
  NodeHarness h("throttle", {{"period", "0.25"}});
  for (int i = 0; i < 10; ++i) h.feed("in", seconds_to_ns(0.1 * i), Flag{i % 2 == 0});
  h.run();
  std::vector<Timestamp> times;
  for (const auto& p : h.outputs("out")) times.push_back(p.timestamp());
  // 0 passes; 0.1 and 0.2 are too close; 0.3 passes; 0.4, 0.5 too close; 0.6 passes; 0.9 passes.
  EXPECT_THAT(times, ElementsAre(0, seconds_to_ns(0.3), seconds_to_ns(0.6), seconds_to_ns(0.9)));
}

TEST_F(IoNodes, TeeSharesThePayloadWithoutCopying) {
  NodeHarness h("tee");
  Packet in = Packet::make(5, Event{"e", "payload"});
  h.feed("in", in);
  h.run();
  ASSERT_EQ(h.outputs("out").size(), 1u);
  EXPECT_EQ(h.outputs("out")[0].raw(), in.raw());
}

TEST_F(IoNodes, SyntheticSineHasTheRequestedFractionalDelayBetweenChannels) {
  const double delay = 0.000123;  // 1.968 samples at 16 kHz
  NodeHarness h("synthetic_source", {{"duration", "0.128"}, {"frequency", "250"}, {"amplitude", "1"}, {"channel_delays", "[0, 0.000123]"}});
  h.run();
  ASSERT_EQ(h.outputs("frames").size(), 2u);  // 2048 samples in frames of 1024
  const Packet& second = h.outputs("frames")[1];
  EXPECT_EQ(second.timestamp(), 64'000'000) << "stamped at its first sample, 1024 / 16000 s";
  const auto& frame = second.get<AudioFrame>();
  EXPECT_EQ(frame.first_sample, 1024);
  for (std::size_t i = 0; i < frame.frames(); i += 97) {
    const double t = static_cast<double>(1024 + i) / 16000.0;
    EXPECT_NEAR(frame.channel(0)[i], std::sin(2 * M_PI * 250 * t), 1e-6);
    EXPECT_NEAR(frame.channel(1)[i], std::sin(2 * M_PI * 250 * (t - delay)), 1e-6);
  }
}

TEST_F(IoNodes, SyntheticSourceEmitsOnlyWholeFrames) {
  // 0.1 s at 16 kHz is 1600 samples: one whole frame of 1024, and a tail an estimator could not take.
  NodeHarness h("synthetic_source", {{"duration", "0.1"}});
  h.run();
  ASSERT_EQ(h.outputs("frames").size(), 1u);
  EXPECT_EQ(h.values<AudioFrame>("frames")[0].frames(), 1024u);
  try {
    NodeHarness("synthetic_source", {{"duration", "0.05"}}).run();
    ADD_FAILURE() << "a duration shorter than one frame must fail";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("duration 0.05 s holds 800 samples at 16000 Hz, fewer than one frame of 1024"));
  }
}

TEST_F(IoNodes, HarnessRejectsParametersThatAPipelineWouldReject) {
  EXPECT_THROW(NodeHarness("throttle", {{"period", "-1"}}).run(), InvalidPipeline);
}

}  // namespace
}  // namespace percept
