// Every fusion rule through the real executor on hand-made histograms. The angle conventions come
// first, with the untrained rules (a trained table would silently learn a mirrored azimuth): a
// speaker on the robot's right (0°–90°, conventions.md) must come out on the right, with the bin's
// own numbers, so a mirrored azimuth (180° − θ) fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>

#include "fusion_test_support.hpp"

namespace {

using namespace percept;
using namespace percept::testing;
using ::testing::HasSubstr;

class FusionRules : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
};

const std::vector<std::string> kUntrained{"product", "weighted_sum", "max", "audio_only", "vision_only"};

// The speaker at 25° (bin 2, 20–30°, the robot's right): both modalities agree.
TEST_F(FusionRules, UntrainedRulesKeepTheSpeakerOnTheRobotsRight) {
  std::vector<double> p(18, 0.0);
  p[1] = 0.2, p[2] = 0.6, p[3] = 0.2;  // symmetric: the refinement keeps the bin centre
  for (const auto& rule : kUntrained) {
    SCOPED_TRACE(rule);
    const auto out = fuse(rule, {}, {{histogram(p), histogram(p)}});
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].bin, 2);
    EXPECT_NEAR(out[0].azimuth_head_deg, 25.0, 1e-9);  // a mirrored estimate would read 155°
    EXPECT_EQ(out[0].evidence, rule == "audio_only" ? "audio" : rule == "vision_only" ? "vision" : "both");
    EXPECT_FALSE(out[0].azimuth_body_deg);  // no pan connected
  }
}

TEST_F(FusionRules, EstimateIsStampedAtTheHistogramsTimeWithTheSubBinRefinement) {
  std::vector<double> p(18, 0.0);
  p[14] = 0.1, p[15] = 0.6, p[16] = 0.3;  // offset ½(0.1 − 0.3)/(0.1 − 1.2 + 0.3) = 0.125 bin
  NodeHarness h("audio_only");
  h.feed("audio", 3 * kNanosPerSecond, histogram(p));
  h.run();
  ASSERT_EQ(h.outputs("estimate").size(), 1u);
  EXPECT_EQ(h.outputs("estimate")[0].timestamp(), 3 * kNanosPerSecond);
  const auto e = h.values<FusedEstimate>("estimate")[0];
  EXPECT_NEAR(e.azimuth_head_deg, 155.0 + 1.25, 1e-9);
  EXPECT_NEAR(e.confidence, 0.6, 1e-12);
}

TEST_F(FusionRules, BodyFrameIsHeadPlusPanWhenThePanIsKnown) {
  NodeHarness h("weighted_sum");
  h.feed("pan", 500'000'000, HeadCommand{30.0, 0, 90});
  h.feed("audio", kNanosPerSecond, one_hot(16));  // 165° head frame
  h.run();
  const auto e = h.values<FusedEstimate>("estimate").at(0);
  EXPECT_DOUBLE_EQ(e.azimuth_head_deg, 165.0);
  ASSERT_TRUE(e.azimuth_body_deg);
  EXPECT_DOUBLE_EQ(*e.azimuth_body_deg, -165.0);  // 195° wrapped to (−180°, 180°]
  EXPECT_EQ(e.head_pan_deg, 30.0);
}

TEST_F(FusionRules, EachModalityAloneWhenTheOtherHasNoEvidence) {
  for (const auto& rule : {"product", "weighted_sum", "max"}) {
    SCOPED_TRACE(rule);
    const auto out = fuse(rule, {}, {{one_hot(4), no_evidence()}, {no_evidence(), one_hot(12)}, {no_evidence(), no_evidence()}});
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].evidence, "audio");
    EXPECT_EQ(out[0].bin, 4);
    EXPECT_EQ(out[1].evidence, "vision");
    EXPECT_EQ(out[1].bin, 12);
    EXPECT_EQ(out[2].evidence, "none");
    EXPECT_FALSE(out[2].has_estimate());
    EXPECT_FALSE(out[2].posterior.has_evidence);
  }
}

TEST_F(FusionRules, VisionAloneWhenTheVoiceGateSaysNobodySpeaks) {
  NodeHarness h("weighted_sum", {{"audio_weight", "0.9"}});
  // Second 1: every window of [0, 1) unvoiced; second 2: voiced windows in [1, 2).
  for (int w = 0; w < 20; ++w) h.feed("voice", w * 100'000'000LL, Flag{w >= 10});
  h.feed("audio", kNanosPerSecond, one_hot(3));
  h.feed("vision", kNanosPerSecond, one_hot(9));
  h.feed("audio", 2 * kNanosPerSecond, one_hot(3));
  h.feed("vision", 2 * kNanosPerSecond, one_hot(9));
  h.run();
  const auto out = h.values<FusedEstimate>("estimate");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].evidence, "vision");
  EXPECT_EQ(out[0].bin, 9);
  EXPECT_EQ(out[1].evidence, "both");
  EXPECT_EQ(out[1].bin, 3);  // audio weighted 0.9
}

