// The moving-source renderer: a static source is the convolution with the RIR, a moving one follows
// the geometry sample by sample and glides between RIRs without clicks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "acoustics/image_source.hpp"
#include "acoustics/renderer.hpp"
#include "percept/dsp/convolution.hpp"

namespace percept::acoustics {
namespace {

constexpr int kRate = 16000;
constexpr double kC = 343.0;

const std::vector<Vec3> kHead = {{2.9325, 2.0, 1.2}, {3.0675, 2.0, 1.2}};  // left, right: 0.135 m apart on x

std::vector<float> noise(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 0.3f);
  std::vector<float> x(n);
  for (float& v : x) v = g(rng);
  return x;
}

// A sine with a 0.1-s raised-cosine onset, so the onset itself is no click.
std::vector<float> sine(double f, double seconds) {
  std::vector<float> x(static_cast<std::size_t>(seconds * kRate));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    const double ramp = t < 0.1 ? 0.5 - 0.5 * std::cos(std::numbers::pi * t / 0.1) : 1.0;
    x[i] = static_cast<float>(ramp * std::sin(2 * std::numbers::pi * f * t));
  }
  return x;
}

RirConfig config() {
  RirConfig c;
  c.sample_rate = kRate;
  c.speed_of_sound = kC;
  return c;
}

TEST(MovingSourceRenderer, StaticSourceIsTheConvolutionWithTheRir) {
  const auto room = ShoeboxRoom::from_t60({6, 5, 3}, 0.3, T60Formula::kImageLattice);
  const ImageSourceModel model(room, config());
  const Vec3 source{1.5, 3.2, 1.4};
  const auto x = noise(24000, 1);
  for (int early_max_order : {2, -1}) {
    RendererConfig rc;
    rc.early_max_order = early_max_order;
    const MovingSourceRenderer renderer(room, config(), rc);
    RenderStats stats;
    const auto y = renderer.render(x, Trajectory::fixed(source), kHead, &stats);
    ASSERT_EQ(y.size(), 2u);
    // One RIR per part and microphone: an unchanged placement reuses its RIR.
    EXPECT_EQ(stats.rirs, early_max_order < 0 ? 2u : 4u);
    for (std::size_t m = 0; m < 2; ++m) {
      const auto full = dsp::fft_convolve(x, model.rir(source, kHead[m]));
      ASSERT_EQ(y[m].size(), x.size());
      double worst = 0, peak = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double expected = full[i + model.lead()];  // the renderer removes the RIR's lead
        worst = std::max(worst, std::fabs(y[m][i] - expected));
        peak = std::max(peak, std::fabs(expected));
      }
      EXPECT_LT(worst, 1e-4 * peak) << "microphone " << m << ", early_max_order " << early_max_order;
    }
  }
}

TEST(MovingSourceRenderer, MovingSourceFollowsTheGeometry) {
  // Anechoic, the source recedes from the microphone at 1 m/s: y(t) = x(t − r(t)/c) / (4π·r(t)).
  const auto room = ShoeboxRoom::from_absorption({10, 8, 4}, 1.0);
  RirConfig rc = config();
  rc.high_pass = false;
  const MovingSourceRenderer renderer(room, rc);
  const double f = 300, seconds = 2;
  std::vector<float> x(static_cast<std::size_t>(seconds * kRate));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(std::sin(2 * std::numbers::pi * f * i / kRate));
  const Vec3 mic{2, 4, 2};
  auto r = [](double t) { return 1.0 + t; };
  // Moving the source away, or the microphone away from a still source, is the same geometry.
  const auto moving_source = renderer.render(x, Trajectory({0, seconds}, {{3, 4, 2}, {5, 4, 2}}), std::vector<Vec3>{mic});
  const auto moving_mic = renderer.render(x, [](double t) { return Placement{{4, 4, 2}, {{3 - t, 4, 2}}}; });
  for (const auto* y : {&moving_source[0], &moving_mic[0]}) {
    double err = 0, ref = 0;
    for (std::size_t i = kRate / 10; i < x.size() - kRate / 10; ++i) {
      const double t = static_cast<double>(i) / kRate;
      const double expected = std::sin(2 * std::numbers::pi * f * (t - r(t) / kC)) / (4 * std::numbers::pi * r(t));
      err += ((*y)[i] - expected) * ((*y)[i] - expected);
      ref += expected * expected;
    }
    EXPECT_LT(std::sqrt(err / ref), 0.01);
    std::printf("moving source vs x(t − r(t)/c)/(4πr): relative RMS error %.2e\n", std::sqrt(err / ref));
  }
}

// Over 10-ms windows: the largest |second difference| relative to the local amplitude. A sine of
// angular frequency ω has |Δ²y| = 4·sin²(ω/2)·|y|; a click adds a spike.
double worst_curvature(const std::vector<float>& y, std::size_t from, std::size_t to) {
  double worst = 0;
  for (std::size_t w = from; w + 160 <= to; w += 160) {
    double amplitude = 0, curvature = 0;
    for (std::size_t i = w - 160; i < w + 320; ++i) amplitude = std::max(amplitude, static_cast<double>(std::fabs(y[i])));
    for (std::size_t i = w; i < w + 160; ++i)
      curvature = std::max(curvature, static_cast<double>(std::fabs(y[i + 1] - 2 * y[i] + y[i - 1])));
    worst = std::max(worst, curvature / amplitude);
  }
  return worst;
}

