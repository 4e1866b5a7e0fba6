#include "scene/resample.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace percept::scene {

namespace {

constexpr int kZeroCrossings = 32;
constexpr double kBeta = 8.6;
constexpr double kPassband = 0.95;  // of the lower Nyquist frequency

double kaiser(double u) {  // u in [−1, 1]
  if (std::fabs(u) >= 1.0) return 0.0;
  return std::cyl_bessel_i(0.0, kBeta * std::sqrt(1.0 - u * u)) / std::cyl_bessel_i(0.0, kBeta);
}

double sinc(double x) { return std::fabs(x) < 1e-12 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x); }

}  // namespace

std::vector<float> resample(std::span<const float> x, int from, int to) {
  if (from <= 0 || to <= 0) throw std::invalid_argument("resample: sample rates must be positive");
  if (from == to) return {x.begin(), x.end()};
  const std::int64_t g = std::gcd(from, to);
  const std::int64_t up = to / g, down = from / g;  // output n sits at input position n·down/up
  const double fc = kPassband * std::min(1.0, static_cast<double>(up) / static_cast<double>(down));
  const double half = kZeroCrossings / fc;  // half the kernel's span, in input samples
  const auto taps = static_cast<std::int64_t>(std::ceil(half)) * 2;
  // One row of taps per phase p = (n·down) mod up; tabulated unless there are very many phases.
  const bool table = up <= 4096;
  std::vector<float> rows;
  auto tap = [&](std::int64_t p, std::int64_t j) {
    const double tau = static_cast<double>(p) / static_cast<double>(up) + static_cast<double>(taps / 2 - 1 - j);
    return fc * sinc(fc * tau) * kaiser(tau / half);
  };
  if (table) {
    rows.resize(static_cast<std::size_t>(up * taps));
    for (std::int64_t p = 0; p < up; ++p)
      for (std::int64_t j = 0; j < taps; ++j) rows[static_cast<std::size_t>(p * taps + j)] = static_cast<float>(tap(p, j));
  }
  const auto n_in = static_cast<std::int64_t>(x.size());
  const std::int64_t n_out = (n_in * up + down - 1) / down;
  std::vector<float> y(static_cast<std::size_t>(n_out));
  for (std::int64_t n = 0; n < n_out; ++n) {
    const std::int64_t k = n * down / up, p = n * down % up;
    const std::int64_t first = k - taps / 2 + 1;
    double sum = 0;
    for (std::int64_t j = 0; j < taps; ++j) {
      const std::int64_t i = first + j;
      if (i < 0 || i >= n_in) continue;
      const double h = table ? rows[static_cast<std::size_t>(p * taps + j)] : tap(p, j);
      sum += h * x[static_cast<std::size_t>(i)];
    }
    y[static_cast<std::size_t>(n)] = static_cast<float>(sum);
  }
  return y;
}

}  // namespace percept::scene
