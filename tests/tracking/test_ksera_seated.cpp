// The shipped ksera_localization.yaml (motion cue alone) on the simulator's seated scene
// (config/scenes/ksera_moving_sitting.yaml): while the target sits in the armchair, its floor position
// is within the 0.3 m gate of the simulator's truth. The counter-check: placed at the feet instead
// (foot_point's seated rule off), it is not, since a seated person's feet are half a metre ahead.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim/scene_test_support.hpp"
#include "tracking/mot_file.hpp"

namespace percept::scene {
namespace {

namespace fs = std::filesystem;
using test_support::show;

// A MOTChallenge file's id-1 rows: frame -> floor point.
std::map<int, std::pair<double, double>> floor_points(const fs::path& file) {
  std::map<int, std::pair<double, double>> out;
  for (const tracking::MotRow& row : tracking::read_mot_file(file.string()))
    if (row.id == 1) out[row.frame] = {row.x, row.y};
  return out;
}

class KseraSeated : public test_support::SceneTest {
 protected:
  // The share of the frames from 20 s to 37 s (the target sits from 19 s to 38 s) whose track is
  // within 0.3 m of the truth.
  double seated_within_gate(const std::string& extra) {
    const fs::path run = dir_ / ("run" + std::to_string(runs_++));
    const fs::path source(PERCEPT_SOURCE_DIR);
    const auto r = percept(
        fmt::format("run '{}' --variant motion_only --set input='{}' --set model='{}' --set robot_template='{}' {} --out '{}' --quiet",
                    (source / "pipelines" / "ksera_localization.yaml").string(), recording().string(),
                    (source / "config" / "ksera" / "shape_nn.yml").string(), (source / "config" / "ksera" / "robot_top.png").string(),
                    extra, run.string()));
    if (r.code != 0) ADD_FAILURE() << show(r);
    const auto truth = floor_points(recording() / "gt.txt"), tracks = floor_points(run / "tracks.txt");
    int frames = 0, within = 0;
    for (const auto& [frame, at] : truth) {
      const double t = (frame - 1) / 15.0;
      if (t < 20 || t > 37) continue;
      ++frames;
      const auto it = tracks.find(frame);
      if (it != tracks.end() && std::hypot(it->second.first - at.first, it->second.second - at.second) < 0.3) ++within;
    }
    EXPECT_GT(frames, 200);
    return frames > 0 ? static_cast<double>(within) / frames : 0.0;
  }
  fs::path recording() {
    const fs::path rec = dir_ / "recording";
    if (!fs::exists(rec / "gt.txt")) {
      const auto r =
          percept(fmt::format("simulate '{}' --out '{}'",
                              (fs::path(PERCEPT_SOURCE_DIR) / "config" / "scenes" / "ksera_moving_sitting.yaml").string(), rec.string()));
      if (r.code != 0) ADD_FAILURE() << show(r);
    }
    return rec;
  }
  int runs_ = 0;
};

TEST_F(KseraSeated, ASeatedTargetIsPlacedWhereItSitsNotAtItsFeet) {
  EXPECT_GE(seated_within_gate(""), 0.8);
  EXPECT_LE(seated_within_gate("--set person_floor.seated_below=0"), 0.2);
}

}  // namespace
}  // namespace percept::scene
