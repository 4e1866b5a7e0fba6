// The trained rules through the executor: bayes_av against a 3-bin example computed by hand and
// against its closed form with identity tables, smoothing of untrained rows, product_av, the
// temporal bayes_filter, and bad table files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fusion_test_support.hpp"

namespace {

using namespace percept;
using namespace percept::testing;
using ::testing::HasSubstr;

class TrainedRules : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
  void SetUp() override { dir_ = fresh_temp_dir("bayes"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// P(A|S) and P(V|S) over 3 bins of 60°, p(A) = (½, ½, 0), p(V) = (0, ¼, ¾), no smoothing:
//   q_A = ½·(0.6, 0.2, 0.1)/0.9 + ½·(0.3, 0.6, 0.3)/1.2 = (0.458333, 0.361111, 0.180556)
//   q_V = ¼·(0.1, 0.8, 0.1) + ¾·(0.1, 0.1, 0.8)         = (0.1, 0.275, 0.625)
//   p(S) = ½·(q_A + q_V)                                = (0.279167, 0.318056, 0.402778)
const std::vector<std::vector<double>> kAudio3{{0.6, 0.3, 0.1}, {0.2, 0.6, 0.2}, {0.1, 0.3, 0.6}};
const std::vector<std::vector<double>> kVision3{{0.8, 0.1, 0.1}, {0.1, 0.8, 0.1}, {0.1, 0.1, 0.8}};

TEST_F(TrainedRules, BayesAvMatchesTheHandComputedThreeBinExample) {
  const auto tables = write_tables(dir_, kAudio3, kVision3);
  const auto out =
      fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0"}}, {{histogram({0.5, 0.5, 0.0}), histogram({0.0, 0.25, 0.75})}});
  ASSERT_EQ(out.size(), 1u);
  const auto& p = out[0].posterior.probability;
  EXPECT_NEAR(p[0], 0.2791667, 1e-6);
  EXPECT_NEAR(p[1], 0.3180556, 1e-6);
  EXPECT_NEAR(p[2], 0.4027778, 1e-6);
  EXPECT_EQ(out[0].bin, 2);
  EXPECT_DOUBLE_EQ(out[0].azimuth_head_deg, 150.0);  // the last bin: no refinement
  EXPECT_NEAR(out[0].confidence, 0.4027778, 1e-6);
  EXPECT_EQ(out[0].evidence, "both");
}

TEST_F(TrainedRules, BayesAvUsesOneModalityAloneWithoutTheHalf) {
  const auto tables = write_tables(dir_, kAudio3, kVision3);
  const auto out = fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0"}},
                        {{histogram({0.5, 0.5, 0.0}), no_evidence(3)}, {no_evidence(3), histogram({0.0, 0.25, 0.75})}});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].evidence, "audio");
  EXPECT_NEAR(out[0].posterior.probability[0], 0.4583333, 1e-6);
  EXPECT_EQ(out[1].evidence, "vision");
  EXPECT_NEAR(out[1].posterior.probability[2], 0.625, 1e-12);
}

TEST_F(TrainedRules, BayesAvWithIdentityTablesIsTheAverageOfTheNormalizedHistograms) {
  const auto tables = write_tables(dir_, identity(18));
  std::vector<double> a(18), v(18);
  double sa = 0, sv = 0;
  for (int i = 0; i < 18; ++i) {
    a[static_cast<std::size_t>(i)] = 1.0 + (i * 7) % 5;  // unnormalized on purpose
    v[static_cast<std::size_t>(i)] = 0.5 + (i * 3) % 4;
    sa += a[static_cast<std::size_t>(i)];
    sv += v[static_cast<std::size_t>(i)];
  }
  const auto out = fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0"}}, {{histogram(a), histogram(v)}});
  for (std::size_t k = 0; k < 18; ++k) EXPECT_NEAR(out.at(0).posterior.probability[k], 0.5 * (a[k] / sa + v[k] / sv), 1e-12) << k;
}

TEST_F(TrainedRules, SmoothingGivesAnUntrainedRowAndAnUnseenBinFiniteFlatValues) {
  // Bin 1 never trained (zero row) and never observed (zero column); the evidence all in bin 1.
  const auto tables = write_tables(dir_, {{1, 0, 0}, {0, 0, 0}, {0, 0, 1}});
  const auto smoothed = fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0.1"}}, {{histogram({0, 1, 0}), no_evidence(3)}});
  EXPECT_NEAR(smoothed.at(0).posterior.probability[1], 13.0 / 19, 1e-12);  // see FusionSoftPosterior
  EXPECT_EQ(smoothed.at(0).bin, 1);
  const auto raw = fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0"}}, {{histogram({0, 1, 0}), no_evidence(3)}});
  for (double p : raw.at(0).posterior.probability) EXPECT_DOUBLE_EQ(p, 1.0 / 3);
}

