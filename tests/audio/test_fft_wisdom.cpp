// RealFft's plans (fft.hpp): FFTW wisdom measured at build time and replayed with FFTW_WISDOM_ONLY,
// FFTW_ESTIMATE for the sizes it does not cover; bit-identical output from every instance, whichever
// arrays (aligned or not) it runs on; the unscaled inverse. The FftWisdomEnv tests need PERCEPT_FFT_WISDOM set:
// disabled for a plain run, ctest runs them with it (tests/audio/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "percept/dsp/fft.hpp"
#include "random_signal.hpp"

namespace percept::dsp {
namespace {

using testing::random_signal;

std::vector<FftBackend> backends() {
  std::vector<FftBackend> out{FftBackend::kOpenCv};
  if (fft_backend_available(FftBackend::kFftw)) out.push_back(FftBackend::kFftw);
  return out;
}

bool built_in_wisdom() { return fft_wisdom_source().rfind("built-in", 0) == 0; }

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

// The largest deviation of fft's forward transform of x from the DFT computed directly in double.
double forward_error(RealFft& fft, const std::vector<float>& x) {
  const std::size_t n = x.size();
  std::vector<std::complex<float>> X(fft.bins());
  fft.forward(x, X);
  double worst = 0;
  for (std::size_t k = 0; k < X.size(); ++k) {
    std::complex<double> sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double angle = -2.0 * std::numbers::pi * static_cast<double>((k * i) % n) / static_cast<double>(n);
      sum += static_cast<double>(x[i]) * std::complex<double>(std::cos(angle), std::sin(angle));
    }
    worst = std::max(worst, std::abs(std::complex<double>(X[k]) - sum));
  }
  return worst;
}

TEST(FftWisdom, TheWindowSizesArePlannedFromTheBuiltInWisdom) {
  if (!fft_backend_available(FftBackend::kFftw)) GTEST_SKIP() << "built without FFTW";
  if (!built_in_wisdom()) GTEST_SKIP() << "plans from: " << fft_wisdom_source();
  for (std::size_t n : {256, 512, 1024, 2048, 4096, 16384}) EXPECT_TRUE(RealFft(n, FftBackend::kFftw).planned_from_wisdom()) << n;
  EXPECT_FALSE(RealFft(1024, FftBackend::kOpenCv).planned_from_wisdom());
}

TEST(FftWisdom, SizesWithoutWisdomFallBackToEstimatePlans) {
  // Not powers of two: not in the built-in wisdom, so FFTW_ESTIMATE, and still exact.
  for (FftBackend backend : backends())
    for (std::size_t n : {37, 1000, 1536}) {
      RealFft fft(n, backend);
      EXPECT_FALSE(fft.planned_from_wisdom()) << fft_backend_name(backend) << " " << n;
      EXPECT_LT(forward_error(fft, random_signal(n, 5)), 1e-4 * std::sqrt(static_cast<double>(n))) << fft_backend_name(backend) << " " << n;
    }
}

TEST(FftWisdom, TwoInstancesGiveBitIdenticalOutputOnAlignedAndUnalignedArrays) {
  for (FftBackend backend : backends())
    for (std::size_t n : {64, 1000, 1024, 16384}) {
      const auto x = random_signal(n, static_cast<unsigned>(n));
      RealFft a(n, backend), b(n, backend);
      // Aligned arrays run FFTW in place of its own buffers; an offset of one float cannot.
      FftVector<float> aligned(x.begin(), x.end());
      std::vector<float> shifted_storage(n + 1);
      std::copy(x.begin(), x.end(), shifted_storage.begin() + 1);
      const std::span<const float> shifted(shifted_storage.data() + 1, n);
      FftVector<std::complex<float>> xa(a.bins());
      std::vector<std::complex<float>> xb(b.bins()), xb2(b.bins());
      a.forward(aligned, xa);
      b.forward(shifted, xb);
      b.forward(x, xb2);
      EXPECT_TRUE(same_bits(xa, xb)) << fft_backend_name(backend) << " " << n;
      EXPECT_TRUE(same_bits(xa, xb2)) << fft_backend_name(backend) << " " << n;
      FftVector<float> ya(n), yb(n);
      a.inverse(xa, ya);
      b.inverse(xb, yb);
      EXPECT_TRUE(same_bits(ya, yb)) << fft_backend_name(backend) << " " << n;
      FftVector<std::complex<float>> destroyed_a(xa);
      std::vector<std::complex<float>> destroyed_b(xb.begin(), xb.end());
      a.inverse_unscaled_destroying_input(destroyed_a, ya);
      b.inverse_unscaled_destroying_input(destroyed_b, yb);
      EXPECT_TRUE(same_bits(ya, yb)) << fft_backend_name(backend) << " " << n;
    }
}

TEST(FftWisdom, TheUnscaledInverseIsNTimesTheInverse) {
  for (FftBackend backend : backends())
    for (std::size_t n : {1, 2, 15, 1000, 1024}) {
      const auto x = random_signal(n, 9);
      RealFft fft(n, backend);
      std::vector<std::complex<float>> X(fft.bins());
      fft.forward(x, X);
      std::vector<float> scaled(n), unscaled(n);
      fft.inverse(X, scaled);
      std::vector<std::complex<float>> scratch = X;
      fft.inverse_unscaled_destroying_input(scratch, unscaled);
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_NEAR(unscaled[i], static_cast<float>(n) * x[i], 1e-5 * static_cast<double>(n)) << fft_backend_name(backend) << " " << n;
        // FFTW runs one plan for both; 1/N is exact for a power of two, so the bits agree exactly.
        if (backend == FftBackend::kFftw && (n & (n - 1)) == 0) {
          EXPECT_EQ(unscaled[i] * (1.0f / static_cast<float>(n)), scaled[i]) << n << " " << i;
        }
      }
    }
  RealFft fft(16);
  std::vector<std::complex<float>> wrong(8);
  std::vector<float> out(16);
  EXPECT_THROW(fft.inverse_unscaled_destroying_input(wrong, out), std::invalid_argument);
}

