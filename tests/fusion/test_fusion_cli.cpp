// `percept train`, `eval` and `compare` as processes on a small audio-only data set written by the
// audio tests' recording generator (far-field sources at known azimuths): the trained tables, the
// scores of the angle conventions end to end (a mirrored azimuth scores 0%), the comparison's files,
// and the bad-input errors (unknown variant with the valid names, truth without its columns).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "audio/recording_writer.hpp"
#include "likelihood_tables.hpp"
#include "pipeline_runner.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// The acoustic branch of pipelines/speaker_localization.yaml with a fusion rule at its end.
constexpr const char* kPipeline = R"(pipeline: fusion_cli_test
defaults:
  input: none
  tables: none
nodes:
  mic: {type: wav_source, params: {path: "${input}/audio.wav", window: 1024, hop: 512, expect_channels: 2}}
  doa: {type: gcc_phat, inputs: {frames: mic.frames}, params: {interpolation: 16}}
  gate: {type: energy_gate, inputs: {frames: mic.frames}, params: {calibration: 1.0, margin_db: 10}}
  hist: {type: doa_histogram, inputs: {direction: doa.direction, voice: gate.voice}}
  fusion: {type: audio_only, inputs: {audio: hist.histogram, voice: gate.voice}}
  estimates: {type: csv_sink, inputs: {in: fusion.estimate}, params: {path: "${out}/estimates.csv"}}
variants:
  weighted:
    doc: untrained weighted sum
    nodes: {fusion: {type: weighted_sum}}
  bayes:
    doc: the seed's rule through the trained tables
    nodes: {fusion: {type: bayes_av, params: {tables: "${tables}"}}}
  train:
    doc: the likelihood trainer instead of a fusion rule
    nodes:
      truth: {type: truth_source, params: {path: "${input}"}}
      fusion: null
      estimates: null
      trainer: {type: likelihood_trainer, inputs: {audio: hist.histogram, truth: truth.rows}, params: {path: "${out}/tables.yaml"}}
)";

struct Result {
  int code = -1;
  std::string out, err;
};

class FusionCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(percept::testing::fresh_temp_dir("fusion_cli"));
    std::ofstream(*dir_ / "pipeline.yaml") << kPipeline;
    const std::pair<const char*, double> recordings[] = {{"train/r045", 45}, {"train/r135", 135}, {"test/a045", 45}, {"test/b135", 135}};
    unsigned seed = 1;
    for (const auto& [name, az] : recordings) {
      percept::testing::RecordingSpec spec;
      spec.azimuth_deg = az;
      spec.seed = seed++;
      percept::testing::write_recording(*dir_ / "data" / name, spec);
    }
    std::ofstream(*dir_ / "data/test/a045/conditions.json") << R"({"conditions": {"side": "right"}})";
    std::ofstream(*dir_ / "data/test/b135/conditions.json") << R"({"conditions": {"side": "left"}})";
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static Result cli(const std::string& args) {
    const fs::path out = *dir_ / "stdout.txt", err = *dir_ / "stderr.txt";
    const std::string command = "cd '" + dir_->string() + "' && PERCEPT_PLUGIN_PATH='" + PERCEPT_PLUGIN_DIR + "' '" + PERCEPT_CLI + "' " +
                                args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(command.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, percept::testing::read_file(out), percept::testing::read_file(err)};
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(FusionCli, TrainThenCompareVariantsOnTheTestSplit) {
  const Result train = cli("train pipeline.yaml --dataset data --out out/train --tables out/tables.yaml");
  ASSERT_EQ(train.code, 0) << train.err;
  EXPECT_THAT(train.out, HasSubstr("trained on 2 recordings"));
  const auto tables = percept::fusion::load_likelihood_tables(*dir_ / "out/tables.yaml");
  EXPECT_GT(tables.audio.samples[4], 0);   // 45° is bin 4
  EXPECT_GT(tables.audio.samples[13], 0);  // 135° is bin 13
  EXPECT_EQ(tables.audio.samples[9], 0);
  EXPECT_THAT(train.err, HasSubstr("the audio table has no samples in 16 of its 18 rows: true bins 0 (0–10°), 1 (10–20°)"));
  EXPECT_EQ(tables.provenance.at("dataset"), "data");
  EXPECT_EQ(tables.provenance.at("recordings"), "train/r045,train/r135");
  EXPECT_THAT(tables.provenance.at("command"), HasSubstr("percept train pipeline.yaml --variant train --dataset data"));
  EXPECT_TRUE(fs::exists(*dir_ / "out/tables_audio.png"));

  const Result cmp = cli(
      "compare pipeline.yaml --variants base,weighted,bayes --dataset data --jobs 2 --by side --set tables=out/tables.yaml --out out/cmp");
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  for (const char* f : {"compare.csv", "compare.md", "report.html", "accuracy.png", "runs/bayes/a045/estimates.csv"})
    EXPECT_TRUE(fs::exists(*dir_ / "out/cmp" / f)) << f;
  const std::string csv = percept::testing::read_file(*dir_ / "out/cmp/compare.csv");
  // Both recordings' speech (seconds [1, 2) and [2, 3)) within ±10° for every variant: the sources
  // at 45° (right) and 135° (left) come out on their own sides.
  for (const char* v : {"base", "weighted", "bayes"})
    for (const char* c : {"all", "side=right", "side=left"}) {
      const std::string prefix = fmt::format("accuracy_10deg,{},{},", v, c);
      const auto at = csv.find(prefix);
      ASSERT_NE(at, std::string::npos) << prefix << "\n" << csv;
      const std::string row = csv.substr(at, csv.find('\n', at) - at);
      EXPECT_THAT(row, HasSubstr(",1.000000,")) << row;
    }
  EXPECT_THAT(percept::testing::read_file(*dir_ / "out/cmp/report.html"), HasSubstr("data:image/png;base64,"));
  EXPECT_THAT(cmp.out, HasSubstr("| weighted |"));

  // --resume keeps the completed runs (none is run again) and compares them to the same table.
  const Result again = cli(
      "compare pipeline.yaml --variants base,weighted,bayes --dataset data --jobs 2 --by side --set tables=out/tables.yaml --out out/cmp "
      "--resume");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("[6/6] "));
  EXPECT_THAT(again.err, Not(HasSubstr("ok\n")));
  EXPECT_EQ(percept::testing::read_file(*dir_ / "out/cmp/compare.csv"), csv);

  const Result eval = cli("eval out/cmp/runs/base/b135 --truth data/test/b135");
  ASSERT_EQ(eval.code, 0) << eval.err;
  EXPECT_THAT(eval.out, HasSubstr("| side=left |"));
  for (const char* f : {"metrics.csv", "metrics.md", "periods.csv", "error_over_time.png", "estimate_vs_truth.png"})
    EXPECT_TRUE(fs::exists(*dir_ / "out/cmp/runs/base/b135/eval" / f)) << f;
}

