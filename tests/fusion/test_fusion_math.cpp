// The fusion family's pure functions against hand-computed values: evidence over observed bins, the
// sub-bin refinement, soft posteriors through likelihood tables with and without smoothing, the
// table file (shape and value errors at file:line:column), the motion model, training sums, period
// truth, and the recording format of FusedEstimate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "estimate.hpp"
#include "evidence.hpp"
#include "fusion_test_support.hpp"
#include "likelihood_tables.hpp"
#include "percept/serialization.hpp"
#include "period_truth.hpp"
#include "soft_posterior.hpp"
#include "table_accumulator.hpp"
#include "transition_kernel.hpp"

namespace {

using namespace percept;
using namespace percept::fusion;
using ::testing::HasSubstr;
namespace pt = percept::testing;

TEST(FusionEvidence, RenormalizesOverObservedBinsAndIgnoresMassOnUnobservedOnes) {
  // Bins 0 and 2 observed; the 0.5 on unobserved bin 1 carries no information.
  const auto e = evidence_of(pt::histogram({0.25, 0.5, 0.25}, "101"), "visual");
  ASSERT_TRUE(e);
  EXPECT_DOUBLE_EQ(e->p[0], 0.5);
  EXPECT_DOUBLE_EQ(e->p[1], 0.0);
  EXPECT_DOUBLE_EQ(e->p[2], 0.5);
}

TEST(FusionEvidence, NoEvidenceHistogramAndAllZeroObservedMassGiveNothing) {
  EXPECT_FALSE(evidence_of(pt::no_evidence(), "audio"));
  EXPECT_FALSE(evidence_of(pt::histogram({0.0, 1.0, 0.0}, "101"), "visual"));
}

TEST(FusionEvidence, CompletedGivesUnobservedBinsTheLevelOfAnAverageObservedBin) {
  // 2 of 4 bins observed, p = (0.75, 0.25) on them: observed bins scaled by 2/4, unobserved 1/4.
  const auto e = evidence_of(pt::histogram({0.75, 0.25, 0.0, 0.0}, "1100"), "visual");
  const auto c = completed(*e);
  EXPECT_DOUBLE_EQ(c[0], 0.375);
  EXPECT_DOUBLE_EQ(c[1], 0.125);
  EXPECT_DOUBLE_EQ(c[2], 0.25);
  EXPECT_DOUBLE_EQ(c[3], 0.25);
}

TEST(FusionEvidence, NegativeValuesAndDifferentEdgesAreErrors) {
  EXPECT_THROW(evidence_of(pt::histogram({0.5, -0.5, 1.0}), "audio"), std::invalid_argument);
  try {
    require_same_edges(AngleHistogram::uniform(18).edges_deg, "audio histogram", AngleHistogram::uniform(36).edges_deg, "visual histogram");
    FAIL() << "different edges were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("audio histogram"));
    EXPECT_THAT(e.what(), HasSubstr("visual histogram"));
    EXPECT_THAT(e.what(), HasSubstr("[0, 5, 10"));  // the 36-bin edges are printed
  }
}

TEST(FusionEstimate, ParabolicRefinementOfThePeak) {
  // p = 0.2, 0.6, 0.4 around bin 5 (50–60°): offset ½(0.2 − 0.4)/(0.2 − 1.2 + 0.4) = 1/6 bin.
  std::vector<double> p(18, 0.0);
  p[4] = 0.2, p[5] = 0.6, p[6] = 0.4;
  const FusedEstimate e = make_estimate(p, AngleHistogram::uniform(18).edges_deg, "audio");
  EXPECT_EQ(e.bin, 5);
  EXPECT_NEAR(e.azimuth_head_deg, 55.0 + 10.0 / 6.0, 1e-9);
  EXPECT_NEAR(e.confidence, 0.5, 1e-12);  // 0.6 / 1.2
  EXPECT_EQ(e.evidence, "audio");
  // At the last bin there is no right neighbour: the bin centre.
  std::vector<double> q(18, 0.0);
  q[16] = 0.3, q[17] = 0.7;
  EXPECT_DOUBLE_EQ(make_estimate(q, AngleHistogram::uniform(18).edges_deg, "audio").azimuth_head_deg, 175.0);
}

TEST(FusionEstimate, NoEvidenceHasNoAzimuthAndBodyFrameWraps) {
  const FusedEstimate none = make_estimate({}, AngleHistogram::uniform(18).edges_deg, "none");
  EXPECT_FALSE(none.has_estimate());
  EXPECT_EQ(none.bin, -1);
  FusedEstimate e = make_estimate(pt::one_hot(17).probability, AngleHistogram::uniform(18).edges_deg, "vision");
  e.set_head_pan(30.0);  // 175° + 30° = 205° → −155°
  ASSERT_TRUE(e.azimuth_body_deg);
  EXPECT_DOUBLE_EQ(*e.azimuth_body_deg, -155.0);
}

// A 3-state example computed by hand: P(S|E_i) is column i of the table over its sum.
TEST(FusionSoftPosterior, HandComputedThreeBinExample) {
  const Matrix table{{0.6, 0.3, 0.1}, {0.2, 0.6, 0.2}, {0.1, 0.3, 0.6}};
  const auto e = evidence_of(pt::histogram({0.5, 0.5, 0.0}), "audio");
  const auto q = soft_posterior(table, *e, 0.0);
  // ½·(0.6, 0.2, 0.1)/0.9 + ½·(0.3, 0.6, 0.3)/1.2
  EXPECT_NEAR(q[0], 0.458333333, 1e-8);
  EXPECT_NEAR(q[1], 0.361111111, 1e-8);
  EXPECT_NEAR(q[2], 0.180555556, 1e-8);
}

TEST(FusionSoftPosterior, SmoothingMakesAnUntrainedRowFlatAndAnUnseenColumnFinite) {
  // Row 1 never trained, column 1 never seen. α = 0.1: rows (1.1, .1, .1)/1.3, (1/3, 1/3, 1/3),
  // (.1, .1, 1.1)/1.3; column 1 = (1/13, 1/3, 1/13) over 19/39 = (3/19, 13/19, 3/19).
  const Matrix table{{1, 0, 0}, {0, 0, 0}, {0, 0, 1}};
  const auto e = evidence_of(pt::histogram({0.0, 1.0, 0.0}), "audio");
  const auto q = soft_posterior(table, *e, 0.1);
  EXPECT_NEAR(q[0], 3.0 / 19, 1e-12);
  EXPECT_NEAR(q[1], 13.0 / 19, 1e-12);
  EXPECT_NEAR(q[2], 3.0 / 19, 1e-12);
  // α = 0: the zero column is never divided by; it spreads evenly.
  const auto flat = soft_posterior(table, *e, 0.0);
  for (double v : flat) EXPECT_DOUBLE_EQ(v, 1.0 / 3);
}

TEST(FusionSoftPosterior, RowsAreRenormalizedOverTheObservedColumnsOnly) {
  // Row 0 puts half its mass on unobserved column 1: over the observed columns 0 and 2 it is (1, 0).
  const Matrix table{{0.5, 0.5, 0.0}, {0.0, 0.5, 0.5}, {0.0, 0.0, 1.0}};
  const auto post = state_posteriors(table, {1, 0, 1}, 0.0);
  // Column 0 over rows: (1, 0, 0); column 2: (0, 1, 1)/2.
  EXPECT_DOUBLE_EQ(post[0][0], 1.0);
  EXPECT_DOUBLE_EQ(post[2][0], 0.0);
  EXPECT_DOUBLE_EQ(post[2][1], 0.5);
  EXPECT_DOUBLE_EQ(post[2][2], 0.5);
  EXPECT_DOUBLE_EQ(post[1][0], 0.0);  // unobserved column: no row
}

class FusionTableFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = pt::fresh_temp_dir("tables"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string error_of(const std::string& yaml) {
    std::ofstream(dir_ / "t.yaml") << yaml;
    try {
      load_likelihood_tables(dir_ / "t.yaml");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(FusionTableFile, WrongNumberOfRowsIsAnErrorAtItsLine) {
  const std::string err = error_of(
      "edges_deg: [0, 60, 120, 180]\n"
      "audio:\n"
      "  rows:\n"
      "    - [1, 0, 0]\n"
      "    - [0, 1, 0]\n"
      "vision: {rows: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n");
  EXPECT_THAT(err, HasSubstr("t.yaml:4:5: error:"));  // the rows list starts at line 4, column 5
  EXPECT_THAT(err, HasSubstr("must have 3 rows"));
}

TEST_F(FusionTableFile, WrongRowLengthAndNegativeEntriesAreErrorsAtTheirPositions) {
  const std::string err = error_of(
      "edges_deg: [0, 60, 120, 180]\n"
      "audio: {rows: [[1, 0, 0], [0, 1], [0, 0, 1]]}\n"
      "vision:\n"
      "  rows:\n"
      "    - [1, 0, 0]\n"
      "    - [0, -0.5, 0]\n"
      "    - [0, 0, 1]\n");
  EXPECT_THAT(err, HasSubstr("t.yaml:2:27: error: row 1 of the `audio` table must be a list of 3 numbers, got 2"));
  EXPECT_THAT(err, HasSubstr("t.yaml:6:11: error: entry (1, 1) of the `vision` table is -0.5"));
  EXPECT_THAT(err, HasSubstr("2 errors"));
}

TEST_F(FusionTableFile, MissingTableAndBadEdgesAreErrors) {
  EXPECT_THAT(error_of("edges_deg: [0, 90, 90]\naudio: {rows: [[1]]}\nvision: {rows: [[1]]}\n"), HasSubstr("increasing edges"));
  EXPECT_THAT(error_of("edges_deg: [0, 180]\naudio: {rows: [[1]]}\n"), HasSubstr("no `vision` table"));
  EXPECT_THAT(error_of("edges_deg: [0, 180]\naudio: {rows: [[1]]}\nvision: {rows: [[1]]}\nextra: 1\n"), HasSubstr("extra"));
}

TEST_F(FusionTableFile, WrittenTablesReadBackExactly) {
  LikelihoodTables t;
  t.edges_deg = {0, 60, 120, 180};
  t.audio = {{{0.1, 0.2, 0.7}, {1.0 / 3, 1.0 / 3, 1.0 / 3}, {0, 0, 0}}, {4, 2, 0}};
  t.vision = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {1, 1, 1}};
  t.provenance = {{"dataset", "data/x"}, {"revision", "abc"}};
  t.parameters = {{"period_s", "1"}};
  std::ofstream(dir_ / "w.yaml") << format_likelihood_tables(t);
  const LikelihoodTables back = load_likelihood_tables(dir_ / "w.yaml");
  EXPECT_EQ(back.edges_deg, t.edges_deg);
  EXPECT_EQ(back.audio.rows, t.audio.rows);
  EXPECT_EQ(back.audio.samples, t.audio.samples);
  EXPECT_EQ(back.vision.rows, t.vision.rows);
  EXPECT_EQ(back.provenance, t.provenance);
  EXPECT_EQ(back.parameters, t.parameters);
}

TEST(FusionTransitionKernel, RowsSumToOneAndSpreadAsTheMotionModelSays) {
  const Matrix k = transition_kernel(18, 10.0, 1.0, 10.0, 0.0);  // σ = 1 bin
  for (const auto& row : k) {
    double s = 0;
    for (double v : row) s += v;
    EXPECT_NEAR(s, 1.0, 1e-12);
  }
  // Away from the ends, one bin over is exp(−½) of staying.
  EXPECT_NEAR(k[9][10] / k[9][9], std::exp(-0.5), 1e-12);
  const Matrix still = transition_kernel(18, 10.0, 1.0, 0.0, 0.18);  // only the jump: 0.01 per bin
  EXPECT_NEAR(still[3][3], 0.82 + 0.01, 1e-12);
  EXPECT_NEAR(still[3][4], 0.01, 1e-12);
}

TEST(FusionTableAccumulator, RowsAreMeansPerTrueBinAndContinueFromSavedTables) {
  TableAccumulator acc(3);
  acc.add(0, *evidence_of(pt::histogram({1, 0, 0}), "a"));
  acc.add(0, *evidence_of(pt::histogram({0, 1, 0}), "a"));
  acc.add(2, *evidence_of(pt::histogram({0, 0, 2}), "a"));
  const LikelihoodTable t = acc.table();
  EXPECT_EQ(t.rows[0], (std::vector<double>{0.5, 0.5, 0}));
  EXPECT_EQ(t.rows[1], (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(t.rows[2], (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(t.samples, (std::vector<std::int64_t>{2, 0, 1}));
  TableAccumulator more(3);
  more.add_table(t);
  more.add(0, *evidence_of(pt::histogram({0, 0, 1}), "a"));
  EXPECT_NEAR(more.table().rows[0][2], 1.0 / 3, 1e-15);
  EXPECT_EQ(more.table().samples[0], 3);
}

TEST(FusionPeriodTruth, MedianAzimuthAndHalfTheRowsForPresence) {
  std::vector<TruthRow> rows(4);
  const double az[] = {10, 40, 20, 30};
  for (int i = 0; i < 4; ++i) {
    rows[i].speaker_azimuth_head_deg = az[i];
    rows[i].speaking = i < 2;
    rows[i].in_view = i == 0;
    rows[i].head_pan_deg = i;
  }
  const PeriodTruth t = period_truth(rows);
  EXPECT_DOUBLE_EQ(*t.azimuth_head_deg, 25.0);  // median of 10, 20, 30, 40
  EXPECT_TRUE(t.speaking);                      // 2 of 4
  EXPECT_FALSE(t.in_view);                      // 1 of 4
  EXPECT_DOUBLE_EQ(t.pan_change_deg, 3.0);
  rows[0].speaker_azimuth_head_deg.reset();
  rows[1].speaker_azimuth_head_deg.reset();
  rows[2].speaker_azimuth_head_deg.reset();
  EXPECT_FALSE(period_truth(rows).azimuth_head_deg);  // known in 1 of 4 rows
}

TEST(FusionMessage, FusedEstimateSurvivesTheRecordingFormat) {
  FusedEstimate e = make_estimate({0.1, 0.7, 0.2}, {0, 60, 120, 180}, "both");
  e.set_head_pan(-20);
  const Packet back = deserialize("FusedEstimate", 1, 5, serialize(Packet::make(5, e)));
  const auto& b = back.get<FusedEstimate>();
  EXPECT_EQ(b.posterior.probability, e.posterior.probability);
  EXPECT_EQ(b.posterior.edges_deg, e.posterior.edges_deg);
  EXPECT_EQ(b.bin, 1);
  EXPECT_DOUBLE_EQ(b.azimuth_head_deg, e.azimuth_head_deg);
  EXPECT_EQ(b.evidence, "both");
  EXPECT_EQ(b.azimuth_body_deg, e.azimuth_body_deg);
  EXPECT_EQ(b.head_pan_deg, -20.0);
}

}  // namespace
