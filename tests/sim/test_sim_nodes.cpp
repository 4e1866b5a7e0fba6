// The simulator's nodes through the node harness and the real percept_sim plugin: sim_microphones
// emits exactly the samples `percept simulate` writes (framed like wav_source), and truth_source
// streams truth.csv row by row at its times, refusing malformed files with line and column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "percept/harness.hpp"
#include "percept/runtime/executor.hpp"
#include "scene/audio_file.hpp"
#include "scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;

using test_support::SceneTest;
using test_support::show;
using ::testing::HasSubstr;

constexpr int kRate = 16000;

class SimNodes : public SceneTest {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }

  fs::path scene(const std::string& extra = "") {
    std::mt19937 rng(9);
    std::normal_distribution<float> g(0.0f, 0.2f);
    std::vector<float> x(static_cast<std::size_t>(1.2 * kRate));
    for (float& v : x) v = g(rng);
    write_wav(dir_ / "voice.wav", {x}, kRate, SampleFormat::kFloat32);
    return write("scene.yaml", R"yaml(scene: nodes
seed: 4
duration: 3.3
room: {size: [5, 4, 3], t60: 0.3}
head: {position: [2.5, 2, 1.2], yaw: 15}
people:
  - {name: s, position: {azimuth: 40, distance: 1.4}, utterances: [{start: 1.25, file: voice.wav}]}
noise:
  - {type: diffuse, snr_db: 20}
  - {type: sensor, snr_db: 30}
)yaml" + extra);
  }
};

void expect_frames_equal_file(const NodeHarness& h, const MultiAudio& file, std::size_t window, std::size_t hop) {
  const auto& frames = h.outputs("frames");
  const std::size_t total = file.channels[0].size();
  ASSERT_EQ(frames.size(), (total - window) / hop + 1) << "whole windows only, as wav_source";
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k].get<AudioFrame>();
    ASSERT_EQ(f.first_sample, static_cast<std::int64_t>(k * hop));
    EXPECT_EQ(frames[k].timestamp(), static_cast<Timestamp>(k * hop) * kNanosPerSecond / kRate) << "stamped at the first sample";
    ASSERT_EQ(f.channels, 2);
    ASSERT_EQ(f.frames(), window);
    EXPECT_EQ(f.channel_names, (std::vector<std::string>{"left", "right"}));
    for (int c = 0; c < 2; ++c)
      for (std::size_t i = 0; i < window; ++i)
        ASSERT_EQ(f.channel(c)[i], file.channels[static_cast<std::size_t>(c)][k * hop + i])
            << "frame " << k << " channel " << c << " sample " << i;
  }
}