TEST_F(FusionCli, SeedOffsetsRunEveryVariantOncePerOffsetAndPoolThem) {
  // No node of this pipeline draws random numbers, so both draws give the same estimates: the pooled
  // accuracy stays 100% and the spread between the draws is 0.
  const Result cmp =
      cli("compare pipeline.yaml --variants base,weighted --dataset data --seed-offsets 0,10 --set gate.margin_db=10 --out out/seeds");
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  for (const char* run : {"runs/base/seed+0/a045", "runs/weighted/seed+10/b135"})
    EXPECT_TRUE(fs::exists(*dir_ / "out/seeds" / run / "estimates.csv")) << run;
  EXPECT_THAT(percept::testing::read_file(*dir_ / "out/seeds/runs/weighted/seed+10/b135/summary.json"), HasSubstr("\"seed_offset\": 10,"));
  EXPECT_THAT(cmp.err, HasSubstr("[8/8] "));
  EXPECT_THAT(cmp.out, HasSubstr("each run with 2 seed offsets"));
  EXPECT_THAT(cmp.out, HasSubstr("| +0 | +10 | spread |"));
  EXPECT_THAT(cmp.out, HasSubstr("| weighted | 100.0% | 100.0% | 0.0 |"));
  // Pooled: each recording's seconds count once per draw.
  const Result single = cli("compare pipeline.yaml --variants base,weighted --dataset data --out out/single");
  ASSERT_EQ(single.code, 0) << single.err;
  auto all_row = [](const std::string& csv) {
    const auto at = csv.find("accuracy_10deg,weighted,all,");
    std::vector<std::string> cells;
    if (at == std::string::npos) return cells;
    std::istringstream row(csv.substr(at, csv.find('\n', at) - at));
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    return cells;
  };
  const auto pooled = all_row(percept::testing::read_file(*dir_ / "out/seeds/compare.csv"));
  const auto once = all_row(percept::testing::read_file(*dir_ / "out/single/compare.csv"));
  ASSERT_EQ(pooled.size(), 9u);
  ASSERT_EQ(once.size(), 9u);
  EXPECT_EQ(std::stoi(pooled[4]), 2 * std::stoi(once[4]));
  EXPECT_EQ(pooled[5], "1.000000");

  const Result twice = cli("compare pipeline.yaml --variants base --dataset data --seed-offsets 0,0");
  EXPECT_EQ(twice.code, 2);
  EXPECT_THAT(twice.err, HasSubstr("names an offset twice"));
}

