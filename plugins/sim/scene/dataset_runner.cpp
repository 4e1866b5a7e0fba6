#include "scene/dataset_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "scene/recording.hpp"

namespace percept::scene {

std::string path_from_to(const std::filesystem::path& target, const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  return fs::weakly_canonical(fs::absolute(target)).lexically_relative(fs::weakly_canonical(fs::absolute(dir))).generic_string();
}

namespace {

// A data set made again into the same folder (the full one after --quick, or one with fewer
// recordings) must not keep the earlier one's recordings: `percept train` and `compare` take every
// recording folder of a split. Only folders the simulator made (with conditions.json) are removed.
void remove_recordings_not_planned(const std::vector<PlannedRecording>& plan) {
  namespace fs = std::filesystem;
  std::set<fs::path> planned, splits;
  for (const auto& p : plan) {
    const fs::path dir = fs::absolute(p.dir).lexically_normal();
    planned.insert(dir);
    splits.insert(dir.parent_path());
  }
  for (const auto& split : splits) {
    std::error_code ec;
    if (!fs::is_directory(split, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& entry : fs::directory_iterator(split))
      if (entry.is_directory() && !planned.contains(entry.path().lexically_normal()) && fs::exists(entry.path() / "conditions.json"))
        stale.push_back(entry.path());
    for (const auto& dir : stale) {
      fs::remove_all(dir, ec);
      if (ec) throw std::runtime_error(fmt::format("cannot remove the earlier data set's recording '{}': {}", dir.string(), ec.message()));
    }
  }
}

}  // namespace

void simulate_planned(const std::vector<PlannedRecording>& plan, int jobs,
                      const std::function<void(std::size_t done, std::size_t total)>& progress) {
  remove_recordings_not_planned(plan);
  for (const auto& p : plan) {
    std::error_code ec;
    std::filesystem::create_directories(p.dir, ec);
    if (ec) throw std::runtime_error(fmt::format("cannot create '{}': {}", p.dir.string(), ec.message()));
    std::ofstream(p.dir / "scene.yaml", std::ios::binary | std::ios::trunc) << p.scene_text;
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr failure;
  auto work = [&] {
    while (true) {
      const std::size_t i = next++;
      if (i >= plan.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      try {
        simulate_recording(plan[i].dir / "scene.yaml", plan[i].dir, std::nullopt);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        return;
      }
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(d, plan.size());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::max(1, jobs); ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace percept::scene
