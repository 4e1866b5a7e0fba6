// Generalized cross-correlation of microphone pairs (algorithms.md §A1; seed 000 §4.1, eqs. 1–3):
// per window, the spectra of every channel, the weighted cross-power spectrum X_i·conj(X_j) of each
// pair, and its inverse FFT, interpolated by a factor. The lag of the maximum within the physically
// possible range, refined by a parabola through the three samples around it, is the time difference:
// positive when channel i lags channel j (conventions.md). Shared by `gcc_phat`, `gcc_block`,
// `srp_phat` and the benchmarks.
//
// Interpolation. A factor L samples the correlation every 1/L sample, as zero-padding the spectrum
// to N·L bins would. Only the lags around the peak matter, so lag_of() computes the N-point inverse,
// finds the best integer lag, and evaluates the band-limited interpolant at the 2L + 3 fine lags
// around it directly (a small DFT with precomputed twiddles): the same values as the zero-padded
// inverse, at a fraction of its cost for L = 16. correlate() still computes the whole padded inverse
// for callers that read the correlation everywhere (the steered response).
//
// Weightings ψ(f) of the cross-spectrum: PHAT 1/|X_i·X_j*|, none 1, SCOT 1/sqrt(G_ii·G_jj), ROTH
// 1/G_ii, PHAT-β 1/|X_i·X_j*|^β. SCOT and ROTH use auto-spectra G smoothed over successive windows
// (`psd_smoothing`), as their definitions ask for: with the window's own |X|² SCOT would equal PHAT
// exactly, since |X_i·X_j*| = |X_i|·|X_j|.
//
// The outer peak. In a room, the reflections off the floor, the ceiling and the walls ahead and
// behind reach the microphones from nearer broadside than the talker (the same lateral offset over
// a longer path; two microphones cannot tell elevation from azimuth). Several of them can stack
// into a correlation peak higher than the direct path's, nearer lag 0 (a talker at 135° read at
// 105-115° in the simulated rooms). With `outer_peak_ratio` > 0 a local maximum at least two
// samples farther from lag 0 than the highest one, on its side, and at least that fraction of its
// height, is taken for the direct path (the outermost such one); 0 keeps the maximum (the seed's).
//
// Onsets (the precedence effect). The direct sound reaches the microphones before its reflections,
// and a room's reverberation decays exponentially; so where a bin's power rises above what the
// earlier windows' sound leaves behind, the new power is mostly direct sound. With `onset_t60` > 0
// each channel keeps a tail per bin, the running maximum of its past power decaying 60 dB in
// `onset_t60` seconds (window to window by the time between them), and every bin of a cross-spectrum
// is weighted by both channels' onset share max(0, 1 − tail/|X|²): the reverberant tail of a word
// counts nothing, a steady vowel a little, each new syllable fully. 0 keeps every bin (the seed's).
#pragma once

#include <algorithm>
#include <complex>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "percept/dsp/fft.hpp"

namespace percept::audio {

enum class Weighting { kPhat, kNone, kScot, kRoth, kPhatBeta };
Weighting weighting_from_name(const std::string& name);

struct GccOptions {
  Weighting weighting = Weighting::kPhat;
  double beta = 0.7;           // PHAT-β exponent
  double psd_smoothing = 0.9;  // SCOT/ROTH: G ← α·G + (1 − α)·|X|² per window; 0: this window only
  double min_freq_hz = 0.0;    // band; max 0 means Nyquist
  double max_freq_hz = 0.0;
  int interpolation = 1;          // lag resolution 1/interpolation sample
  double max_lag_samples = 0.0;   // search |lag| <= this (> 0)
  std::string window = "hann";    // hann, hamming, rect
  double outer_peak_ratio = 0.0;  // 0: the highest peak; else the outer peak at this fraction of it
  double onset_t60 = 0.0;         // s: the tail's decay time for the onset weighting; 0: off
};

struct LagEstimate {
  double lag_samples = 0.0;  // positive: channel i lags channel j
  double peak = 0.0;         // correlation at the peak, normalized by the total weighted power
  double sharpness = 0.0;    // 1 − (highest value outside the main lobe) / peak, in [0, 1]
};

class Gcc {
 public:
  Gcc(int window_samples, int sample_rate, GccOptions options);
  ~Gcc();
  Gcc(const Gcc&) = delete;
  Gcc& operator=(const Gcc&) = delete;

