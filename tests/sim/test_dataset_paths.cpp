// A scene file names its voice and noise files relative to its own folder; the folder does not exist
// yet when the scene is written (percept simulate --out data/speaker on a fresh clone).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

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

}  // namespace
}  // namespace percept::scene