TEST_F(FusionCli, ResumeKeepsOnlyRunsMadeWithTheSameRequest) {
  const std::string base = "compare pipeline.yaml --variants base --dataset data --out out/resume";
  ASSERT_EQ(cli(base).code, 0);
  const Result kept = cli(base + " --resume");
  ASSERT_EQ(kept.code, 0) << kept.err;
  EXPECT_THAT(kept.err, HasSubstr("[2/2] base on b135: ok (kept from an earlier run)"));
  // Another --set: every run is made again.
  const Result changed = cli(base + " --resume --set gate.margin_db=30");
  ASSERT_EQ(changed.code, 0) << changed.err;
  EXPECT_THAT(changed.err, Not(HasSubstr("kept")));
  // A run whose estimates were damaged since is made again; the others are kept.
  ASSERT_EQ(cli(base + " --resume").code, 0);  // back to the first request
  std::ofstream(*dir_ / "out/resume/runs/base/a045/estimates.csv") << "t,azimuth_head_deg,azimuth_body_deg,confidence\n1,4";
  const Result damaged = cli(base + " --resume");
  ASSERT_EQ(damaged.code, 0) << damaged.err;
  EXPECT_THAT(damaged.err, HasSubstr("base on a045: ok\n"));
  EXPECT_THAT(damaged.err, HasSubstr("base on b135: ok (kept from an earlier run)"));
}

TEST_F(FusionCli, CompareRefusesWhatItCannotGroupOrNamesTwiceAndSaysWhatItSkips) {
  const Result by = cli("compare pipeline.yaml --variants base --dataset data --by sied");
  EXPECT_EQ(by.code, 2);
  EXPECT_THAT(by.err, HasSubstr("no recording's conditions.json has the key 'sied'"));
  EXPECT_THAT(by.err, HasSubstr("keys there: side"));
  const Result twice = cli("compare pipeline.yaml --variants base,weighted,base --dataset data");
  EXPECT_EQ(twice.code, 2);
  EXPECT_THAT(twice.err, HasSubstr("names a variant twice"));
  const Result offset = cli("compare pipeline.yaml --variants base --dataset data --seed-offsets -1");
  EXPECT_EQ(offset.code, 2);
  EXPECT_THAT(offset.err, HasSubstr("'-1' is not a whole number of 0 or more"));
  fs::create_directories(*dir_ / "data/test/notes");
  const Result skipped = cli("compare pipeline.yaml --variants base --dataset data --out out/skipped");
  fs::remove_all(*dir_ / "data/test/notes");
  ASSERT_EQ(skipped.code, 0) << skipped.err;
  EXPECT_THAT(skipped.err, HasSubstr("skipping '" + std::string("data/test/notes") + "': it holds neither truth.csv nor gt.txt"));
}

TEST_F(FusionCli, UnknownVariantIsAnErrorListingTheValidNames) {
  const Result r = cli("compare pipeline.yaml --variants base,wieghted --dataset data");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown variant 'wieghted'"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'weighted'"));
  EXPECT_THAT(r.err, HasSubstr("base, bayes, train, weighted"));
}

TEST_F(FusionCli, AVariantThatWritesNothingToScoreIsRefusedBeforeAnyRun) {
  const Result r = cli("compare pipeline.yaml --variants base,train --dataset data --out out/unscorable");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("variant 'train' of pipeline.yaml writes neither ${out}/estimates.csv nor ${out}/clear_mot.json"));
  EXPECT_FALSE(fs::exists(*dir_ / "out/unscorable/runs/base")) << "nothing runs";
}

TEST_F(FusionCli, EvalOfATruthWithoutItsColumnsIsAnInvalidInput) {
  fs::create_directories(*dir_ / "bad/run");
  std::ofstream(*dir_ / "bad/run/estimates.csv") << "t,azimuth_head_deg,azimuth_body_deg,confidence,evidence\n1,40,,0.5,audio\n";
  std::ofstream(*dir_ / "bad/truth.csv") << "t,speaker_azimuth_head_deg\n0,40\n";
  const Result r = cli("eval bad/run --truth bad/truth.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("truth.csv:1:"));
  EXPECT_THAT(r.err, HasSubstr("speaking"));
}

TEST_F(FusionCli, TrainWithoutATrainerOrWithoutRecordingsIsAnInvalidInput) {
  const Result no_trainer = cli("train pipeline.yaml --variant weighted --dataset data");
  EXPECT_EQ(no_trainer.code, 2);
  EXPECT_THAT(no_trainer.err, HasSubstr("no likelihood_trainer node"));
  const Result no_data = cli("train pipeline.yaml --dataset nowhere");
  EXPECT_EQ(no_data.code, 2);
  EXPECT_THAT(no_data.err, HasSubstr("nowhere/train"));
}

}  // namespace
