// The tracking nodes in pipelines run by the real executor with the built plugin: a stored tracker
// output scored end to end, the MOT file round trip, and the evaluation's own errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "percept/harness.hpp"
#include "pipeline_runner.hpp"
#include "tracking/mot_file.hpp"

namespace percept::testing {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kClearMotData = std::filesystem::path(PERCEPT_SOURCE_DIR "/../shared/data") / "clearmot";

class TrackingNodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1); }
  static void require_tud() {
    if (!std::filesystem::exists(kClearMotData / "TUD-Campus" / "test.txt"))
      GTEST_SKIP() << "py-motmetrics' TUD files are not at " << kClearMotData << " (shared data, see ../shared/data/README.md)";
  }
};

std::string score_pipeline(const std::filesystem::path& tracks, const std::filesystem::path& gt, const std::string& extra_params = "") {
  return "pipeline: score_tracks\nnodes:\n"
         "  tracks: {type: mot_source, params: {path: \"" +
         tracks.string() +
         "\", fps: 25}}\n"
         "  score:\n    type: clear_mot\n    inputs: {tracks: tracks.tracks}\n"
         "    params: {ground_truth: \"" +
         gt.string() + "\", fps: 25, path: \"${out}/metrics/clear_mot.json\"" + extra_params + "}\n";
}

// EXPECTED.md, TUD-Campus: py-motmetrics' values with IoU >= 0.5.
TEST_F(TrackingNodes, StoredTudCampusOutputScoresThePeerMotaThroughAPipeline) {
  require_tud();
  if (IsSkipped()) return;  // GTEST_SKIP in a helper returns from the helper only
  auto run = run_yaml(score_pipeline(kClearMotData / "TUD-Campus" / "test.txt", kClearMotData / "TUD-Campus" / "gt.txt"));
  const YAML::Node m = YAML::LoadFile((run.out / "metrics" / "clear_mot.json").string());
  EXPECT_EQ(m["rule"].as<std::string>(), "iou");
  EXPECT_EQ(m["motp_unit"].as<std::string>(), "1-IoU");
  EXPECT_NEAR(m["mota"].as<double>(), 0.526462, 1e-3);
  EXPECT_NEAR(m["motp"].as<double>(), 0.277201, 1e-3);
  EXPECT_NEAR(m["motp_devkit_percent"].as<double>(), 72.3, 0.05) << "the MOTChallenge devkit's MOTP";
  EXPECT_NEAR(m["idf1"].as<double>(), 0.557659, 1e-3);
  EXPECT_EQ(m["num_objects"].as<int>(), 359);
  EXPECT_EQ(m["num_switches"].as<int>(), 7);
  EXPECT_EQ(m["num_fragmentations"].as<int>(), 7);
  EXPECT_EQ(m["num_false_positives"].as<int>(), 13);
  EXPECT_EQ(m["num_misses"].as<int>(), 150);
}

TEST_F(TrackingNodes, MotSinkWritesBackTheRowsMotSourceRead) {
  require_tud();
  if (IsSkipped()) return;  // GTEST_SKIP in a helper returns from the helper only
  const auto original = kClearMotData / "TUD-Campus" / "test.txt";
  auto run = run_yaml(
      "pipeline: copy_tracks\nnodes:\n"
      "  tracks: {type: mot_source, params: {path: \"" +
      original.string() +
      "\", fps: 25}}\n"
      "  sink: {type: mot_sink, inputs: {tracks: tracks.tracks}, params: {path: \"${out}/tracks.txt\", fps: 25}}\n");
  const auto want = tracking::read_mot_file(original.string());
  const auto got = tracking::parse_mot(run.files.at("tracks.txt"), "tracks.txt");
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].frame, want[i].frame) << "row " << i;
    EXPECT_EQ(got[i].id, want[i].id) << "row " << i;
    EXPECT_EQ(got[i].box.x, want[i].box.x) << "row " << i;
    EXPECT_EQ(got[i].box.height, want[i].box.height) << "row " << i;
    EXPECT_EQ(got[i].confidence, want[i].confidence) << "row " << i;
  }
}

// Ground truth in frames 1-4; tracks only in frames 1 and 3 (t = 0 and 2/25 s). Frames 2 and 4 have
// no tracks packet, so their objects are missed: 2 matches, 2 misses, MOTA 0.5.
TEST_F(TrackingNodes, GroundTruthFramesWithoutTracksCountAsMisses) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt")
      << "1,1,10,10,20,40,1,-1,-1,-1\n2,1,10,10,20,40,1,-1,-1,-1\n3,1,10,10,20,40,1,-1,-1,-1\n4,1,10,10,20,40,1,-1,-1,-1\n";
  NodeHarness h("clear_mot", {{"ground_truth", (dir / "gt.txt").string()}, {"fps", "25"}, {"path", (dir / "m.json").string()}});
  h.feed("tracks", 0, Tracks{{Track{3, Box{10, 10, 20, 40}, 1.0}}});
  h.feed("tracks", tracking::mot_frame_time(3, 25), Tracks{{Track{3, Box{11, 10, 20, 40}, 1.0}}});
  h.run();
  const YAML::Node m = YAML::LoadFile((dir / "m.json").string());
  EXPECT_EQ(m["num_detections"].as<int>(), 2);
  EXPECT_EQ(m["num_misses"].as<int>(), 2);
  EXPECT_EQ(m["num_fragmentations"].as<int>(), 1);
  EXPECT_DOUBLE_EQ(m["mota"].as<double>(), 0.5);
}

