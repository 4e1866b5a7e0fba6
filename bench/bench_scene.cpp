// Scene simulation throughput, the issue's measurement: simulated seconds per second for a 60-s scene
// (the robot head's 2 microphones, a 6×5×3 m room at T60 0.4 s), from the parsed scene to the written
// recording folder; with range(1) = 1 also the head camera (640×480 at 30 fps, day lighting, the home
// background, four clutter objects, video.avi, faces.csv: issue 6's head scene). A speaker talks the six CMU ARCTIC utterances in turn,
// standing still or walking across the room at 1 m/s; the dishes recording plays from a corner, with diffuse and sensor noise (the audio
// data set's mix at 10 dB). Target: at least 10× real time on one core (the simulator is single-threaded; counter `realtime_factor` is per
// CPU second). BM_CeilingScene60s_640x480_15fps is issue 6's ceiling scene (below).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "scene/recording.hpp"
#include "scene/scene_parser.hpp"
#include "scene/simulation.hpp"
#include "scene/voices.hpp"

namespace {

namespace fs = std::filesystem;
using namespace percept::scene;

const fs::path kData = fs::path(PERCEPT_SOURCE_DIR) / ".." / "shared" / "data";

// The scene file: utterances back to back with 0.6-s pauses from 1.5 s to the end of the minute.
fs::path write_scene(const fs::path& dir, bool walking, bool camera) {
  const char* names[] = {"aew_a0001", "aew_a0002", "aew_a0003", "axb_a0004", "axb_a0005", "axb_a0006"};
  std::string utterances;
  double t = 1.5;
  for (int i = 0; t < 56.0; ++i) {
    const fs::path f = kData / "audio" / "speech" / fmt::format("cmu_arctic_us_{}.wav", names[i % 6]);
    Utterance u;
    u.voice.file = f;
    const double length = static_cast<double>(load_utterance(u, 16000).size()) / 16000.0;
    utterances += fmt::format("      - {{start: {:.3f}, file: '{}'}}\n", t, f.string());
    t += length + 0.6;
  }
  // Walking 4 m along the room in front of the head and back, at 1 m/s.
  std::string placement = "    position: [1.5, 3.8, 1.2]\n";
  if (walking) {
    placement = "    trajectory:\n";
    for (int k = 0; k <= 15; ++k) placement += fmt::format("      - {{t: {}, position: [{}, 3.8, 1.2]}}\n", 4 * k, k % 2 == 0 ? 1.0 : 5.0);
  }
  const std::string text =
      fmt::format(R"yaml(scene: bench_{}
seed: 1
duration: 60
room: {{size: [6, 5, 3], t60: 0.4}}
head: {{position: [3, 2, 1.2]}}
microphones: {{preset: robot_head}}
people:
  - name: speaker
{}    utterances:
{}noise:
  - {{type: point, file: '{}', position: [5.5, 0.5, 1.0], offset: 10, snr_db: 13.0103}}
  - {{type: diffuse, snr_db: 15.2288}}
  - {{type: sensor, snr_db: 16.9897}}
)yaml",
                  walking ? "walking" : "still", placement, utterances, (kData / "audio" / "noise" / "doing_the_dishes.wav").string());
  const std::string video =
      "camera: {image_size: [640, 480], fps: 30, horizontal_fov: 60}\nlighting: day\nbackground: {image: home}\nclutter: {count: 4}\n";
  const fs::path path = dir / fmt::format("{}{}.yaml", walking ? "walking" : "still", camera ? "_camera" : "");
  std::ofstream(path) << text << (camera ? video : "");
  return path;
}
// range(0): 1 = the speaker walks, 0 = stands still; range(1): 1 = with the head camera.
void BM_Scene60s_TwoMics_T60_0_4s(benchmark::State& state) {
  if (!fs::exists(kData / "audio" / "noise" / "doing_the_dishes.wav")) {
    state.SkipWithError("the shared data (../shared/data) is absent");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / fmt::format("percept_bench_scene_{}", ::getpid());
  fs::create_directories(dir);
  const bool camera = state.range(1) != 0;
  if (camera && !fs::exists("/usr/share/doc/opencv-doc/examples/data/home.jpg")) {
    state.SkipWithError("opencv-doc's sample photos are absent");
    return;
  }
  const Scene scene = read_scene(write_scene(dir, state.range(0) != 0, camera));
  double seconds = 0;
  for (auto _ : state) {
    const Simulation sim = simulate(scene, 1);
    write_recording(scene, sim, 1, dir / "recording");
    seconds += sim.duration;
  }
  fs::remove_all(dir);
  state.counters["realtime_factor"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
  state.SetLabel(std::string(state.range(0) != 0 ? "walking" : "still") + (camera ? ", head camera 640x480 at 30 fps" : ""));
}
BENCHMARK(BM_Scene60s_TwoMics_T60_0_4s)->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})->Unit(benchmark::kSecond)->Iterations(1);

// Issue 6's ceiling scene: 60 s of the KSERA preset config/scenes/ksera_distracter.yaml (640×480
// fish-eye at 15 fps, day light with the sunlit window patch, four pieces of furniture, the target
// and a distracter walking, the robot driving its schedule), from the parsed scene to ceiling.avi,
// gt.txt, robot_pose.csv and the rest written. Target: faster than real time on one core.
void BM_CeilingScene60s_640x480_15fps(benchmark::State& state) {
  if (!fs::exists("/usr/share/doc/opencv-doc/examples/data/board.jpg")) {
    state.SkipWithError("opencv-doc's sample photos are absent");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / fmt::format("percept_bench_ceiling_{}", ::getpid());
  const Scene scene = read_scene(fs::path(PERCEPT_SOURCE_DIR) / "config" / "scenes" / "ksera_distracter.yaml");
  double seconds = 0;
  for (auto _ : state) {
    const Simulation sim = simulate(scene, scene.seed);
    write_recording(scene, sim, scene.seed, dir);
    seconds += sim.duration;
  }
  fs::remove_all(dir);
  state.counters["realtime_factor"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
  state.SetLabel("ceiling camera 640x480 at 15 fps, two people, robot, fish-eye");
}
BENCHMARK(BM_CeilingScene60s_640x480_15fps)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
