// GCC-PHAT throughput (issue 5, "Measurements"): windows per second of the GCC core on one core in
// steady state (FFT plans made before timing), at interpolation factor 1 (the parabola alone) and 16;
// and the real-time factor of wav_source → gcc_phat → energy_gate → doa_histogram through the real
// executor and plugins on a 60-minute stereo 16-kHz file, generated once into /tmp. The windows of the
// first benchmark are 64 of that file's, which bench/gcc_phat_numpy.py reads too
// (bench/run_gcc_bench.sh runs both and prints the ratio).
#include <benchmark/benchmark.h>
#include <sndfile.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "gcc.hpp"
#include "percept/runtime/executor.hpp"
#include "percept/runtime/pipeline.hpp"
#include "percept/runtime/registry.hpp"

namespace {

using namespace percept;

constexpr int kRate = 16000, kWindow = 1024, kHop = 512;
constexpr std::int64_t kFrames = 60LL * 60 * kRate;
constexpr int kDelay = 3;             // samples channel 0 lags channel 1: a source at ≈ 61.6°
constexpr std::size_t kWindows = 64;  // distinct windows cycled through (512 kB: in cache, as a frame just read is)

std::string long_file() {
  const char* env = std::getenv("PERCEPT_BENCH_WAV");
  return env != nullptr ? env : "/tmp/percept_bench_60min_stereo_16k_v2.wav";
}

// 60 minutes, 16-bit: a quiet first second (the gate's calibration), then three seconds of a broadband
// source for every quiet one, so the gate both opens and closes. Reused when it is already there.
void ensure_long_file() {
  const std::string path = long_file();
  SF_INFO info{};
  if (SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info)) {
    sf_close(f);
    if (info.frames == kFrames && info.channels == 2 && info.samplerate == kRate) return;
  }
  info = SF_INFO{};
  info.samplerate = kRate;
  info.channels = 2;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  if (f == nullptr) throw std::runtime_error("cannot write " + path + ": " + sf_strerror(nullptr));
  std::mt19937 rng(7);
  auto gauss = [&] {
    const double u = (rng() + 0.5) / 4294967296.0, v = (rng() + 0.5) / 4294967296.0;
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
  };
  std::vector<double> history(kDelay + 1, 0.0);  // source samples, newest last
  std::vector<short> chunk(2 * kRate);
  for (std::int64_t second = 0; second < kFrames / kRate; ++second) {
    const bool loud = second >= 1 && second % 4 != 0;
    for (int i = 0; i < kRate; ++i) {
      history.erase(history.begin());
      history.push_back(loud ? 0.1 * gauss() : 0.0);
      const double left = history.front() + 0.001 * gauss(), right = history.back() + 0.001 * gauss();
      chunk[2 * static_cast<std::size_t>(i)] = static_cast<short>(std::lround(std::clamp(left, -1.0, 1.0) * 32767));
      chunk[2 * static_cast<std::size_t>(i) + 1] = static_cast<short>(std::lround(std::clamp(right, -1.0, 1.0) * 32767));
    }
    sf_writef_short(f, chunk.data(), kRate);
  }
  sf_close(f);
}

// kWindows windows (hop 512) from 1 s on, all of the source, planar, as wav_source would emit them.
constexpr std::size_t kFirstWindowSample = kRate;
const std::vector<std::vector<float>>& windows() {
  static const std::vector<std::vector<float>> w = [] {
    ensure_long_file();
    SF_INFO info{};
    SNDFILE* f = sf_open(long_file().c_str(), SFM_READ, &info);
    const std::size_t n = (kWindows - 1) * kHop + kWindow;
    std::vector<float> data(2 * n);
    sf_seek(f, static_cast<sf_count_t>(kFirstWindowSample), SEEK_SET);
    sf_readf_float(f, data.data(), static_cast<sf_count_t>(n));
    sf_close(f);
    std::vector<std::vector<float>> out(kWindows, std::vector<float>(2 * kWindow));
    for (std::size_t k = 0; k < kWindows; ++k)
      for (int c = 0; c < 2; ++c)
        for (int i = 0; i < kWindow; ++i)
          out[k][static_cast<std::size_t>(c * kWindow + i)] =
              data[2 * (k * kHop + static_cast<std::size_t>(i)) + static_cast<std::size_t>(c)];
    return out;
  }();
  return w;
}

