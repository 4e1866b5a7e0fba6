// Generalized cross-correlation of microphone pairs (algorithms.md §A1; seed 000 §4.1, eqs. 1–3):
// per window, the spectra of every channel, the weighted cross-power spectrum X_i·conj(X_j) of each
// pair, and its inverse FFT, zero-padded by an interpolation factor. The lag of the maximum within
// the physically possible range, refined by a parabola through the three samples around it, is the
// time difference: positive when channel i lags channel j (conventions.md). Shared by `gcc_phat`,
// the block-accumulating variant and the benchmarks.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "percept/dsp/fft.hpp"

namespace percept::audio {

enum class Weighting { kPhat, kNone, kScot, kRoth, kPhatBeta };
Weighting weighting_from_name(const std::string& name);

struct GccOptions {
  Weighting weighting = Weighting::kPhat;
  double beta = 0.7;         // PHAT-β exponent
  double min_freq_hz = 0.0;  // band; max 0 means Nyquist
  double max_freq_hz = 0.0;
  int interpolation = 1;         // zero-padding factor of the inverse FFT
  double max_lag_samples = 0.0;  // search |lag| <= this (> 0)
  std::string window = "hann";   // hann, hamming, rect
};

struct LagEstimate {
  double lag_samples = 0.0;  // positive: channel i lags channel j
  double peak = 0.0;         // correlation at the peak, normalized by the total weighted power
  double sharpness = 0.0;    // 1 − (highest value outside the main lobe) / peak, in [0, 1]
};

class Gcc {
 public:
  Gcc(int window_samples, int sample_rate, GccOptions options);

  // Spectra of every channel of one window (planar channels × window samples).
  void analyze(const std::vector<std::span<const float>>& channels);
  // The weighted cross-power spectrum of channels i and j of the last analyzed window.
  void cross_spectrum(int i, int j, std::vector<std::complex<float>>& out) const;
  // The lag from a (possibly accumulated) cross-power spectrum.
  LagEstimate lag_of(const std::vector<std::complex<float>>& cross);
  LagEstimate lag(int i, int j);

  int window() const { return window_; }
  std::size_t bins() const { return fft_.bins(); }

 private:
  int window_, rate_;
  GccOptions options_;
  dsp::RealFft fft_;
  dsp::RealFft inverse_;  // window × interpolation
  std::vector<float> taper_, scratch_;
  std::vector<std::vector<std::complex<float>>> spectra_;
  std::vector<std::complex<float>> cross_, padded_;
  std::vector<float> correlation_;
  std::size_t first_bin_ = 0, last_bin_ = 0;
};

}  // namespace percept::audio
