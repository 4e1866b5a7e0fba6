// White noise uniform in [-1, 1), the same for the same seed: the test input of the FFT and
// convolution tests.
#pragma once

#include <cstddef>
#include <random>
#include <vector>

namespace percept::testing {

inline std::vector<float> random_signal(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> x(n);
  for (float& v : x) v = u(rng);
  return x;
}

}  // namespace percept::testing
