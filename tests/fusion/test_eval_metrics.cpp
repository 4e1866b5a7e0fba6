// `percept eval`'s metrics on a hand-made run against a hand-made truth, the bad-input errors of its
// files, and the paired bootstrap of `percept compare` on cases whose answer is known.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "compare_bootstrap.hpp"
#include "csv_cells.hpp"
#include "eval_metrics.hpp"
#include "percept/text_quoting.hpp"
#include "pipeline_runner.hpp"

namespace {

using namespace percept;
using namespace percept::cli;
using ::testing::HasSubstr;

constexpr const char* kTruthHeader =
    "t,speaker_azimuth_head_deg,speaker_elevation_head_deg,speaker_azimuth_body_deg,speaking,in_view,head_pan_deg\n";

class EvalMetrics : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = percept::testing::fresh_temp_dir("eval"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  // 10 truth rows per second for `seconds` seconds; speaking and azimuth per second.
  // in_view per second, or unknown when empty.
  void write_truth(const std::vector<double>& azimuth, const std::vector<int>& speaking, const std::vector<int>& in_view = {}) {
    std::ofstream f(dir_ / "truth.csv");
    f << kTruthHeader;
    for (std::size_t s = 0; s < azimuth.size(); ++s)
      for (int i = 0; i < 10; ++i)
        f << fmt::format("{}.{},{},0,{},{},{},0\n", s, i, azimuth[s], azimuth[s], speaking[s],
                         in_view.empty() ? "" : std::to_string(in_view[s]));
  }
  std::filesystem::path write_estimates(const std::string& rows) {
    std::ofstream(dir_ / "estimates.csv") << "t,azimuth_head_deg,azimuth_body_deg,confidence,evidence\n" << rows;
    return dir_ / "estimates.csv";
  }
  std::filesystem::path dir_;
};

TEST_F(EvalMetrics, HandMadeRunAgainstHandMadeTruth) {
  // Seconds [0,1) … [4,5): truth 45°, 45°, 95°, 95° (speaking), then silence.
  write_truth({45, 45, 95, 95, 95}, {1, 1, 1, 1, 0});
  // Estimates at the ends of the periods: 47° (err 2, same bin), 58° (err 13, other bin), none in
  // [2,3), 91° (err 4, bin 9 = truth bin 9), and one in the silent second (a false estimate).
  const auto est = write_estimates("1,47,,0.9,audio\n2,58,,0.5,audio\n3,,,0,none\n4,91,,0.8,both\n5,30,,0.3,audio\n");
  const auto periods = score_run(read_estimates_csv(est), dir_ / "truth.csv");
  ASSERT_EQ(periods.size(), 5u);
  const Metrics m = summarize(periods);
  EXPECT_EQ(m.periods, 4);
  EXPECT_EQ(m.estimated, 3);
  EXPECT_DOUBLE_EQ(m.mae_deg(), (2.0 + 13.0 + 4.0) / 3);
  EXPECT_DOUBLE_EQ(m.accuracy_10(), 2.0 / 4);       // 47 and 91; the miss counts against
  EXPECT_DOUBLE_EQ(m.bin_accuracy(), 2.0 / 4);      // 47 in bin 4 like 45; 58 in bin 5; 91 in bin 9 like 95
  EXPECT_DOUBLE_EQ(m.one_bin_accuracy(), 3.0 / 4);  // 58 is in the neighbour of 45's bin
  EXPECT_DOUBLE_EQ(m.estimated_fraction(), 3.0 / 4);
  EXPECT_EQ(m.false_estimates, 1);
}

TEST_F(EvalMetrics, TheScoredSecondsCanBeThoseInViewOrThoseSpeaking) {
  // Five seconds at 95°: speaking in the first three, in view in the last three.
  write_truth({95, 95, 95, 95, 95}, {1, 1, 1, 0, 0}, {0, 0, 1, 1, 1});
  const auto est = read_estimates_csv(write_estimates("1,95,,1,audio\n2,95,,1,audio\n3,95,,1,both\n4,60,,1,vision\n5,,,0,none\n"));
  const Metrics present = summarize(score_run(est, dir_ / "truth.csv"));
  const Metrics in_view = summarize(score_run(est, dir_ / "truth.csv", kNanosPerSecond, ScoredSeconds::kInView));
  const Metrics speaking = summarize(score_run(est, dir_ / "truth.csv", kNanosPerSecond, ScoredSeconds::kSpeaking));
  EXPECT_EQ(present.periods, 5);
  EXPECT_EQ(in_view.periods, 3);
  EXPECT_DOUBLE_EQ(in_view.one_bin_accuracy(), 1.0 / 3);  // 95 right, 60 three bins off, then none
  EXPECT_EQ(in_view.false_estimates, 0);  // the first two seconds are not in view, but the speaker talks: not scored, not false
  EXPECT_EQ(speaking.periods, 3);
  EXPECT_DOUBLE_EQ(speaking.accuracy_10(), 1.0);
  EXPECT_EQ(speaking.false_estimates, 0);  // the fourth second's speaker is silent but in view
  // A second whose azimuth the truth does not know is not scored at all, and its estimate is not false.
  std::ofstream(dir_ / "truth.csv") << kTruthHeader << "0,,,,1,1,0\n0.5,,,,1,1,0\n";
  const Metrics unknown = summarize(score_run(read_estimates_csv(write_estimates("1,95,,1,audio\n")), dir_ / "truth.csv"));
  EXPECT_EQ(unknown.periods, 0);
  EXPECT_EQ(unknown.false_estimates, 0);
  EXPECT_EQ(parse_scored_seconds("in_view"), ScoredSeconds::kInView);
  EXPECT_THROW(parse_scored_seconds("inview"), std::invalid_argument);
}

TEST_F(EvalMetrics, TruthWithMissingColumnsOrTimesOutOfOrderIsAClearError) {
  write_estimates("1,47,,0.9,audio\n");
  std::ofstream(dir_ / "truth.csv") << "t,speaker_azimuth_head_deg,speaking\n0,45,1\n";
  try {
    score_run(read_estimates_csv(dir_ / "estimates.csv"), dir_ / "truth.csv");
    FAIL() << "a truth file without in_view was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("truth.csv:1:"));
    EXPECT_THAT(e.what(), HasSubstr("in_view"));
  }
  std::ofstream(dir_ / "truth.csv") << kTruthHeader << "0.5,45,0,45,1,,0\n0.2,45,0,45,1,,0\n";
  try {
    score_run(read_estimates_csv(dir_ / "estimates.csv"), dir_ / "truth.csv");
    FAIL() << "times out of order were accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("truth.csv:3:1"));
    EXPECT_THAT(e.what(), HasSubstr("increase"));
  }
}

TEST_F(EvalMetrics, TruthWithoutRowsTwoEstimatesAtOneTimeAndAzimuthsOutsideTheHeadFrameAreErrors) {
  auto error_of = [&] {
    try {
      score_run(read_estimates_csv(dir_ / "estimates.csv"), dir_ / "truth.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  write_estimates("1,47,,0.9,audio\n");
  std::ofstream(dir_ / "truth.csv") << kTruthHeader;
  EXPECT_THAT(error_of(), HasSubstr("truth.csv: the truth has a header and no rows"));
  std::ofstream(dir_ / "truth.csv") << kTruthHeader << "0.5,45,0,45,1,,0\n";
  write_estimates("1,47,,0.9,audio\n1,48,,0.9,audio\n");
  EXPECT_THAT(error_of(), HasSubstr("estimates.csv:3:1: two estimates at t = 1 s"));
  write_estimates("1,99999,,0.9,audio\n");
  EXPECT_THAT(error_of(), HasSubstr("estimates.csv:2:3: azimuth_head_deg must lie in the head frame's 0-180 deg"));
}

// A run made every 0.5 s scored per 1 s would score only every second estimate: an error that names
// the period that fits, and that period scores them all.
TEST_F(EvalMetrics, EstimatesCloserThanThePeriodAreAnErrorThatNamesThePeriodThatFits) {
  write_truth({45, 95}, {1, 1});
  const auto est = read_estimates_csv(write_estimates("0.5,44,,0.9,audio\n1,46,,0.9,audio\n1.5,94,,0.9,audio\n2,96,,0.9,audio\n"));
  try {
    score_run(est, dir_ / "truth.csv", kNanosPerSecond, ScoredSeconds::kPresent, dir_ / "run" / "estimates.csv");
    ADD_FAILURE() << "estimates every 0.5 s were scored per 1 s";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "run" / "estimates.csv").string() + ": 2 estimate(s) share a 1 s period with a later one"));
    EXPECT_THAT(e.what(), HasSubstr("score it with --period 0.5"));
  }
  const auto periods = score_run(est, dir_ / "truth.csv", kNanosPerSecond / 2);
  ASSERT_EQ(periods.size(), 4u);
  const Metrics m = summarize(periods);
  EXPECT_EQ(m.estimated, 4);
  EXPECT_DOUBLE_EQ(m.accuracy_10(), 1.0);
}

TEST_F(EvalMetrics, RowsFartherApartThanThePeriodAreAnErrorThatNamesThePeriodThatFits) {
  // A run with a 1-s period scored per 0.5 s would miss every other period; a row without an
  // estimate still marks its period, so a run with gaps in its estimates is not mistaken for one.
  write_truth({45, 45, 95, 95}, {1, 1, 1, 1});
  const auto every_second = read_estimates_csv(write_estimates("1,44,,0.9,audio\n2,,,0,none\n3,94,,0.9,audio\n4,96,,0.9,audio\n"));
  try {
    score_run(every_second, dir_ / "truth.csv", kNanosPerSecond / 2, ScoredSeconds::kPresent, dir_ / "run" / "estimates.csv");
    ADD_FAILURE() << "rows every 1 s were scored per 0.5 s";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "run" / "estimates.csv").string() + ": the rows lie 1 s apart or a multiple of it"));
    EXPECT_THAT(e.what(), HasSubstr("score the run with --period 1"));
  }
  const Metrics m = summarize(score_run(every_second, dir_ / "truth.csv"));
  EXPECT_EQ(m.periods, 4);
  EXPECT_EQ(m.estimated, 3);
  // A rule that writes rows only where it has evidence leaves uneven gaps, 2 s and 3 s: scored as they are.
  write_truth({45, 45, 95, 95, 95, 95, 95}, {1, 1, 1, 1, 1, 1, 1});
  const auto sparse = read_estimates_csv(write_estimates("1,44,,0.9,audio\n3,94,,0.9,audio\n6,96,,0.9,audio\n"));
  const Metrics s = summarize(score_run(sparse, dir_ / "truth.csv"));
  EXPECT_EQ(s.periods, 7);
  EXPECT_EQ(s.estimated, 3);
  // A 2-s run with a row missing (gaps of 2 s and 4 s) is still a 2-s run.
  EXPECT_THROW(score_run(read_estimates_csv(write_estimates("2,44,,0.9,audio\n4,94,,0.9,audio\n8,96,,0.9,audio\n")), dir_ / "truth.csv"),
               std::runtime_error);
}

