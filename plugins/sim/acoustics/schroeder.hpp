// Reverberation time from an impulse response by Schroeder's backward integration ("New method of
// measuring reverberation time", JASA 37, 1965), fitted as in ISO 3382-1: a least-squares line through
// the energy decay curve between two levels (−5 and −25 dB: T20; −5 and −35 dB: T30), extrapolated
// to 60 dB of decay.
#pragma once

#include <span>
#include <vector>

namespace percept::acoustics {

// EDC[n] = 10·log10(Σ_{k ≥ n} h[k]² / Σ_k h[k]²): 0 dB at n = 0, falling; −inf once the rest is 0.
std::vector<double> energy_decay_curve_db(std::span<const float> rir);

struct DecayFit {
  double t60 = 0;                 // s: −60 / slope
  double slope_db_per_s = 0;      // of the fitted line
  double intercept_db = 0;        // the line at t = 0
  double begin_s = 0, end_s = 0;  // the fitted stretch: where the EDC first falls below from_db and to_db
  double correlation = 0;         // Pearson r of the fitted points (−1 for a perfect exponential decay)
};

// Fits the EDC between from_db and to_db (both < 0, from_db > to_db). Throws std::invalid_argument when
// the RIR is silent or its EDC does not fall as far as to_db.
DecayFit fit_decay(std::span<const float> rir, int sample_rate, double from_db = -5.0, double to_db = -25.0);

}  // namespace percept::acoustics