TEST_F(SimNodes, SimMicrophonesEmitsExactlyTheSamplesOfTheFile) {
  const fs::path s = scene();
  const auto r = percept("simulate '" + s.string() + "' --out '" + (dir_ / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << show(r);
  const MultiAudio file = read_channels(dir_ / "rec" / "audio.wav");
  ASSERT_EQ(file.channels[0].size(), static_cast<std::size_t>(3.3 * kRate));
  NodeHarness h("sim_microphones", {{"scene", s.string()}, {"window", "1024"}, {"hop", "512"}});
  h.run();
  expect_frames_equal_file(h, file, 1024, 512);
}

TEST_F(SimNodes, SimMicrophonesSeedAndSampleFormatMatchTheCommandLine) {
  const fs::path s = scene("sample_format: pcm16\n");
  const auto r = percept("simulate '" + s.string() + "' --seed 77 --out '" + (dir_ / "rec").string() + "'");
  ASSERT_EQ(r.code, 0) << show(r);
  const MultiAudio file = read_channels(dir_ / "rec" / "audio.wav");
  NodeHarness h("sim_microphones", {{"scene", s.string()}, {"seed", "77"}, {"window", "2048"}, {"hop", "0"}});
  h.run();
  expect_frames_equal_file(h, file, 2048, 2048);
}

TEST_F(SimNodes, SimMicrophonesFailsWithTheScenesProblems) {
  const fs::path s = write("bad.yaml", "scene: bad\nroom: {size: [5, 4, 3], t60: 0.3}\nhead: {position: [9, 2, 1.2]}\nduration: 2\n");
  NodeHarness h("sim_microphones", {{"scene", s.string()}});
  try {
    h.run();
    FAIL() << "an invalid scene must fail the node";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.yaml:3:18: error: the head at (9.000, 2.000, 1.200) m is outside the room"));
  }
}

TEST_F(SimNodes, TruthSourceStreamsEveryRowAtItsTime) {
  const fs::path s = scene();
  ASSERT_EQ(percept("simulate '" + s.string() + "' --out '" + (dir_ / "rec").string() + "'").code, 0);
  const auto csv = test_support::read_csv_columns(dir_ / "rec" / "truth.csv");
  NodeHarness h("truth_source", {{"path", (dir_ / "rec").string()}});  // a recording folder
  h.run();
  const auto& rows = h.outputs("rows");
  ASSERT_EQ(rows.size(), 99u) << "30 rows per second for t < 3.3 s";
  ASSERT_EQ(csv.at("t").size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    EXPECT_EQ(rows[k].timestamp(), static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / 30.0)));
    const auto& row = rows[k].get<TruthRow>();
    ASSERT_TRUE(row.speaker_azimuth_head_deg.has_value());
    EXPECT_DOUBLE_EQ(*row.speaker_azimuth_head_deg, std::stod(csv.at("speaker_azimuth_head_deg")[k]));
    EXPECT_NEAR(*row.speaker_azimuth_head_deg, 40.0, 1e-9) << "the scene's speaker stands at 40°";
    EXPECT_NEAR(*row.speaker_elevation_head_deg, 0.0, 1e-9);
    EXPECT_EQ(row.speaking, std::optional<bool>(csv.at("speaking")[k] == "1"));
    EXPECT_EQ(*row.speaking, k >= 38 && k < 74) << "speaking from 1.25 s for 1.2 s: rows 38 (1.2667 s) to 73 (2.4333 s)";
    EXPECT_FALSE(row.in_view.has_value()) << "an empty cell is unknown";
    EXPECT_EQ(row.head_pan_deg, std::optional<double>(0.0));
  }
}

TEST_F(SimNodes, TruthSourceRefusesMalformedFilesNamingLineAndColumn) {
  const std::string header =
      "t,speaker_azimuth_head_deg,speaker_elevation_head_deg,speaker_azimuth_body_deg,speaking,in_view,head_pan_deg\n";
  const struct {
    std::string name, text, message;
  } cases[] = {
      {"missing", "t,speaker_azimuth_head_deg,speaking\n0,90,1\n",
       "truth.csv:1:1: the truth file lacks the columns speaker_elevation_head_deg"},
      {"order", header + "0,90,0,90,1,,0\n0.5,90,0,90,1,,0\n0.25,90,0,90,1,,0\n",
       ":4:1: times must increase, but t = 0.25 s follows 0.5 s"},
      {"cell", header + "0,90,0,90,1,,0\n0.1,ninety,0,90,1,,0\n",
       ":3:5: speaker_azimuth_head_deg must be a number of degrees or empty, got 'ninety'"},
      {"angle", header + "0,1000000,0,90,1,,0\n", ":2:3: speaker_azimuth_head_deg must be an angle within ±360 degrees, got 1000000"},
      {"flag", header + "0,90,0,90,yes,,0\n", ":2:11: speaking must be 0, 1 or empty, got 'yes'"},
      {"cells", header + "0,90,0,90,1,0\n", ":2:1: the row has 6 cells, the header 7"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = write(c.name + "/truth.csv", c.text);
    NodeHarness h("truth_source", {{"path", file.string()}});
    try {
      h.run();
      FAIL() << "a malformed truth file must fail the node";
    } catch (const RunError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message));
    }
  }
}

}  // namespace
}  // namespace percept::scene