// The talker speaks in second 1 (audio at bin 3) and falls silent in seconds 2 and 3, while vision
// points at bin 9 throughout. Held for one period, second 2 still fuses the talker's audio (weighted
// 0.9, it decides); second 3 is beyond the hold and rests on vision, as every silent second does
// without it. A voice gate saying nobody speaks makes a silent second as a missing histogram does.
TEST_F(FusionRules, AudioHoldLetsTheLastVoicedSecondStandInForTheSilentOneAfterIt) {
  for (const bool gated : {false, true}) {
    SCOPED_TRACE(gated ? "silence from the voice gate" : "silence from the audio histogram");
    auto run = [&](int hold) {
      NodeHarness h("weighted_sum", {{"audio_weight", "0.9"}, {"audio_hold", std::to_string(hold)}});
      for (int second = 1; second <= 3; ++second) {
        if (gated)
          for (int w = 0; w < 10; ++w) h.feed("voice", (second - 1) * kNanosPerSecond + w * 100'000'000LL, Flag{second == 1});
        h.feed("audio", second * kNanosPerSecond, gated || second == 1 ? one_hot(3) : no_evidence());
        h.feed("vision", second * kNanosPerSecond, one_hot(9));
      }
      h.run();
      return h.values<FusedEstimate>("estimate");
    };
    const auto held = run(1), plain = run(0);
    ASSERT_EQ(held.size(), 3u);
    ASSERT_EQ(plain.size(), 3u);
    EXPECT_EQ(held[0].bin, 3);
    EXPECT_EQ(held[1].evidence, "both");
    EXPECT_EQ(held[1].bin, 3);
    EXPECT_EQ(held[2].evidence, "vision");
    EXPECT_EQ(held[2].bin, 9);
    EXPECT_EQ(plain[1].evidence, "vision");
    EXPECT_EQ(plain[1].bin, 9);
  }
}

TEST_F(FusionRules, UnobservedVisualBinsNeitherGainNorLose) {
  // The camera sees bins 6–11 and has no preference among them. Audio: 0.55 in bin 2 (outside the
  // view), 0.45 in bin 8. Treating the unseen bins as "zero visual mass" would hand bin 8 the win
  // (0.225 + 1/12 > 0.275); as no information, the audio decides: bin 2.
  std::vector<double> a(18, 0.0), v(18, 0.0);
  a[2] = 0.55, a[8] = 0.45;
  for (int i = 6; i < 12; ++i) v[static_cast<std::size_t>(i)] = 1.0 / 6;
  const std::string mask = "000000111111000000";
  for (const auto& rule : {"weighted_sum", "product", "max"}) {
    SCOPED_TRACE(rule);
    EXPECT_EQ(fuse(rule, {}, {{histogram(a), histogram(v, mask)}}).at(0).bin, 2);
  }
}

TEST_F(FusionRules, VisionOnlyUsesOnlyObservedBins) {
  std::vector<double> v(18, 0.0);
  v[2] = 0.7, v[8] = 0.3;  // bin 2 is not observed: its mass is ignored
  const auto e = fuse("vision_only", {}, {{one_hot(2), histogram(v, "000000111111000000")}}).at(0);
  EXPECT_EQ(e.bin, 8);
  EXPECT_DOUBLE_EQ(e.confidence, 1.0);
  EXPECT_EQ(e.evidence, "vision");
}

TEST_F(FusionRules, ProductOfAgreeingAndDisagreeingHistograms) {
  // floor 0: product of (0.5, 0.5, 0 …) and (0, 0.8, 0.2 …) is all in bin 1.
  std::vector<double> a(18, 0.0), v(18, 0.0);
  a[0] = 0.5, a[1] = 0.5;
  v[1] = 0.8, v[2] = 0.2;
  const auto e = fuse("product", {{"floor", "0"}}, {{histogram(a), histogram(v)}}).at(0);
  EXPECT_EQ(e.bin, 1);
  EXPECT_DOUBLE_EQ(e.confidence, 1.0);
}

TEST_F(FusionRules, MaxTakesTheSurestModality) {
  std::vector<double> a(18, 0.0), v(18, 0.0);
  a[3] = 0.4, a[4] = 0.3, a[5] = 0.3;
  v[12] = 0.9, v[13] = 0.1;
  EXPECT_EQ(fuse("max", {}, {{histogram(a), histogram(v)}}).at(0).bin, 12);
}

TEST_F(FusionRules, DifferentBinEdgesStopTheRunNamingBoth) {
  NodeHarness h("weighted_sum");
  h.feed("audio", kNanosPerSecond, one_hot(3));
  h.feed("vision", kNanosPerSecond, histogram(std::vector<double>(36, 1.0 / 36)));
  try {
    h.run();
    FAIL() << "histograms with 18 and 36 bins were fused";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("t = 1"));
    EXPECT_THAT(e.what(), HasSubstr("audio histogram has bin edges [0, 10, 20"));
    EXPECT_THAT(e.what(), HasSubstr("visual histogram has [0, 5, 10"));
  }
}