TEST_F(TrainedRules, ProductAvIsTheNormalizedProductOfTheModalityPosteriors) {
  const auto tables = write_tables(dir_, kAudio3, kVision3);
  const auto out =
      fuse("product_av", {{"tables", tables.string()}, {"smoothing", "0"}}, {{histogram({0.5, 0.5, 0.0}), histogram({0.0, 0.25, 0.75})}});
  // (0.458333·0.1, 0.361111·0.275, 0.180556·0.625) / 0.2579861
  const auto& p = out.at(0).posterior.probability;
  EXPECT_NEAR(p[0], 0.0458333 / 0.2579861, 1e-6);
  EXPECT_NEAR(p[1], 0.0993056 / 0.2579861, 1e-6);
  EXPECT_NEAR(p[2], 0.1128472 / 0.2579861, 1e-6);
}

TEST_F(TrainedRules, BayesFilterHoldsAStandingSpeakerThroughOneAmbiguousSecond) {
  const auto tables = write_tables(dir_, identity(18));
  std::vector<double> ambiguous(18, 0.0);
  ambiguous[5] = 0.45, ambiguous[12] = 0.55;
  std::vector<std::pair<AngleHistogram, AngleHistogram>> seconds(3, {one_hot(5), no_evidence()});
  seconds.emplace_back(histogram(ambiguous), no_evidence());
  const auto filtered = fuse("bayes_filter", {{"tables", tables.string()}, {"smoothing", "0"}}, seconds);
  const auto single = fuse("bayes_av", {{"tables", tables.string()}, {"smoothing", "0"}}, seconds);
  ASSERT_EQ(filtered.size(), 4u);
  EXPECT_EQ(single[3].bin, 12);   // one second alone: the louder bin
  EXPECT_EQ(filtered[3].bin, 5);  // the belief carried from three seconds at bin 5 wins
  // A speaker who really moved is followed: three more seconds at bin 12.
  for (int i = 0; i < 3; ++i) seconds.emplace_back(one_hot(12), no_evidence());
  EXPECT_EQ(fuse("bayes_filter", {{"tables", tables.string()}, {"smoothing", "0"}}, seconds).back().bin, 12);
}

TEST_F(TrainedRules, BadTablesStopTheRunWithTheFilePosition) {
  // bayes_av on one second, with `yaml` as its tables file: the error the run stops with.
  auto run_error = [&](const std::string& file, const std::string& yaml) -> std::string {
    std::ofstream(dir_ / file) << yaml;
    NodeHarness h("bayes_av", {{"tables", (dir_ / file).string()}});
    h.feed("audio", kNanosPerSecond, histogram({1, 0}));
    try {
      h.run();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_THAT(run_error("tables.yaml", "edges_deg: [0, 90, 180]\naudio: {rows: [[1, 0], [0, -1]]}\nvision: {rows: [[1, 0], [0, 1]]}\n"),
              HasSubstr("tables.yaml:2:28: error: entry (1, 1) of the `audio` table is -1"));
  // A row is a distribution: one that sums to 2 is no likelihood table.
  EXPECT_THAT(
      run_error("unnormalized.yaml", "edges_deg: [0, 90, 180]\naudio: {rows: [[1, 0], [0, 1]]}\nvision: {rows: [[1, 1], [0, 1]]}\n"),
      HasSubstr("unnormalized.yaml:3:17: error: row 0 of the `vision` table sums to 2, not 1"));
  NodeHarness missing("product_av", {{"tables", (dir_ / "nope.yaml").string()}});
  missing.feed("audio", kNanosPerSecond, histogram({1, 0}));
  EXPECT_THROW(missing.run(), std::exception);
}

TEST_F(TrainedRules, HistogramsWithOtherBinsThanTheTablesAreAnError) {
  const auto tables = write_tables(dir_, identity(18));
  NodeHarness h("bayes_av", {{"tables", tables.string()}});
  h.feed("audio", kNanosPerSecond, histogram(std::vector<double>(36, 1.0 / 36)));
  try {
    h.run();
    FAIL() << "36-bin histograms were fused through 18-bin tables";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("likelihood tables"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 5, 10"));
  }
}

}  // namespace
