#include "acoustics/fractional_delay.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace percept::acoustics {
namespace {

// Rows cover every tap any τ ∈ [0, 1] can reach: offsets from −T/2 to 1 + T/2.
int first_offset(int taps) { return static_cast<int>(std::floor(-0.5 * taps)); }
int row_width(int taps) { return static_cast<int>(std::ceil(1 + 0.5 * taps)) - first_offset(taps) + 1; }

// One table per window length, shared by every model (building one costs ~40k sines).
std::shared_ptr<const std::vector<float>> table_for(int taps) {
  static std::mutex mutex;
  static std::map<int, std::shared_ptr<const std::vector<float>>> tables;
  std::lock_guard lock(mutex);
  auto& slot = tables[taps];
  if (!slot) {
    const int first = first_offset(taps), width = row_width(taps);
    auto table = std::make_shared<std::vector<float>>(static_cast<std::size_t>((FractionalDelay::kPhases + 1) * width));
    for (int p = 0; p <= FractionalDelay::kPhases; ++p) {
      const double f = static_cast<double>(p) / FractionalDelay::kPhases;
      for (int j = 0; j < width; ++j)
        (*table)[static_cast<std::size_t>(p * width + j)] = static_cast<float>(FractionalDelay::exact(first + j - f, taps));
    }
    slot = std::move(table);
  }
  return slot;
}

}  // namespace

double FractionalDelay::exact(double t, int taps) {
  const double half = 0.5 * taps;
  if (std::fabs(t) >= half) return 0;
  if (t == 0) return 1;
  // sin(π·t) is exactly 0 at integers, where the floating-point sine would leave ~1e-16.
  if (t == std::round(t)) return 0;
  const double window = 0.5 * (1 + std::cos(2 * std::numbers::pi * t / taps));
  return window * std::sin(std::numbers::pi * t) / (std::numbers::pi * t);
}

FractionalDelay::FractionalDelay(int taps) : taps_(taps) {
  if (taps < 3) throw std::invalid_argument("FractionalDelay: need at least 3 taps, got " + std::to_string(taps));
  first_ = first_offset(taps);
  width_ = row_width(taps);
  table_ = table_for(taps);
}

void FractionalDelay::add(std::span<float> out, double delay, double gain) const {
  const double base = std::floor(delay);
  const double position = (delay - base) * kPhases;
  const int p = std::min(static_cast<int>(position), kPhases - 1);
  const auto u = static_cast<float>(position - p);
  // Taps j of a row land on n = floor(τ) + first + j; keep those inside `out`.
  const long long start = static_cast<long long>(base) + first_;
  const long long size = static_cast<long long>(out.size());
  const auto j_lo = static_cast<int>(std::clamp<long long>(-start, 0, width_));
  const auto j_hi = static_cast<int>(std::clamp<long long>(size - start, 0, width_));
  if (j_lo >= j_hi) return;
  const float* __restrict row0 = table_->data() + static_cast<std::ptrdiff_t>(p) * width_ + j_lo;
  const float* __restrict row1 = row0 + width_;
  float* __restrict dst = out.data() + (start + j_lo);
  const auto g = static_cast<float>(gain);
  const float a = g * (1.0f - u), b = g * u;
  for (int j = 0; j < j_hi - j_lo; ++j) dst[j] += a * row0[j] + b * row1[j];
}

}  // namespace percept::acoustics
