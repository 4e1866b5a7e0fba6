// Prints one hash of everything Gcc computes on 500 noisy stereo windows (lags, peaks, sharpness and
// cross-spectra, for PHAT, no weighting and SCOT at factors 1 and 16). tests/audio/CMakeLists.txt
// builds it twice, with gcc.cpp's AVX2/baseline multiversioned loops and with the baseline alone, and
// compares the hashes of the two and of two runs: same bits on every machine, every run.
#include <cstdio>
#include <cstring>
#include <random>
#include <span>
#include <vector>

#include "gcc.hpp"

int main() {
  using namespace percept::audio;
  std::mt19937 rng(3);
  std::normal_distribution<float> gauss(0.0f, 0.1f);
  unsigned long long hash = 1469598103934665603ull;  // FNV-1a
  auto mix = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<const unsigned char*>(p)[i]) * 1099511628211ull;
  };
  int mismatches = 0;
  for (int factor : {1, 16})
    for (const char* weighting : {"phat", "none", "scot"}) {
      GccOptions options;
      options.interpolation = factor;
      options.max_lag_samples = 6.3;
      options.weighting = weighting_from_name(weighting);
      Gcc gcc(1024, 16000, options);
      std::vector<float> x(2048);
      std::vector<std::complex<float>> cross;
      for (int w = 0; w < 500; ++w) {
        for (std::size_t i = 0; i < 1024; ++i) {
          const float s = gauss(rng);
          x[i] = s + 0.01f * gauss(rng);
          x[1024 + (i + 3) % 1024] = s;
        }
        gcc.analyze({std::span<const float>(x.data(), 1024), std::span<const float>(x.data() + 1024, 1024)}, w * 1024.0 / 16000);
        const LagEstimate e = gcc.lag(0, 1);
        gcc.cross_spectrum(0, 1, cross);
        const LagEstimate again = gcc.lag_of(cross);
        for (const double v : {e.lag_samples, e.peak, e.sharpness}) mix(&v, sizeof v);
        mix(cross.data(), cross.size() * sizeof(cross[0]));
        if (std::memcmp(&e.lag_samples, &again.lag_samples, sizeof(double)) != 0 || std::memcmp(&e.peak, &again.peak, sizeof(double)) != 0)
          ++mismatches;  // lag(i, j) and lag_of(cross_spectrum(i, j)) must agree exactly
      }
    }
  std::printf("%016llx mismatches=%d\n", hash, mismatches);
  return mismatches == 0 ? 0 : 1;
}
