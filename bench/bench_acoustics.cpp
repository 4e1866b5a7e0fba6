// Room acoustics throughput: one RIR of a 6×5×3 m room at T60 0.4 s and 16 kHz, and 60 s of a moving
// (walking) or still source rendered to the robot head's two microphones. The target: at
// least 10× faster than real time on one core (counter `realtime_factor`, simulated s per wall s).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "acoustics/image_source.hpp"
#include "acoustics/renderer.hpp"

namespace {

using namespace percept::acoustics;

constexpr int kRate = 16000;
const ShoeboxRoom kRoom = ShoeboxRoom::from_t60({6, 5, 3}, 0.4, T60Formula::kImageLattice);
const std::vector<Vec3> kHead = {{2.9325, 2.0, 1.2}, {3.0675, 2.0, 1.2}};

void BM_Rir_6x5x3_T60_0_4s_16kHz(benchmark::State& state) {
  RirConfig config;
  config.sample_rate = kRate;
  const ImageSourceModel model(kRoom, config);
  std::size_t images = 0;
  std::vector<float> rir(model.length());
  for (auto _ : state) {
    std::fill(rir.begin(), rir.end(), 0.0f);
    images = model.add_rir({1.3, 3.6, 1.7}, kHead[0], rir);
    benchmark::DoNotOptimize(rir.data());
  }
  state.counters["images"] = static_cast<double>(images);
  state.counters["taps"] = static_cast<double>(model.length());
}
BENCHMARK(BM_Rir_6x5x3_T60_0_4s_16kHz)->Unit(benchmark::kMillisecond);

std::vector<float> noise(std::size_t n) {
  std::mt19937 rng(1);
  std::normal_distribution<float> g(0.0f, 0.3f);
  std::vector<float> x(n);
  for (float& v : x) v = g(rng);
  return x;
}

// range(0): 1 = walking at 1 m/s around the head, 0 = still; range(1): 0 = default backend, 1 = OpenCV.
void BM_Render60s_TwoMics(benchmark::State& state) {
  const double seconds = 60;
  const auto x = noise(static_cast<std::size_t>(seconds * kRate));
  const bool moving = state.range(0) != 0;
  const auto backend = state.range(1) != 0 ? percept::dsp::FftBackend::kOpenCv : percept::dsp::FftBackend::kDefault;
  const MovingSourceRenderer renderer(kRoom, RirConfig{}, RendererConfig{}, backend);
  // Walking 4 m across the room in front of the head and back, at 1 m/s.
  const PlacementAt walk = [&](double t) {
    const double phase = std::fmod(t, 8.0) / 8.0;  // 4 m out and back in 8 s
    const double along = phase < 0.5 ? 4 * phase * 2 : 4 * (1 - phase) * 2;
    const Vec3 source = moving ? Vec3{1.0 + along, 3.8, 1.5} : Vec3{1.0, 3.8, 1.5};
    return Placement{source, kHead};
  };
  RenderStats stats;
  for (auto _ : state) {
    auto y = renderer.render(x, walk, &stats);
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["realtime_factor"] = benchmark::Counter(seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rirs"] = static_cast<double>(stats.rirs);
  state.SetLabel(percept::dsp::fft_backend_name(backend));
}
BENCHMARK(BM_Render60s_TwoMics)->Args({1, 0})->Args({0, 0})->Args({1, 1})->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
