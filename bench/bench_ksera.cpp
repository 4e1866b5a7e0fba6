// KSERA localization throughput (issue 10, "Measurements"): the shipped pipelines/ksera_localization.yaml
// (two particle filters; the person's with all four cues and Sigma-Pi, the robot's with its known
// look from above and a search of the whole frame once a second) run by the real executor on one thread with cv::setNumThreads(1), on a
// synthetic ceiling recording (tests/tracking/synthetic_ceiling.hpp: textured floor, a walking
// person, a driving robot) at 320x240 and 640x480, with 500 and 2,000 particles per filter.
// Frames per second include decoding the MJPG video and writing the output files.
// Targets: >= 30 fps at 320x240 and >= 10 fps at 640x480 with 500 particles per filter.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "percept/camera/camera_model.hpp"
#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"
#include "synthetic_ceiling.hpp"

namespace {

using namespace percept;

constexpr int kFrames = 90;
const std::filesystem::path kRoot = std::filesystem::temp_directory_path() / "percept_bench_ksera_v2";

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry();
    reg->load_from({PERCEPT_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}

void run_pipeline(const std::filesystem::path& file, std::map<std::string, std::string> variables,
                  std::map<std::string, std::string> overrides = {}) {
  PipelineRequest request;
  request.path = file;
  request.variables = std::move(variables);
  request.overrides = std::move(overrides);
  LoadedPipeline loaded = load_pipeline(request);
  Graph graph = build_graph(loaded.file.name, loaded.nodes, registry());
  ExecutorOptions options;
  options.threads = 1;
  Executor(graph, options).run();
}

// The recording at `width` (320 or 640) and a shape network trained on it (speed does not depend on
// what the network learnt, only on its layout).
std::filesystem::path recording(int width) {
  auto dir = kRoot / std::to_string(width);
  if (std::filesystem::exists(dir / "shape_nn.yml")) return dir;
  testing::SyntheticCeiling scene;
  scene.scale = width / 320.0;
  scene.width = width;
  scene.height = width * 3 / 4;
  scene.frames = kFrames;
  scene.write(dir);
  // A ceiling pinhole over the synthetic floor, so that foot_point and the robot's template_cue do their work.
  scene.pinhole().save(dir / "ceiling_camera.yaml");
  std::ofstream(dir / "train.yaml")
      << "pipeline: train\nnodes:\n"
         "  video: {type: video_source, params: {source: \"${input}/ceiling.avi\", timestamps: fps, fps: 15, live: \"no\"}}\n"
         "  truth: {type: mot_source, params: {path: \"${input}/gt.txt\", fps: 15}}\n"
         "  trainer: {type: shape_nn_trainer, inputs: {image: video.image, truth: truth.tracks}, params: {path: \"${input}/shape_nn.yml\", "
         "patch: \"${patch}\", iterations: 50}}\n";
  run_pipeline(dir / "train.yaml", {{"input", dir.string()}, {"patch", std::to_string(width / 8)}});
  return dir;
}

void BM_KseraLocalization(benchmark::State& state) {
  cv::setNumThreads(1);
  const int width = static_cast<int>(state.range(0));
  const auto particles = std::to_string(state.range(1));
  const auto dir = recording(width);
  const auto out = kRoot / ("out_" + std::to_string(width) + "_" + particles);
  const std::string pipeline = std::string(PERCEPT_SOURCE_DIR) + "/pipelines/ksera_localization.yaml";
  for (auto _ : state)
    run_pipeline(pipeline,
                 {{"input", dir.string()},
                  {"out", out.string()},
                  {"camera", ""},  // the synthetic robot's speed is in pixels per second
                  {"robot_camera", (dir / "ceiling_camera.yaml").string()},
                  {"robot_template", std::string(PERCEPT_SOURCE_DIR) + "/config/ksera/robot_top.png"},
                  {"robot_template_width", std::to_string(testing::SyntheticCeiling::kRobotTemplateWidth)},
                  {"model", (dir / "shape_nn.yml").string()},
                  {"particles", particles},
                  {"patch", std::to_string(width / 8)},
                  {"nn_patch", std::to_string(width / 8)},  // as trained above: 80 px at 640x480, as shipped
                  {"box", std::to_string(width / 8)},
                  {"match_rule", "iou"}},  // the synthetic gt.txt has no floor points
                 {{"person_floor.camera", (dir / "ceiling_camera.yaml").string()}});
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(kFrames) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::to_string(width) + "x" + std::to_string(width * 3 / 4) + ", " + particles + " particles per filter");
}

BENCHMARK(BM_KseraLocalization)
    ->Args({320, 500})
    ->Args({320, 2000})
    ->Args({640, 500})
    ->Args({640, 2000})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