TEST_F(EvalMetrics, EstimatesWithoutRequiredColumnsOrWithBadCellsAreErrors) {
  std::ofstream(dir_ / "estimates.csv") << "t,azimuth\n1,40\n";
  EXPECT_THROW(
      {
        try {
          read_estimates_csv(dir_ / "estimates.csv");
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("estimates.csv:1:1: the estimates file has no `azimuth_head_deg` column"));
          throw;
        }
      },
      std::runtime_error);
  write_estimates("1,forty,,0.5,audio\n");
  EXPECT_THROW(
      {
        try {
          read_estimates_csv(dir_ / "estimates.csv");
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("estimates.csv:2:3: azimuth_head_deg must be a number, got 'forty'"));
          throw;
        }
      },
      std::runtime_error);
}

TEST_F(EvalMetrics, ARowCutShortOrABinOutsideTheHistogramIsAnError) {
  auto error_of = [&](const std::string& header_and_rows) {
    std::ofstream(dir_ / "estimates.csv") << header_and_rows;
    try {
      read_estimates_csv(dir_ / "estimates.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "t,azimuth_head_deg,azimuth_body_deg,confidence,evidence\n";
  EXPECT_THAT(error_of(header + "1,40,,0.5,audio\n2,41,,0.5,au"),
              HasSubstr("estimates.csv:3:11: evidence must be audio, vision, both or none, got 'au'"));
  EXPECT_THAT(error_of("t,azimuth_head_deg,azimuth_body_deg,confidence,evidence,bin\n1,40,,0.5,audio,99\n"),
              HasSubstr("estimates.csv:2:17: bin must be a whole number from -1 to 17, got '99'"));
  // A byte-order mark before the header is not part of the first column's name.
  EXPECT_EQ(error_of("\xEF\xBB\xBF" + header + "1,40,,0.5,audio\n"), "no error");
}

TEST_F(EvalMetrics, ConditionLabelsComeFromConditionsJson) {
  std::ofstream(dir_ / "conditions.json")
      << R"({"scene": "x", "snr_db": 0, "conditions": {"lighting": "night", "split": "test"}, "noise": []})";
  EXPECT_EQ(condition_labels(dir_), (std::vector<std::string>{"all", "lighting=night"}));  // the split is the folder
  std::ofstream(dir_ / "conditions.json") << "{\"conditions\": ";
  EXPECT_THROW(condition_labels(dir_), std::runtime_error);
  std::ofstream(dir_ / "conditions.json") << R"({"scene": "x"})";
  EXPECT_EQ(condition_labels(dir_), std::vector<std::string>{"all"});
  auto error_of = [&](const std::string& json) {
    std::ofstream(dir_ / "conditions.json") << json;
    try {
      condition_labels(dir_);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("[1, 2, 3]"), HasSubstr("conditions.json: expected an object"));
  EXPECT_THAT(error_of(R"({"conditions": "day"})"), HasSubstr("conditions.json: expected an object"));
  EXPECT_THAT(error_of(R"({"conditions": {"lighting": ["day", "night"]}})"), HasSubstr("'lighting' holds a list or an object"));
  EXPECT_THAT(error_of(R"({"conditions": {"a": "b", "a": "c"}})"), HasSubstr("the condition 'a' is given twice"));
}

// A deterministic pipeline run with two seed offsets gives each second twice. Pooled per second,
// the copies change no ratio, so the paired bootstrap gives the interval of one draw, not a narrower
// one (pooling the copies as more seconds would shrink it by about √2).
TEST(PairedBootstrap, CopiesOfOneDrawGiveTheIntervalOfOneDraw) {
  std::vector<ScoredPeriod> a, b;
  for (int k = 0; k < 12; ++k) {
    ScoredPeriod p;
    p.present = true;
    p.truth_deg = 90;
    p.truth_bin = 9;
    p.estimate_deg = k % 3 ? 90.0 : 130.0;  // a right in 8 of 12
    p.estimate_bin = k % 3 ? 9 : 13;
    a.push_back(p);
    p.estimate_deg = k % 4 ? 90.0 : 130.0;  // b right in 9 of 12
    p.estimate_bin = k % 4 ? 9 : 13;
    b.push_back(p);
  }
  auto interval = [](const std::vector<Metrics>& ua, const std::vector<Metrics>& ub) {
    std::vector<PairedUnit> units;
    for (std::size_t k = 0; k < ua.size(); ++k)
      units.push_back({double(ua[k].within_10), double(ua[k].periods), double(ub[k].within_10), double(ub[k].periods)});
    return paired_bootstrap(units, 2000, 5);
  };
  const auto one = interval(periods_over_draws({&a}), periods_over_draws({&b}));
  const auto two_a = periods_over_draws({&a, &a}), two_b = periods_over_draws({&b, &b});
  ASSERT_EQ(two_a.size(), 12u);
  EXPECT_EQ(two_a[0].periods, 2);
  const auto two = interval(two_a, two_b);
  EXPECT_NEAR(one.difference, 0.75 - 8.0 / 12, 1e-12);
  EXPECT_DOUBLE_EQ(two.difference, one.difference);
  EXPECT_DOUBLE_EQ(two.lo, one.lo);
  EXPECT_DOUBLE_EQ(two.hi, one.hi);
  EXPECT_LT(one.lo, 0.0);  // 12 seconds do not tell these two apart
}

TEST(CsvField, AConditionValueWithCommasAndQuotesReadsBackAsOneCell) {
  const std::string value = R"(a,b "q" | pipe)";
  const auto cells = csv_cells("x," + csv_quote(value) + ",1");
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_EQ(cells[1].first, value);
  EXPECT_EQ(csv_quote("day"), "day");
  EXPECT_EQ(markdown_cell(value), R"(a,b "q" \| pipe)");
}

TEST(PairedBootstrap, ConstantDifferenceGivesADegenerateInterval) {
  // Every unit: variant a right 1 of 2, variant b right 2 of 2 → difference 0.5 in every resample.
  const std::vector<PairedUnit> units(30, PairedUnit{1, 2, 2, 2});
  const DifferenceInterval d = paired_bootstrap(units, 500, 7);
  EXPECT_DOUBLE_EQ(d.difference, 0.5);
  EXPECT_DOUBLE_EQ(d.lo, 0.5);
  EXPECT_DOUBLE_EQ(d.hi, 0.5);
}

TEST(PairedBootstrap, BernoulliDifferenceMatchesTheNormalApproximation) {
  // b is right where a is wrong on half of 400 periods, equal elsewhere: the difference is 0.5 and
  // its 95% interval is about 0.5 ± 1.96·√(0.25/400) = 0.5 ± 0.049.
  std::vector<PairedUnit> units;
  for (int i = 0; i < 400; ++i) units.push_back(i % 2 ? PairedUnit{0, 1, 1, 1} : PairedUnit{1, 1, 1, 1});
  const DifferenceInterval d = paired_bootstrap(units, 4000, 11);
  EXPECT_DOUBLE_EQ(d.difference, 0.5);
  EXPECT_NEAR(d.lo, 0.5 - 0.049, 0.008);
  EXPECT_NEAR(d.hi, 0.5 + 0.049, 0.008);
  EXPECT_EQ(d.resamples, 4000);
  // Paired: the same draw for both variants. Unpaired noise (a and b right on unrelated halves)
  // would give an interval about √2 wider; identical variants give exactly zero.
  std::vector<PairedUnit> same;
  for (int i = 0; i < 400; ++i) same.push_back(i % 2 ? PairedUnit{0, 1, 0, 1} : PairedUnit{1, 1, 1, 1});
  const DifferenceInterval z = paired_bootstrap(same, 1000, 3);
  EXPECT_DOUBLE_EQ(z.lo, 0.0);
  EXPECT_DOUBLE_EQ(z.hi, 0.0);
}

}  // namespace