// A visual branch at `period: 0.5` beside audio at 1 s would pair up only on whole seconds.
TEST_F(FusionRules, HistogramsOfDifferentPeriodsStopTheRunNamingBoth) {
  NodeHarness h("weighted_sum");
  for (int i = 1; i <= 4; ++i) h.feed("audio", i * kNanosPerSecond, one_hot(3));
  for (int i = 1; i <= 8; ++i) h.feed("vision", i * kNanosPerSecond / 2, one_hot(3));
  try {
    h.run();
    FAIL() << "histograms of 1 s and 0.5 s were fused";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the audio histograms come every 1 s and the visual ones every 0.5 s"));
  }
}

// A camera gap skips visual periods; it is not a different period.
TEST_F(FusionRules, ASkippedVisualPeriodIsNotADifferentPeriod) {
  NodeHarness h("weighted_sum");
  for (int i = 1; i <= 5; ++i) h.feed("audio", i * kNanosPerSecond, one_hot(3));
  for (int i : {1, 2, 4, 5}) h.feed("vision", i * kNanosPerSecond, one_hot(3));
  h.run();
  EXPECT_EQ(h.outputs("estimate").size(), 5u);
}

TEST_F(FusionRules, AFusionRuleWithoutAnyHistogramInputIsAnError) {
  NodeHarness h("max");
  h.feed("voice", 0, Flag{true});
  EXPECT_THROW(h.run(), std::exception);
}

// `histogram_mix` over hand-made pairs stamped at 1, 2, ... s (a nullopt: nothing fed at that stamp).
std::vector<AngleHistogram> mix(double weight_a,
                                const std::vector<std::pair<std::optional<AngleHistogram>, std::optional<AngleHistogram>>>& seconds) {
  NodeHarness h("histogram_mix", {{"weight_a", fmt::format("{}", weight_a)}});
  for (std::size_t i = 0; i < seconds.size(); ++i) {
    const Timestamp t = static_cast<Timestamp>(i + 1) * kNanosPerSecond;
    if (seconds[i].first) h.feed("a", t, *seconds[i].first);
    if (seconds[i].second) h.feed("b", t, *seconds[i].second);
  }
  h.run();
  return h.values<AngleHistogram>("histogram");
}

TEST_F(FusionRules, HistogramMixIsTheWeightedMeanOfTwoCuesOfOneCamera) {
  // Both cues see bins 6–11. a: 0.8 in bin 7, 0.2 in bin 10; b: all in bin 10. With w = 0.25:
  // bin 7 = 0.25·0.8 = 0.2, bin 10 = 0.25·0.2 + 0.75 = 0.8; unobserved bins stay 0.
  const std::string mask = "000000111111000000";
  std::vector<double> a(18, 0.0), b(18, 0.0);
  a[7] = 0.8, a[10] = 0.2;
  b[10] = 1.0;
  const auto out = mix(0.25, {{histogram(a, mask), histogram(b, mask)}});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].has_evidence);
  EXPECT_NEAR(out[0].probability[7], 0.2, 1e-12);
  EXPECT_NEAR(out[0].probability[10], 0.8, 1e-12);
  EXPECT_EQ(out[0].probability[2], 0.0);
  EXPECT_EQ(out[0].observed, histogram(a, mask).observed);
}

TEST_F(FusionRules, HistogramMixPassesOneCueThroughWhenTheOtherHasNoEvidence) {
  // Second 1: b has no evidence (no face); second 2: nothing arrives on b; second 3: neither has any.
  const auto out = mix(0.0, {{one_hot(4), no_evidence()}, {one_hot(5), std::nullopt}, {no_evidence(), no_evidence()}});
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out[0].probability[4], 1.0);
  EXPECT_DOUBLE_EQ(out[1].probability[5], 1.0);
  EXPECT_TRUE(out[0].has_evidence && out[1].has_evidence);
  EXPECT_FALSE(out[2].has_evidence);
}

TEST_F(FusionRules, HistogramMixWithWeightZeroTakesTheSecondCueWhereItHasEvidence) {
  const auto out = mix(0.0, {{one_hot(4), one_hot(12)}});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].probability[12], 1.0);
  EXPECT_EQ(out[0].probability[4], 0.0);
}

TEST_F(FusionRules, HistogramMixOfDifferentBinsStopsTheRunNamingBoth) {
  try {
    mix(0.5, {{one_hot(3), histogram(std::vector<double>(36, 1.0 / 36))}});
    FAIL() << "histograms with 18 and 36 bins were mixed";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("t = 1"));
    EXPECT_THAT(e.what(), HasSubstr("histogram on `a` has bin edges [0, 10, 20"));
    EXPECT_THAT(e.what(), HasSubstr("histogram on `b` has [0, 5, 10"));
  }
}

}  // namespace
