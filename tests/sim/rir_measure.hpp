// Measurements on impulse responses that do not use the code under test: the delay of a band-limited
// impulse from the slope of its phase (a delay τ multiplies the spectrum by e^{−iωτ}) and its amplitude
// from the magnitude, both from a DTFT computed here in double precision.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <numbers>
#include <span>

namespace percept::acoustics::testing {

struct Impulse {
  double delay;      // samples, in the coordinates of the whole response
  double amplitude;  // mean |H(ω)| over the measured band
};

// `segment` holds samples first … first + size − 1 of a response with one band-limited impulse in it.
// Uses ω in [0.02π, 0.6π]: well inside the passband of any windowed sinc longer than ~20 taps.
inline Impulse measure_impulse(std::span<const float> segment, std::size_t first) {
  std::size_t peak = 0;
  for (std::size_t i = 1; i < segment.size(); ++i)
    if (std::fabs(segment[i]) > std::fabs(segment[peak])) peak = i;
  double num = 0, den = 0, magnitude = 0;
  int count = 0;
  for (int j = 1; j <= 30; ++j) {
    const double w = std::numbers::pi * (0.02 + 0.58 * (j - 1) / 29.0);
    std::complex<double> h = 0;
    for (std::size_t i = 0; i < segment.size(); ++i)
      h += static_cast<double>(segment[i]) * std::polar(1.0, -w * (static_cast<double>(i) - static_cast<double>(peak)));
    // Relative to the peak sample the remaining phase is −ω·δ with |δ| ≤ ½: no unwrapping needed.
    const double phase = std::arg(h);
    num += -w * phase;
    den += w * w;
    magnitude += std::abs(h);
    ++count;
  }
  return {static_cast<double>(first + peak) + num / den, magnitude / count};
}

}  // namespace percept::acoustics::testing