  // Spectra of every channel of one window (planar channels × window samples) at `time_s`, the
  // window's time (only the onset weighting reads it: a time that does not advance starts a new tail;
  // no default, so that a caller that turns the weighting on cannot forget it).
  void analyze(const std::vector<std::span<const float>>& channels, double time_s);
  // The last analyzed window holds noise only: its power spectra join the noise estimate (a running
  // mean), and its own cross-spectra stay unweighted by it. Once the noise is known, every bin of a
  // later cross-spectrum is weighted by the speech presence of both channels, the Wiener gain
  // G = ξ/(1 + ξ) with ξ = max(|X|²/N − 1, 0): bins the noise fills count little, whatever PHAT
  // makes of their magnitude.
  void learn_noise();
  // The weighted cross-power spectrum of channels i and j of the last analyzed window.
  void cross_spectrum(int i, int j, std::vector<std::complex<float>>& out) const;
  // The lag from a (possibly accumulated) cross-power spectrum.
  LagEstimate lag_of(const std::vector<std::complex<float>>& cross);
  // The lag of channels i and j within ±options.max_lag_samples, or within ±max_lag_samples for a
  // pair whose microphones are farther apart or nearer than pair (0, 1)'s (infinity: the whole window).
  LagEstimate lag(int i, int j);
  LagEstimate lag(int i, int j, double max_lag_samples);

  // The whole correlation of `cross`, zero-padded to every 1/interpolation sample and normalized like
  // LagEstimate::peak (1 for a perfect PHAT peak). Afterwards correlation_at() reads it at any lag
  // within ±window/2 by linear interpolation.
  void correlate(const std::vector<std::complex<float>>& cross);
  double correlation_at(double lag_samples) const;
  // The same correlation evaluated exactly at one lag: the band-limited (trigonometric) interpolant
  // Σ_k c_k·Re(G_k·e^{2πik·lag/N}) / Σ_k c_k·|G_k| that zero padding samples.
  double exact_correlation(const std::vector<std::complex<float>>& cross, double lag_samples) const;

  int window() const { return window_; }
  int sample_rate() const { return rate_; }
  int interpolation() const { return std::max(1, options_.interpolation); }
  std::size_t bins() const { return fft_.bins(); }

 private:
  // The weighted cross-power spectrum into out[0 … bins()), zero outside the band.
  void fill_cross_spectrum(int i, int j, std::complex<float>* out) const;
  double total_power(const std::complex<float>* cross, std::size_t bins) const;
  // Each channel's onset share of this window (onset_t60 > 0), then its power into the tail.
  void update_onsets(double time_s);
  // lag_of() proper: `cross` is the spectrum (`size` bins), `work` a copy of it that the inverse FFT
  // overwrites (the same array at factor 1, where nothing reads the spectrum afterwards), `total` its
  // total power.
  LagEstimate peak_of(const std::complex<float>* cross, std::complex<float>* work, double total, std::size_t size, double max_lag);

  int window_, rate_;
  GccOptions options_;
  dsp::RealFft fft_;
  std::unique_ptr<dsp::RealFft> padded_fft_;  // window × interpolation, made by the first correlate()
  // FFT inputs and outputs are dsp::FftVectors, aligned as FFTW's plans want: nothing is copied.
  std::vector<float> taper_;
  dsp::FftVector<float> scratch_;
  std::vector<dsp::FftVector<std::complex<float>>> spectra_;
  std::vector<std::vector<float>> psd_;        // smoothed |X|² per channel (SCOT, ROTH)
  std::vector<std::vector<float>> noise_psd_;  // mean |X|² per channel over the noise windows
  std::vector<std::vector<float>> presence_;   // this window's speech presence per channel and bin
  std::vector<std::vector<float>> tail_;       // the decaying maximum of the past power per channel and bin
  std::vector<std::vector<float>> onset_;      // this window's onset share per channel and bin
  double previous_time_s_ = 0.0;
  int noise_windows_ = 0;
  bool window_is_noise_ = false;
  dsp::FftVector<std::complex<float>> cross_, work_;
  std::vector<std::complex<float>> padded_;
  dsp::FftVector<float> coarse_;  // the unscaled inverse: N × the correlation at the integer lags
  std::vector<float> correlation_;
  std::vector<float> turn_re_, turn_im_;  // e^{2πi·n/N}, n = 0 … N − 1
  std::vector<float> zoom_re_, zoom_im_;  // row r: e^{2πi·k·(r − L − 1)/(L·N)} × c_k, k over the bins
  std::vector<float> h_re_, h_im_, fine_;
  double scale_ = 0.0;  // normalizes correlation_ by the total weighted power
  std::size_t first_bin_ = 0, last_bin_ = 0;
};

}  // namespace percept::audio
