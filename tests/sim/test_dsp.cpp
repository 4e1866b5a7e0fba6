// The FFT interface and FFT convolution, against the DFT and convolution sums computed directly in
// double precision.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstring>
#include <numbers>
#include <random>
#include <vector>

#include "percept/dsp/convolution.hpp"
#include "percept/dsp/fft.hpp"
#include "random_signal.hpp"

namespace percept::dsp {
namespace {

using testing::random_signal;

std::vector<std::complex<double>> direct_dft(const std::vector<float>& x) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n / 2 + 1);
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::complex<double> sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // (k·i) mod n keeps the angle small, so the reference itself is accurate to ~1e-15.
      const double angle = -2.0 * std::numbers::pi * static_cast<double>((k * i) % n) / static_cast<double>(n);
      sum += static_cast<double>(x[i]) * std::complex<double>(std::cos(angle), std::sin(angle));
    }
    out[k] = sum;
  }
  return out;
}

std::vector<double> direct_convolution(const std::vector<float>& a, const std::vector<float>& b) {
  std::vector<double> y(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) y[i + j] += static_cast<double>(a[i]) * b[j];
  return y;
}

std::vector<FftBackend> backends() {
  std::vector<FftBackend> out{FftBackend::kOpenCv};
  if (fft_backend_available(FftBackend::kFftw)) out.push_back(FftBackend::kFftw);
  return out;
}

const std::size_t kSizes[] = {1, 2, 3, 5, 8, 12, 15, 17, 64, 100, 243, 1000, 1024, 2187};

TEST(RealFft, ForwardMatchesTheDirectDftForEverySizeAndBackend) {
  for (FftBackend backend : backends()) {
    for (std::size_t n : kSizes) {
      const auto x = random_signal(n, static_cast<unsigned>(n));
      RealFft fft(n, backend);
      ASSERT_EQ(fft.bins(), n / 2 + 1);
      std::vector<std::complex<float>> spectrum(fft.bins());
      fft.forward(x, spectrum);
      const auto expected = direct_dft(x);
      // Single-precision rounding grows like ε·log n·‖x‖; ‖x‖ ≤ √n here.
      const double tolerance = 2e-6 * std::sqrt(static_cast<double>(n)) * (1 + std::log2(static_cast<double>(n)));
      for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_NEAR(spectrum[k].real(), expected[k].real(), tolerance) << fft_backend_name(backend) << " n=" << n << " k=" << k;
        EXPECT_NEAR(spectrum[k].imag(), expected[k].imag(), tolerance) << fft_backend_name(backend) << " n=" << n << " k=" << k;
      }
    }
  }
}

TEST(RealFft, InverseUndoesForward) {
  for (FftBackend backend : backends()) {
    for (std::size_t n : kSizes) {
      const auto x = random_signal(n, 100 + static_cast<unsigned>(n));
      RealFft fft(n, backend);
      std::vector<std::complex<float>> spectrum(fft.bins());
      std::vector<float> back(n);
      fft.forward(x, spectrum);
      fft.inverse(spectrum, back);
      for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(back[i], x[i], 2e-6 * (1 + std::log2(static_cast<double>(n)))) << n;
    }
  }
}

TEST(RealFft, InverseOfOneBinIsACosine) {
  // x[i] = cos(2π·k·i/N + φ) has X[k] = N/2·e^{iφ} and nothing else on 0 < k < N/2.
  for (FftBackend backend : backends()) {
    const std::size_t n = 360, k = 7;
    const double phase = 0.3;
    RealFft fft(n, backend);
    std::vector<std::complex<float>> spectrum(fft.bins(), 0.0f);
    spectrum[k] = std::polar(static_cast<float>(n) / 2.0f, static_cast<float>(phase));
    // Imaginary parts at DC and Nyquist cannot belong to a real signal and are ignored.
    spectrum[0] = {0.0f, 5.0f};
    spectrum[n / 2] = {0.0f, -3.0f};
    std::vector<float> x(n);
    fft.inverse(spectrum, x);
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(x[i], std::cos(2 * std::numbers::pi * k * i / n + phase), 1e-5) << fft_backend_name(backend) << " i=" << i;
  }
}