// range(0): interpolation factor. One iteration: taper + 2 forward FFTs, the PHAT cross-spectrum, the
// inverse FFT (N·factor points), the peak search over |lag| ≤ d/c, the parabola and θ = arccos(c·τ/d).
void BM_GccPhatWindow(benchmark::State& state) {
  const auto& w = windows();
  audio::GccOptions options;
  options.interpolation = static_cast<int>(state.range(0));
  options.max_lag_samples = 0.135 / 343.0 * kRate;
  audio::Gcc gcc(kWindow, kRate, options);  // plans made here, outside the timed loop
  std::size_t k = 0;
  double lag_sum = 0, azimuth = 0;
  for (auto _ : state) {
    const auto& x = w[k];
    gcc.analyze({std::span<const float>(x.data(), kWindow), std::span<const float>(x.data() + kWindow, kWindow)},
                static_cast<double>(k) * kWindow / kRate);
    const audio::LagEstimate e = gcc.lag(0, 1);
    azimuth = std::acos(std::clamp(343.0 * e.lag_samples / kRate / 0.135, -1.0, 1.0));
    benchmark::DoNotOptimize(azimuth);
    lag_sum += e.lag_samples;
    k = (k + 1) % kWindows;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["windows_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["us_per_window"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["mean_lag"] = lag_sum / static_cast<double>(state.iterations());
}
BENCHMARK(BM_GccPhatWindow)->Arg(1)->Arg(16)->MinTime(2.0);

Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry();  // kept for the process: plugin objects must not outlive their library
    reg->load_from({PERCEPT_PLUGIN_DIR});
    return reg;
  }();
  return *r;
}

// range(0): gcc_phat's interpolation factor. One run of the whole hour on one thread.
void BM_BranchRealTimeFactor60min(benchmark::State& state) {
  ensure_long_file();
  const auto dir = std::filesystem::temp_directory_path() / "percept_bench_gcc";
  std::filesystem::create_directories(dir);
  const auto yaml = dir / "branch.yaml";
  std::ofstream(yaml) << "pipeline: bench_branch\nnodes:\n"
                         "  mic: {type: wav_source, params: {path: \""
                      << long_file()
                      << "\", window: 1024, hop: 512}}\n"
                         "  doa: {type: gcc_phat, inputs: {frames: mic.frames}, params: {interpolation: "
                      << state.range(0)
                      << "}}\n"
                         "  gate: {type: energy_gate, inputs: {frames: mic.frames}}\n"
                         "  hist: {type: doa_histogram, inputs: {direction: doa.direction, voice: gate.voice}}\n";
  PipelineRequest request;
  request.path = yaml;
  request.variables["out"] = dir.string();
  const LoadedPipeline loaded = load_pipeline(request);
  const Graph graph = build_graph(loaded.file.name, loaded.nodes, registry());
  double seconds = 0, cpu_seconds = 0;
  std::int64_t histograms = 0;
  for (auto _ : state) {
    Executor executor(graph, ExecutorOptions{});  // one thread
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const RunSummary summary = executor.run();
    cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& n : summary.nodes)
      if (n.name == "hist") histograms = n.packets_out;
  }
  // Wall time, and the process's CPU time: on a machine others share, the second is the one-core cost.
  state.counters["realtime_factor"] = static_cast<double>(kFrames) / kRate / seconds;
  state.counters["realtime_factor_cpu"] = static_cast<double>(kFrames) / kRate / cpu_seconds;
  state.counters["histograms"] = static_cast<double>(histograms);
  state.counters["windows"] = static_cast<double>((kFrames - kWindow) / kHop + 1);
}
BENCHMARK(BM_BranchRealTimeFactor60min)->Arg(1)->Arg(16)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