TEST(MovingSourceRenderer, WalkingSourceRendersWithoutClicks) {
  const auto room = ShoeboxRoom::from_t60({6, 5, 3}, 0.4, T60Formula::kImageLattice);
  const MovingSourceRenderer renderer(room, config());
  const double f = 150, seconds = 3.6;
  const auto x = sine(f, seconds);
  const Trajectory walk({0, seconds}, {{1.5, 1.5, 1.6}, {4.5, 3.5, 1.6}});  // 3.6 m in 3.6 s
  const auto y = renderer.render(x, walk, kHead);
  const double w = 2 * std::numbers::pi * f / kRate, sine_curvature = 4 * std::sin(w / 2) * std::sin(w / 2);
  const std::size_t from = kRate / 2, to = x.size() - kRate / 10;
  for (std::size_t m = 0; m < 2; ++m) {
    const double moving = worst_curvature(y[m], from, to);
    std::printf("microphone %zu: worst |Δ²y|/amplitude %.5f (a steady sine: %.5f)\n", m, moving, sine_curvature);
    EXPECT_LT(moving, 1.5 * sine_curvature) << "microphone " << m;
  }
  // What a click looks like: switching RIRs at one block boundary without a cross-fade, between the
  // placements of two consecutive anchors, is caught by the same measure.
  const std::size_t boundary = 256 * 40;
  const auto before = renderer.render(x, Trajectory::fixed(walk.at((boundary - 256.0) / kRate)), kHead);
  const auto after = renderer.render(x, Trajectory::fixed(walk.at(static_cast<double>(boundary) / kRate)), kHead);
  std::vector<float> spliced(before[0].begin(), before[0].begin() + static_cast<std::ptrdiff_t>(boundary));
  spliced.insert(spliced.end(), after[0].begin() + static_cast<std::ptrdiff_t>(boundary), after[0].end());
  const double click = worst_curvature(spliced, boundary - 160, boundary + 320);
  std::printf("hard switch at one block boundary: |Δ²y|/amplitude %.5f\n", click);
  EXPECT_GT(click, 3 * sine_curvature);
}

TEST(MovingSourceRenderer, SameInputGivesBitIdenticalOutput) {
  const auto room = ShoeboxRoom::from_t60({6, 5, 3}, 0.3, T60Formula::kImageLattice);
  const auto x = noise(20000, 5);
  const Trajectory walk({0, 1.25}, {{1.5, 1.5, 1.6}, {2.5, 3.0, 1.6}});
  const MovingSourceRenderer a(room, config()), b(room, config());
  const auto ya = a.render(x, walk, kHead), ya2 = a.render(x, walk, kHead), yb = b.render(x, walk, kHead);
  for (std::size_t m = 0; m < 2; ++m) {
    EXPECT_EQ(std::memcmp(ya[m].data(), ya2[m].data(), x.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(ya[m].data(), yb[m].data(), x.size() * sizeof(float)), 0);
  }
}

TEST(MovingSourceRenderer, BackendsAgree) {
  if (!dsp::fft_backend_available(dsp::FftBackend::kFftw)) GTEST_SKIP() << "built without FFTW";
  const auto room = ShoeboxRoom::from_t60({6, 5, 3}, 0.3, T60Formula::kImageLattice);
  const auto x = noise(12000, 6);
  const Trajectory walk({0, 0.75}, {{1.5, 1.5, 1.6}, {2.0, 2.0, 1.6}});
  const auto a = MovingSourceRenderer(room, config(), {}, dsp::FftBackend::kFftw).render(x, walk, kHead);
  const auto b = MovingSourceRenderer(room, config(), {}, dsp::FftBackend::kOpenCv).render(x, walk, kHead);
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max(worst, static_cast<double>(std::fabs(a[0][i] - b[0][i])));
    peak = std::max(peak, static_cast<double>(std::fabs(a[0][i])));
  }
  EXPECT_LT(worst, 1e-4 * peak);
}

TEST(MovingSourceRenderer, RejectsAChangingMicrophoneCount) {
  const MovingSourceRenderer renderer(ShoeboxRoom::from_absorption({6, 5, 3}, 1.0), config());
  const auto x = noise(2000, 7);
  EXPECT_THROW(renderer.render(x,
                               [](double t) {
                                 return t < 0.05 ? Placement{{1, 1, 1}, {{2, 2, 1}}} : Placement{{1, 1, 1}, {{2, 2, 1}, {2, 3, 1}}};
                               }),
               std::invalid_argument);
  EXPECT_THROW(Trajectory({0, 0}, {{1, 1, 1}, {2, 2, 2}}), std::invalid_argument);
}

}  // namespace
}  // namespace percept::acoustics
