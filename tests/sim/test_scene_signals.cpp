// The scene simulator's signal building blocks against analytic expectations: diffuse noise has the
// coherence sin(ωd/c)/(ωd/c) (or J0) between microphones d apart, the resampler reproduces a sine at
// the new rate and removes what lies above the new Nyquist frequency, silence trimming finds a burst
// to the 10-ms frame, and the random streams are the same on every run.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "percept/dsp/fft.hpp"
#include "scene/diffuse_noise.hpp"
#include "scene/random.hpp"
#include "scene/resample.hpp"
#include "scene/voices.hpp"

namespace percept::scene {
namespace {

constexpr int kRate = 16000;
constexpr double kC = 343.0;

// Welch estimate of the real part of the coherence between two signals, per bin of a 512-point FFT.
// One bin's estimate from 20 s still scatters by ~0.03, so tests average 9 neighbouring bins.
std::vector<double> coherence(const std::vector<float>& a, const std::vector<float>& b) {
  constexpr std::size_t n = 512;
  dsp::RealFft fft(n);
  std::vector<float> fa(n), fb(n);
  std::vector<std::complex<float>> xa(fft.bins()), xb(fft.bins());
  std::vector<std::complex<double>> cross(fft.bins());
  std::vector<double> pa(fft.bins()), pb(fft.bins());
  for (std::size_t s = 0; s + n <= a.size(); s += n / 2) {
    for (std::size_t i = 0; i < n; ++i) {
      const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / n);
      fa[i] = static_cast<float>(w * a[s + i]);
      fb[i] = static_cast<float>(w * b[s + i]);
    }
    fft.forward(fa, xa);
    fft.forward(fb, xb);
    for (std::size_t k = 0; k < fft.bins(); ++k) {
      cross[k] += std::complex<double>(xa[k]) * std::conj(std::complex<double>(xb[k]));
      pa[k] += std::norm(std::complex<double>(xa[k]));
      pb[k] += std::norm(std::complex<double>(xb[k]));
    }
  }
  std::vector<double> out(fft.bins());
  for (std::size_t k = 0; k < fft.bins(); ++k) out[k] = cross[k].real() / std::sqrt(pa[k] * pb[k]);
  return out;
}

TEST(DiffuseNoise, CoherenceIsTheSphericalSincAtEveryPairDistance) {
  // A 4-microphone square of side 0.135 m: pairs at 0.135 m and at the diagonal, 0.191 m.
  const double h = 0.0675;
  const std::vector<Vec3> mics = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
  Rng rng(17);
  const auto y = diffuse_noise(mics, 20 * kRate, kRate, kC, DiffuseField::kSpherical, NoiseSpectrum::kWhite, rng);
  ASSERT_EQ(y.size(), 4u);
  for (auto [i, j] : {std::pair<int, int>{0, 1}, {0, 2}, {1, 3}}) {
    const double d = acoustics::distance(mics[static_cast<std::size_t>(i)], mics[static_cast<std::size_t>(j)]);
    const auto g = coherence(y[static_cast<std::size_t>(i)], y[static_cast<std::size_t>(j)]);
    for (double f : {250.0, 1000.0, 1500.0, 2500.0, 4000.0, 6000.0}) {
      const auto k = static_cast<std::size_t>(f * 512 / kRate);
      double measured = 0, expected = 0;
      for (std::size_t b = k - 4; b <= k + 4; ++b) {
        const double x = 2 * std::numbers::pi * (static_cast<double>(b) * kRate / 512) * d / kC;
        measured += g[b] / 9;
        expected += std::sin(x) / x / 9;
      }
      EXPECT_NEAR(measured, expected, 0.05) << "pair " << i << "-" << j << " (" << d << " m) at " << f << " Hz";
    }
  }
  double power = 0;
  for (const auto& ch : y)
    for (float v : ch) power += static_cast<double>(v) * v;
  EXPECT_NEAR(power / (4.0 * 20 * kRate), 1.0, 1e-6) << "unit mean power";
}

TEST(DiffuseNoise, CylindricalFieldHasBesselCoherence) {
  const std::vector<Vec3> mics = {{-0.1, 0, 0}, {0.1, 0, 0}};
  Rng rng(18);
  const auto y = diffuse_noise(mics, 20 * kRate, kRate, kC, DiffuseField::kCylindrical, NoiseSpectrum::kPink, rng);
  const auto g = coherence(y[0], y[1]);
  for (double f : {500.0, 1200.0, 2000.0, 3500.0}) {
    const auto k = static_cast<std::size_t>(f * 512 / kRate);
    double measured = 0, expected = 0;
    for (std::size_t b = k - 4; b <= k + 4; ++b) {
      const double x = 2 * std::numbers::pi * (static_cast<double>(b) * kRate / 512) * 0.2 / kC;
      measured += g[b] / 9;
      expected += std::cyl_bessel_j(0.0, x) / 9;
    }
    EXPECT_NEAR(measured, expected, 0.05) << f << " Hz";
  }
}

TEST(DiffuseNoise, JacobiEigenvectorsDiagonalizeTheMatrix) {
  std::vector<double> a = {4, 1, 2, 1, 3, 0.5, 2, 0.5, 5}, v;
  const std::vector<double> original = a;
  symmetric_eigen(a, v, 3);
  // A·v_k = λ_k·v_k for every column k.
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t i = 0; i < 3; ++i) {
      double av = 0;
      for (std::size_t j = 0; j < 3; ++j) av += original[i * 3 + j] * v[j * 3 + k];
      EXPECT_NEAR(av, a[k * 3 + k] * v[i * 3 + k], 1e-12);
    }
  EXPECT_NEAR(a[0] + a[4] + a[8], 12.0, 1e-12) << "the trace is kept";
}