TEST(RealFft, BackendsAgree) {
  if (!fft_backend_available(FftBackend::kFftw)) GTEST_SKIP() << "built without FFTW";
  const std::size_t n = 1536;
  const auto x = random_signal(n, 7);
  RealFft a(n, FftBackend::kFftw), b(n, FftBackend::kOpenCv);
  std::vector<std::complex<float>> xa(a.bins()), xb(b.bins());
  a.forward(x, xa);
  b.forward(x, xb);
  for (std::size_t k = 0; k < xa.size(); ++k) EXPECT_LT(std::abs(xa[k] - xb[k]), 1e-3) << k;
}

TEST(RealFft, SameInputGivesBitIdenticalOutput) {
  for (FftBackend backend : backends()) {
    const std::size_t n = 2000;
    const auto x = random_signal(n, 11);
    RealFft a(n, backend), b(n, backend);
    std::vector<std::complex<float>> xa(a.bins()), xb(b.bins()), xa2(a.bins());
    a.forward(x, xa);
    b.forward(x, xb);
    a.forward(x, xa2);
    EXPECT_EQ(std::memcmp(xa.data(), xb.data(), xa.size() * sizeof(xa[0])), 0) << fft_backend_name(backend);
    EXPECT_EQ(std::memcmp(xa.data(), xa2.data(), xa.size() * sizeof(xa[0])), 0) << fft_backend_name(backend);
  }
}

TEST(RealFft, RejectsWrongSizes) {
  RealFft fft(16);
  std::vector<float> x(15);
  std::vector<std::complex<float>> spectrum(9);
  EXPECT_THROW(fft.forward(x, spectrum), std::invalid_argument);
  EXPECT_THROW(RealFft(0), std::invalid_argument);
  if (!fft_backend_available(FftBackend::kFftw)) {
    EXPECT_THROW(RealFft(8, FftBackend::kFftw), std::invalid_argument);
  }
}

TEST(GoodFftSize, IsTheSmallestTwoThreeFiveNumberAtLeastN) {
  auto smooth = [](std::size_t m) {
    for (std::size_t p : {2, 3, 5})
      while (m % p == 0) m /= p;
    return m == 1;
  };
  for (std::size_t n = 1; n <= 5000; ++n) {
    std::size_t expected = n;
    while (!smooth(expected)) ++expected;
    ASSERT_EQ(good_fft_size(n), expected) << n;
  }
}

TEST(FftConvolve, MatchesTheDirectSum) {
  const std::pair<std::size_t, std::size_t> cases[] = {{1, 1}, {10, 3}, {3, 10}, {1000, 81}, {5000, 6400}, {20000, 1500}, {257, 256}};
  for (FftBackend backend : backends()) {
    for (auto [na, nb] : cases) {
      const auto a = random_signal(na, 1), b = random_signal(nb, 2);
      const auto y = fft_convolve(a, b, backend);
      const auto expected = direct_convolution(a, b);
      ASSERT_EQ(y.size(), expected.size());
      // Each output sums min(na, nb) products of magnitude ≤ 1: its rounding error grows like √ of that.
      const double tolerance = 2e-6 * std::sqrt(static_cast<double>(std::min(na, nb))) * std::log2(static_cast<double>(na + nb) + 2);
      double worst = 0;
      for (std::size_t i = 0; i < y.size(); ++i) worst = std::max(worst, std::fabs(y[i] - expected[i]));
      EXPECT_LT(worst, tolerance) << fft_backend_name(backend) << " " << na << "×" << nb;
    }
  }
  EXPECT_TRUE(fft_convolve(std::vector<float>{}, std::vector<float>{1.0f}).empty());
}

TEST(OverlapAddConvolver, StreamingBlocksEqualTheWholeConvolution) {
  const auto x = random_signal(3000, 3), h = random_signal(500, 4);
  const auto expected = direct_convolution(x, h);
  OverlapAddConvolver conv(h, 128);
  std::vector<float> block(128);
  for (std::size_t start = 0; start + 128 <= x.size(); start += 128) {
    std::copy_n(x.begin() + static_cast<std::ptrdiff_t>(start), 128, block.begin());
    conv.process(block, block);  // in place
    for (std::size_t i = 0; i < 128; ++i) ASSERT_NEAR(block[i], expected[start + i], 1e-4) << start + i;
  }
}

}  // namespace
}  // namespace percept::dsp
