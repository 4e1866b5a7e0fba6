// The shipped pipelines on files give byte-identical outputs whatever the thread count (the
// determinism standard of README.md): the speaker localizer with its overlay on the README's
// demo scene (12 s), speaker following closed through the simulated head, and the KSERA tracker (two particle filters closed through
// back-edges, seeded) on a 10-s cut of its distracter scene, each run with 1 and 3 threads. summary.json is the exception by design: it
// holds wall-clock timings.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "sim/scene_test_support.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::SceneTest;
using test_support::show;
using test_support::slurp;

const fs::path kRoot = PERCEPT_SOURCE_DIR;

class PipelineDeterminism : public SceneTest {
 protected:
  // The pipelines name their models and tables relative to the project root, as the README runs them.
  void SetUp() override {
    SceneTest::SetUp();
    fs::current_path(kRoot);
  }
  // Simulates `scene` (its duration cut to `seconds` unless 0) and runs `pipeline` on it with 1 and 3 threads;
  // every output file but summary.json must be identical, and there must be some.
  void expect_same_outputs_for_any_thread_count(const std::string& pipeline, const std::string& scene, double seconds,
                                                const std::string& extra = "") {
    // A scene that names files by relative paths is simulated where it is, whole (seconds = 0).
    const fs::path original = kRoot / "config" / "scenes" / scene, rec = dir_ / "rec";
    const fs::path simulated = seconds > 0 ? write("scene.yaml", std::regex_replace(slurp(original), std::regex(R"(\nduration: [0-9.]+\n)"),
                                                                                    "\nduration: " + std::to_string(seconds) + "\n"))
                                           : original;
    auto r = percept("simulate '" + simulated.string() + "' --out '" + rec.string() + "'");
    ASSERT_EQ(r.code, 0) << show(r);
    for (const int threads : {1, 3}) {
      r = percept("run '" + (kRoot / "pipelines" / pipeline).string() + "' --set input='" + rec.string() + "' --threads " +
                  std::to_string(threads) + " --quiet " + extra + " --out '" + (dir_ / ("t" + std::to_string(threads))).string() + "'");
      ASSERT_EQ(r.code, 0) << show(r);
    }
    int compared = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir_ / "t1")) {
      if (!e.is_regular_file() || e.path().filename() == "summary.json") continue;
      const fs::path other = dir_ / "t3" / fs::relative(e.path(), dir_ / "t1");
      ASSERT_TRUE(fs::exists(other)) << other;
      EXPECT_TRUE(slurp(e.path()) == slurp(other)) << e.path().filename() << " differs between 1 and 3 threads";
      EXPECT_GT(fs::file_size(e.path()), 0u) << e.path();
      ++compared;
    }
    EXPECT_GE(compared, 3) << "the run wrote too little to compare";
  }
};

TEST_F(PipelineDeterminism, SpeakerLocalizationWithItsOverlay) {
  expect_same_outputs_for_any_thread_count("speaker_localization.yaml", "speaker_demo.yaml", 12.0, "--variant overlay");
}

TEST_F(PipelineDeterminism, SpeakerFollowingClosedThroughTheSimulatedHead) {
  const fs::path speech = kRoot.parent_path() / "shared" / "data" / "audio" / "speech";
  if (!fs::exists(speech)) GTEST_SKIP() << "shared data not found: " << speech.string() << " (the following scenes speak its recordings)";
  const std::string scene = (kRoot / "config" / "scenes" / "following_step.yaml").string();
  expect_same_outputs_for_any_thread_count("speaker_following.yaml", "following_step.yaml", 0,
                                           "--set scene='" + scene + "' --set duration=9");
}

TEST_F(PipelineDeterminism, KseraTrackerWithBothParticleFilters) {
  expect_same_outputs_for_any_thread_count("ksera_localization.yaml", "ksera_distracter.yaml", 10.0);
}

}  // namespace
}  // namespace percept::scene