TEST(Resample, SineKeepsItsFrequencyAndAmplitude) {
  const int from = 22050;
  std::vector<float> x(from);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(0.5 * std::sin(2 * std::numbers::pi * 1000.0 * static_cast<double>(i) / from));
  const auto y = resample(x, from, kRate);
  ASSERT_EQ(y.size(), static_cast<std::size_t>(kRate));
  double worst = 0;
  for (std::size_t n = 2000; n < y.size() - 2000; ++n)  // away from the edges the kernel overhangs
    worst = std::max(worst, std::fabs(y[n] - 0.5 * std::sin(2 * std::numbers::pi * 1000.0 * static_cast<double>(n) / kRate)));
  EXPECT_LT(worst, 1e-3);
}

TEST(Resample, ToneAboveTheNewNyquistIsRemoved) {
  const int from = 44100;
  std::vector<float> x(from);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(std::sin(2 * std::numbers::pi * 11000.0 * static_cast<double>(i) / from));
  const auto y = resample(x, from, kRate);
  EXPECT_LT(rms(std::span<const float>(y).subspan(2000, y.size() - 4000)), 1e-3) << "11 kHz cannot exist at 16 kHz: it must not alias";
}

TEST(Voices, VoicedSpanFindsTheBurstToTheFrame) {
  std::vector<float> x(kRate, 0.0f);
  for (std::size_t i = 4000; i < 9000; ++i) x[i] = (i % 7 < 3) ? 0.3f : -0.2f;
  const auto [first, last] = voiced_span(x, kRate);
  EXPECT_EQ(first, 4000u) << "frames of 160 samples: 4000 starts frame 25";
  EXPECT_EQ(last, 9120u) << "the burst ends inside frame 56, which ends at 9120";
}

TEST(Random, StreamsAreReproducibleAndNamedStreamsDiffer) {
  Rng a(derive_seed(7, "noise/0/sensor")), b(derive_seed(7, "noise/0/sensor")), c(derive_seed(7, "noise/1/sensor"));
  double sum = 0, squares = 0;
  bool differ = false;
  for (int i = 0; i < 100000; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differ = differ || x != c.normal();
    sum += x;
    squares += x * x;
  }
  EXPECT_TRUE(differ);
  EXPECT_NEAR(sum / 1e5, 0.0, 0.02);
  EXPECT_NEAR(squares / 1e5, 1.0, 0.02);
}

}  // namespace
}  // namespace percept::scene