TEST_F(TrackingNodes, EmptyGroundTruthAndNoTracksWriteUndefinedMetricsAsNull) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt") << "";
  NodeHarness h("clear_mot", {{"ground_truth", (dir / "gt.txt").string()}, {"fps", "25"}, {"path", (dir / "m.json").string()}});
  h.run();
  const YAML::Node m = YAML::LoadFile((dir / "m.json").string());
  EXPECT_TRUE(m["mota"].IsNull()) << "MOTA of nothing is undefined, not 0 or 1";
  EXPECT_TRUE(m["motp"].IsNull());
  EXPECT_EQ(m["num_frames"].as<int>(), 0);
}

TEST_F(TrackingNodes, GroundTruthWithoutTheTargetIsAnErrorAtOpen) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt") << "1,2,10,10,20,40,1,-1,-1,-1\n1,100,50,50,40,40,1,-1,-1,-1\n";  // a distracter and the robot
  NodeHarness h("clear_mot",
                {{"ground_truth", (dir / "gt.txt").string()}, {"fps", "25"}, {"target_id", "1"}, {"path", (dir / "m.json").string()}});
  try {
    h.run();
    FAIL() << "a ground truth without the target was scored";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no row for target id 1 (2 rows)"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST_F(TrackingNodes, MalformedGroundTruthFailsTheRunNamingFileAndLine) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt") << "1,1,10,10,20,40,1,-1,-1,-1\n2,1,ten,10,20,40,1,-1,-1,-1\n";
  std::ofstream(dir / "tracks.txt") << "1,1,10,10,20,40,1,-1,-1,-1\n";
  try {
    run_yaml(score_pipeline(dir / "tracks.txt", dir / "gt.txt"));
    FAIL() << "the run succeeded";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "gt.txt").string() + ":2: field 3 (left): expected a number, got 'ten'"));
  }
}

TEST_F(TrackingNodes, FloorDistanceRuleWithTracksWithoutFloorPointsSaysWhatToConnect) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt") << "1,1,10,10,20,40,1,1.5,2.5,0\n";
  NodeHarness h(
      "clear_mot",
      {{"ground_truth", (dir / "gt.txt").string()}, {"fps", "25"}, {"rule", "floor_distance"}, {"path", (dir / "m.json").string()}});
  h.feed("tracks", 0, Tracks{{Track{3, Box{10, 10, 20, 40}, 1.0}}});
  try {
    h.run();
    FAIL() << "the run succeeded";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("frame 1: track 3 has no floor point"));
    EXPECT_THAT(e.what(), HasSubstr("pf_update with `camera` set"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
}

TEST_F(TrackingNodes, MotSinkWritesTheFloorPointAndMotSourceReadsItBack) {
  const auto dir = fresh_temp_dir("mot_floor");
  {
    NodeHarness sink("mot_sink", {{"path", (dir / "tracks.txt").string()}, {"fps", "15"}});
    sink.feed("tracks", 0, Tracks{{Track{1, Box{10, 20, 30, 40}, 0.5, FloorPosition{1.25, 3.5}}, Track{2, Box{1, 2, 3, 4}, 1.0}}});
    sink.run();
  }
  EXPECT_EQ(read_file(dir / "tracks.txt"), "1,1,10,20,30,40,0.5,1.25,3.5,0\n1,2,1,2,3,4,1,-1,-1,-1\n");
  NodeHarness source("mot_source", {{"path", (dir / "tracks.txt").string()}, {"fps", "15"}});
  source.run();
  const auto& out = source.outputs("tracks");
  ASSERT_EQ(out.size(), 1u);
  const auto& items = out[0].get<Tracks>().items;
  ASSERT_EQ(items.size(), 2u);
  ASSERT_TRUE(items[0].floor.has_value());
  EXPECT_EQ(items[0].floor->x, 1.25);
  EXPECT_EQ(items[0].floor->y, 3.5);
  EXPECT_FALSE(items[1].floor.has_value());
}

TEST_F(TrackingNodes, TwoTracksPacketsInOneFrameFailTheRunWithoutWritingMetrics) {
  const auto dir = fresh_temp_dir("clear_mot");
  std::ofstream(dir / "gt.txt") << "1,1,10,10,20,40\n";
  NodeHarness h("clear_mot", {{"ground_truth", (dir / "gt.txt").string()}, {"fps", "25"}, {"path", (dir / "m.json").string()}});
  h.feed("tracks", 0, Tracks{});
  h.feed("tracks", 10'000'000, Tracks{});  // 10 ms: still frame 1 at 25 fps
  try {
    h.run();
    FAIL() << "the run succeeded";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("both fall in frame 1 at fps 25"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json")) << "no metrics from a run the node failed";
}

}  // namespace
}  // namespace percept::testing
