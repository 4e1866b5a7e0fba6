// `percept simulate --dataset audio --quick`: the splits are kept apart, every T60 × SNR cell is there
// with speakers at bin-centre azimuths and mouths at microphone height, every recording opens with
// at least 1 s of the target's silence and meets its SNR, and the files depend only on the seed (not
// on --jobs); the SNR is measured again on the files of one recording per split. Takes some tens of seconds: labelled `accuracy`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "scene_test_support.hpp"
#include "snr_measurement.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;

using test_support::SceneTest;
using test_support::show;
using test_support::slurp;

struct Row {
  std::string split, recording, utterance, room;
  double t60, snr, azimuth;
};

std::vector<Row> read_index(const fs::path& p) {
  const auto c = test_support::read_csv_columns(p);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < c.at("split").size(); ++i)
    rows.push_back({c.at("split")[i], c.at("recording")[i], c.at("utterance")[i], c.at("room")[i], std::stod(c.at("t60_s")[i]),
                    std::stod(c.at("snr_db")[i]), std::stod(c.at("azimuth_deg")[i])});
  return rows;
}

// Every file under `root`, relative path -> bytes.
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = slurp(e.path());
  return out;
}

class AudioDataset : public SceneTest {};

TEST_F(AudioDataset, QuickSubsetIsCompleteSeparatedAndReproducible) {
  if (!fs::exists(test_support::kDishes) || !fs::exists(test_support::kSpeech))
    GTEST_SKIP() << "the shared noise or speech data is absent under " << test_support::kData;
  const std::string data = " --data '" + test_support::kData.string() + "'";
  const CliResult a = percept("simulate --dataset audio --quick --jobs 1 --out '" + (dir_ / "a").string() + "'" + data);
  ASSERT_EQ(a.code, 0) << show(a);
  const CliResult b = percept("simulate --dataset audio --quick --jobs 2 --out '" + (dir_ / "b").string() + "'" + data);
  ASSERT_EQ(b.code, 0) << show(b);
  const CliResult c = percept("simulate --dataset audio --quick --seed 2 --out '" + (dir_ / "c").string() + "'" + data);
  ASSERT_EQ(c.code, 0) << show(c);

  const auto rows = read_index(dir_ / "a" / "index.csv");
  std::map<std::string, std::set<std::pair<double, double>>> cells;
  std::map<std::string, std::set<std::string>> utterances, rooms;
  std::map<std::string, std::size_t> count;
  for (const auto& r : rows) {
    SCOPED_TRACE(r.split + "/" + r.recording);
    cells[r.split].insert({r.t60, r.snr});
    utterances[r.split].insert(r.utterance);
    ++count[r.split];
    EXPECT_NEAR(std::fmod(r.azimuth - 5.0, 10.0), 0.0, 1e-9) << "a bin-centre azimuth";
    const fs::path rec = dir_ / "a" / r.split / r.recording;
    for (const char* f : {"audio.wav", "microphones.yaml", "truth.csv", "conditions.json", "scene.yaml"})
      EXPECT_TRUE(fs::exists(rec / f)) << f;
    const std::string conditions = slurp(rec / "conditions.json");
    const auto size = test_support::json_numbers(conditions, "size_m");
    ASSERT_EQ(size.size(), 3u);
    rooms[r.split].insert(fmt::format("{} x {} x {}", size[0], size[1], size[2]));
    // conventions.md: at least 1 s in which the target is silent, and the truth's geometry.
    const auto truth = test_support::read_csv_columns(rec / "truth.csv");
    bool spoke = false;
    for (std::size_t k = 0; k < truth.at("t").size(); ++k) {
      const double t = std::stod(truth.at("t")[k]);
      if (t < 1.0) {
        EXPECT_EQ(truth.at("speaking")[k], "0") << "t = " << t;
      }
      spoke = spoke || truth.at("speaking")[k] == "1";
      EXPECT_NEAR(std::stod(truth.at("speaker_azimuth_head_deg")[k]), r.azimuth, 1e-4);
      EXPECT_NEAR(std::stod(truth.at("speaker_elevation_head_deg")[k]), 0.0, 1e-4) << "mouth at the microphones' height";
    }
    EXPECT_TRUE(spoke);
    // Both channels within 0.5 dB of the cell's SNR as the simulator measured it (conventions.md); for
    // one recording per split it is measured again below, on the files.
    const auto snr = test_support::json_numbers(conditions, "snr_measured_db");
    ASSERT_EQ(snr.size(), 2u) << conditions;
    EXPECT_NEAR(snr[0], r.snr, 0.5);
    EXPECT_NEAR(snr[1], r.snr, 0.5);
  }
  for (const char* split : {"train", "val", "test"}) {
    EXPECT_EQ(cells[split].size(), 16u) << split << ": every T60 × SNR cell";
    EXPECT_EQ(rooms[split].size(), 4u) << split << ": its own four rooms";
  }
  EXPECT_EQ(count["test"], 48u);
  EXPECT_EQ(count["train"] + count["val"] + count["test"], rows.size());
  for (const auto& [s1, u1] : utterances)
    for (const auto& [s2, u2] : utterances)
      if (s1 < s2) {
        for (const auto& u : u1) EXPECT_FALSE(u2.count(u)) << u << " is in both " << s1 << " and " << s2;
        for (const auto& room : rooms[s1]) EXPECT_FALSE(rooms[s2].count(room)) << room;
      }

  const auto ta = tree(dir_ / "a"), tb = tree(dir_ / "b");
  ASSERT_EQ(ta.size(), tb.size());
  for (const auto& [name, bytes] : ta) EXPECT_TRUE(tb.count(name) && tb.at(name) == bytes) << name << " differs between --jobs 1 and 2";
  const auto tc = tree(dir_ / "c");
  std::size_t same = 0;
  for (const auto& [name, bytes] : ta)
    if (name.ends_with("audio.wav") && tc.count(name) && tc.at(name) == bytes) ++same;
  EXPECT_EQ(same, 0u) << "another seed gives other recordings";

  // The SNR measured on the files: the recording against its own scene.yaml simulated again without
  // its noise sources (written next to it, so that its relative paths still resolve).
  // Per split, the hardest cell: the lowest SNR in the longest T60.
  std::map<std::string, Row> hardest;
  for (const auto& r : rows)
    if (!hardest.count(r.split) || std::pair(r.snr, -r.t60) < std::pair(hardest.at(r.split).snr, -hardest.at(r.split).t60))
      hardest.insert_or_assign(r.split, r);
  ASSERT_EQ(hardest.size(), 3u);
  for (const auto& [split, r] : hardest) {
    SCOPED_TRACE(r.split + "/" + r.recording);
    const fs::path rec = dir_ / "a" / r.split / r.recording, clean = dir_ / "a" / r.split / (r.recording + "_clean");
    std::istringstream scene(slurp(rec / "scene.yaml"));
    std::string text, line;
    bool in_noise = false;
    while (std::getline(scene, line)) {
      if (line.rfind("noise:", 0) == 0)
        in_noise = true;
      else if (!line.starts_with(" "))
        in_noise = false;
      if (!in_noise) text += line + "\n";
    }
    ASSERT_NE(text.size(), slurp(rec / "scene.yaml").size()) << "the scene names no noise";
    fs::create_directories(clean);
    std::ofstream(clean / "scene.yaml") << text;
    const CliResult quiet = percept("simulate '" + (clean / "scene.yaml").string() + "' --out '" + clean.string() + "'");
    ASSERT_EQ(quiet.code, 0) << show(quiet);
    const auto snr = test_support::measured_snr(rec, clean);
    ASSERT_EQ(snr.size(), 2u);
    for (std::size_t ch = 0; ch < 2; ++ch) EXPECT_NEAR(snr[ch], r.snr, 0.5) << "channel " << ch;
    fmt::print("{}/{}: requested {} dB, measured on the files {:.3f} / {:.3f} dB\n", r.split, r.recording, r.snr, snr[0], snr[1]);
  }
}

}  // namespace
}  // namespace percept::scene
