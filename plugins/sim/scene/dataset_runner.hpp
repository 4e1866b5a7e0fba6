// What `--dataset audio` and `--dataset speaker` share once their recordings are planned: write each
// recording's scene file into its folder and simulate it from there, on `jobs` threads.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::scene {

struct PlannedRecording {
  std::filesystem::path dir;
  std::string scene_text;  // written to dir/scene.yaml, paths relative to dir
};

// The path to `target` from `dir` (a recording's scene file names its voice and noise files this
// way, so a data set stays valid wherever it is moved with the shared data). Both are made absolute
// first: `dir` does not exist yet when the scene is written, and a relative path none of whose
// parts exists would stay relative and make the result empty.
std::string path_from_to(const std::filesystem::path& target, const std::filesystem::path& dir);

// Recordings are independent, so the files do not depend on `jobs` or on the order they finish in.
// The first failure stops the others and is rethrown.
void simulate_planned(const std::vector<PlannedRecording>& plan, int jobs,
                      const std::function<void(std::size_t done, std::size_t total)>& progress);

}  // namespace percept::scene
