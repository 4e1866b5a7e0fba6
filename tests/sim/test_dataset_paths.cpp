// A scene file names its voice and noise files relative to its own folder; the folder does not exist
// yet when the scene is written (percept simulate --out data/speaker on a fresh clone). A data set
// made again into its folder keeps none of the earlier one's recordings.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "scene/dataset_runner.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;

TEST(PathFromTo, ARelativeFolderThatDoesNotExistYetStillGetsThePathThroughItsParents) {
  const fs::path root = fs::temp_directory_path() / ("percept_paths_" + std::to_string(::getpid()));
  fs::create_directories(root / "shared" / "speech");
  fs::create_directories(root / "project");
  const fs::path before = fs::current_path();
  fs::current_path(root / "project");
  const std::string relative = path_from_to(root / "project" / ".." / "shared" / "speech" / "a.wav", "data/speaker/train/000");
  fs::current_path(before);
  fs::remove_all(root);
  // From project/data/speaker/train/000 up four folders to project, one more to root.
  EXPECT_EQ(relative, "../../../../../shared/speech/a.wav");
}

TEST(PathFromTo, AnAbsoluteFolderGivesTheSameRelativePath) {
  EXPECT_EQ(path_from_to("/srv/shared/speech/a.wav", "/srv/project/data/speaker/train/000"), "../../../../../shared/speech/a.wav");
}

TEST(SimulatePlanned, ADataSetMadeAgainIntoItsFolderKeepsNoneOfTheEarlierRecordings) {
  const fs::path root = fs::temp_directory_path() / ("percept_replan_" + std::to_string(::getpid()));
  fs::remove_all(root);
  // An earlier, larger data set's recording (the simulator's: it has conditions.json), and a folder
  // of the user's own beside it.
  fs::create_directories(root / "train" / "007_old");
  std::ofstream(root / "train" / "007_old" / "conditions.json") << "{}\n";
  std::ofstream(root / "train" / "007_old" / "gt.txt") << "1,1,0,0,1,1,1,0,0,0\n";
  fs::create_directories(root / "train" / "notes");
  std::ofstream(root / "train" / "notes" / "todo.txt") << "mine\n";
  const std::string scene =
      "scene: tiny\nduration: 0.4\nroom: {size: [6, 5, 3]}\n"
      "ceiling_camera: {image_size: [32, 24], fps: 5, height: 2.8, position: [3, 2], horizontal_fov: 100}\n";
  simulate_planned({{root / "train" / "000_new", scene}}, 1, nullptr);
  EXPECT_TRUE(fs::exists(root / "train" / "000_new" / "conditions.json"));
  EXPECT_FALSE(fs::exists(root / "train" / "007_old")) << "percept train would take the earlier data set's recording";
  EXPECT_TRUE(fs::exists(root / "train" / "notes" / "todo.txt")) << "a folder the simulator did not make is not its to remove";
  fs::remove_all(root);
}

}  // namespace
}  // namespace percept::scene