// Run by ctest in a process of its own: measuring replaces the process's wisdom, which would change
// the plans of any test after it in the same process (--gtest_shuffle, or the binary run by hand).
TEST(DISABLED_FftWisdomMeasure, MeasuredWisdomIsFftwWisdomText) {
  if (!fft_backend_available(FftBackend::kFftw)) {
    const std::size_t sizes[] = {64};
    EXPECT_TRUE(measure_fft_wisdom(sizes).empty());
    return;
  }
  const std::size_t sizes[] = {64};
  const std::string wisdom = measure_fft_wisdom(sizes);
  EXPECT_EQ(wisdom.rfind("(fftw-3", 0), 0u) << wisdom.substr(0, 80);
  const std::size_t bad[] = {0};
  EXPECT_THROW(measure_fft_wisdom(bad), std::invalid_argument);
}

// Run by ctest with PERCEPT_FFT_WISDOM=none or a path that does not exist.
TEST(DISABLED_FftWisdomEnv, WithoutWisdomEverythingPlansWithEstimate) {
  const char* env = std::getenv("PERCEPT_FFT_WISDOM");
  if (env == nullptr || std::string(env).empty() || !std::string(env).ends_with("none")) GTEST_SKIP() << "needs PERCEPT_FFT_WISDOM=…none";
  EXPECT_EQ(fft_wisdom_source().rfind("none", 0), 0u) << fft_wisdom_source();
  for (FftBackend backend : backends()) {
    RealFft fft(1024, backend);
    EXPECT_FALSE(fft.planned_from_wisdom());
    EXPECT_LT(forward_error(fft, random_signal(1024, 2)), 1e-3);
  }
}

// Run by ctest with PERCEPT_FFT_WISDOM naming a file percept_fft_wisdom wrote for size 64.
TEST(DISABLED_FftWisdomEnv, AWisdomFileIsReplayed) {
  const char* env = std::getenv("PERCEPT_FFT_WISDOM");
  if (env == nullptr || !std::string(env).ends_with(".txt")) GTEST_SKIP() << "needs PERCEPT_FFT_WISDOM=FILE.txt";
  EXPECT_EQ(fft_wisdom_source().rfind("wisdom file", 0), 0u) << fft_wisdom_source();
  EXPECT_TRUE(RealFft(64, FftBackend::kFftw).planned_from_wisdom());
  EXPECT_FALSE(RealFft(1024, FftBackend::kFftw).planned_from_wisdom());  // not in that file
}

}  // namespace
}  // namespace percept::dsp
