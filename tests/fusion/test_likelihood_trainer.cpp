// The likelihood trainer on synthetic labelled histograms: for a speaker standing in each of the 18
// bins in turn (algorithms.md §A6), row k of each table must come back as the mean of the histograms
// produced there, with the sample counts, the provenance and heat maps, and the same tables whether
// the data come in one run or in two accumulated ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <iterator>
#include <map>

#include "fusion_test_support.hpp"
#include "likelihood_tables.hpp"

namespace {

using namespace percept;
using namespace percept::testing;

class LikelihoodTrainer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
  void SetUp() override { dir_ = fresh_temp_dir("trainer"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The audio histogram for a speaker in bin k: 0.6 there, 0.2 on each neighbour (0.8/0.2 at the
  // ends), offset by `second` so that two seconds in one bin differ.
  static AngleHistogram audio_for(int k, int second) {
    std::vector<double> p(18, 0.0);
    const double spill = second % 2 ? 0.25 : 0.15;
    p[static_cast<std::size_t>(k)] = 1.0 - 2 * spill;
    p[static_cast<std::size_t>(k == 0 ? 1 : k - 1)] += spill;
    p[static_cast<std::size_t>(k == 17 ? 16 : k + 1)] += spill;
    return histogram(p);
  }

  // Seconds [first, last) of the training session: the speaker stands in bin s/2 (two seconds per
  // bin) at its centre, speaking in all of them except second 2·k + 1 for k = 9 (silent), and in view.
  void feed_session(NodeHarness& h, int first, int last) {
    for (int s = first; s < last; ++s) {
      const int k = s / 2;
      for (int i = 0; i < 10; ++i) {
        TruthRow r;
        r.speaker_azimuth_head_deg = 5.0 + 10.0 * k;
        r.speaking = !(k == 9 && s % 2 == 1);
        r.in_view = true;
        r.head_pan_deg = 0.0;
        h.feed("truth", s * kNanosPerSecond + i * 100'000'000LL, r);
      }
      h.feed("audio", (s + 1) * kNanosPerSecond, audio_for(k, s));
      h.feed("vision", (s + 1) * kNanosPerSecond, one_hot(k));
    }
  }
  std::filesystem::path dir_;
};

TEST_F(LikelihoodTrainer, RowsAreTheMeanHistogramsOfEachTrueBin) {
  const auto path = dir_ / "tables.yaml";
  NodeHarness h("likelihood_trainer", {{"path", path.string()}, {"dataset", "synthetic"}, {"revision", "r1"}, {"recording", "a"}});
  feed_session(h, 0, 36);
  h.run();
  const fusion::LikelihoodTables t = fusion::load_likelihood_tables(path);
  ASSERT_EQ(t.bins(), 18);
  for (int k = 0; k < 18; ++k) {
    SCOPED_TRACE(k);
    const auto& row = t.audio.rows[static_cast<std::size_t>(k)];
    if (k == 9) {  // one speaking second only: spill 0.15
      EXPECT_EQ(t.audio.samples[9], 1);
      EXPECT_NEAR(row[9], 0.7, 1e-12);
    } else {  // the mean of spills 0.15 and 0.25: 0.6 in the bin
      EXPECT_EQ(t.audio.samples[static_cast<std::size_t>(k)], 2);
      EXPECT_NEAR(row[static_cast<std::size_t>(k)], 0.6, 1e-12);
    }
    EXPECT_EQ(t.vision.samples[static_cast<std::size_t>(k)], 2);
    for (int i = 0; i < 18; ++i)
      EXPECT_DOUBLE_EQ(t.vision.rows[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)], i == k ? 1.0 : 0.0);
  }
  EXPECT_NEAR(t.audio.rows[0][1], 0.4, 1e-12);  // both spills land on bin 1 at the first bin
  EXPECT_EQ(t.provenance.at("dataset"), "synthetic");
  EXPECT_EQ(t.provenance.at("revision"), "r1");
  EXPECT_EQ(t.provenance.at("recordings"), "a");
  for (const auto& [key, value] : t.provenance) EXPECT_EQ(key.find("date"), std::string::npos) << key;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "tables_audio.png"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "tables_vision.png"));
}

TEST_F(LikelihoodTrainer, TrainingTheSameSessionAgainWritesTheSameBytes) {
  // No clock, host or path in what it writes: tables and heat maps are reproducible byte for byte.
  const std::map<std::string, std::string> params{{"dataset", "synthetic"}, {"revision", "r1"}, {"recording", "a"}};
  std::string texts[2][3];
  for (int run = 0; run < 2; ++run) {
    const auto folder = dir_ / ("run" + std::to_string(run));
    std::filesystem::create_directories(folder);
    auto with_path = params;
    with_path["path"] = (folder / "tables.yaml").string();
    NodeHarness h("likelihood_trainer", with_path);
    feed_session(h, 0, 36);
    h.run();
    int i = 0;
    for (const char* name : {"tables.yaml", "tables_audio.png", "tables_vision.png"}) {
      std::ifstream in(folder / name, std::ios::binary);
      texts[run][i++] = std::string(std::istreambuf_iterator<char>(in), {});
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(texts[0][i].empty()) << i;
    EXPECT_EQ(texts[0][i], texts[1][i]) << "file " << i << " differs between two trainings of the same session";
  }
  // Nor anything that would differ on another day or machine, which two runs here cannot show.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char year[8] = {};
  std::strftime(year, sizeof year, "%Y", std::gmtime(&now));
  EXPECT_EQ(texts[0][0].find(host), std::string::npos) << "the host name is in tables.yaml";
  EXPECT_EQ(texts[0][0].find(std::string(year) + "-"), std::string::npos) << "a date is in tables.yaml";
}

TEST_F(LikelihoodTrainer, TwoAccumulatedRunsGiveTheTablesOfOne) {
  const auto once = dir_ / "once.yaml", twice = dir_ / "twice.yaml";
  {
    NodeHarness h("likelihood_trainer", {{"path", once.string()}});
    feed_session(h, 0, 36);
    h.run();
  }
  {
    NodeHarness h("likelihood_trainer", {{"path", twice.string()}, {"recording", "first"}});
    feed_session(h, 0, 17);
    h.run();
  }
  {
    NodeHarness h("likelihood_trainer", {{"path", twice.string()}, {"accumulate", "true"}, {"recording", "second"}});
    feed_session(h, 17, 36);
    h.run();
  }
  const auto a = fusion::load_likelihood_tables(once), b = fusion::load_likelihood_tables(twice);
  EXPECT_EQ(a.audio.samples, b.audio.samples);
  for (std::size_t k = 0; k < 18; ++k)
    for (std::size_t i = 0; i < 18; ++i) EXPECT_NEAR(a.audio.rows[k][i], b.audio.rows[k][i], 1e-12) << k << "," << i;
  EXPECT_EQ(b.provenance.at("recordings"), "first,second");
}

TEST_F(LikelihoodTrainer, TablesTrainedOnTheSessionLocalizeTheSpeakerWithBayesAv) {
  const auto path = dir_ / "tables.yaml";
  NodeHarness h("likelihood_trainer", {{"path", path.string()}});
  feed_session(h, 0, 36);
  h.run();
  for (int k : {0, 4, 13, 17}) {
    SCOPED_TRACE(k);
    const auto out = fuse("bayes_av", {{"tables", path.string()}}, {{audio_for(k, 0), one_hot(k)}});
    EXPECT_EQ(out.at(0).bin, k);
  }
}

}  // namespace
