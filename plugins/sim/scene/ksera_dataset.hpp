// The KSERA data set (`percept simulate --dataset ksera`): ceiling-camera recording folders in
// train/, val/ and test/ for the person and robot trackers (seed 001, algorithms.md §B1-B2, §B7),
// one recording per scenario of the seed's Table 1 and repeat: person moving, moving and sitting,
// environment changed (furniture moved twice), light change by night, light change by day, and a
// distracter person dressed close in hue to the target. The difficulty of each scenario is fixed
// here before anything is tuned on it and written into conditions.json.
//
// Kept apart: each split has its own floors, room sizes, clothing colours and random streams, so a
// tracker tuned on val/ has never seen test/'s people or rooms. Every recording is a scene file in
// its folder (scene.yaml) that `percept simulate` remakes on its own.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace percept::scene {

struct KseraDatasetOptions {
  std::filesystem::path out;
  std::uint64_t seed = 1;
  bool quick = false;  // one short, small recording per scenario and split, for CI
  int jobs = 1;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct KseraDatasetSummary {
  std::size_t recordings = 0;
  double seconds = 0;
};

// The scenarios, in order.
const std::vector<std::string>& ksera_scenarios();

// Throws std::runtime_error (a missing photo names what provides it).
KseraDatasetSummary make_ksera_dataset(const KseraDatasetOptions& options);

}  // namespace percept::scene
