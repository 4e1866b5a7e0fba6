#include "gcc.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace percept::audio {

Weighting weighting_from_name(const std::string& name) {
  if (name == "phat") return Weighting::kPhat;
  if (name == "none") return Weighting::kNone;
  if (name == "scot") return Weighting::kScot;
  if (name == "roth") return Weighting::kRoth;
  if (name == "phat_beta") return Weighting::kPhatBeta;
  throw std::invalid_argument("unknown weighting '" + name + "'");
}

namespace {

std::vector<float> make_taper(const std::string& name, int n) {
  std::vector<float> w(static_cast<std::size_t>(n), 1.0f);
  if (name == "rect") return w;
  const double a0 = name == "hamming" ? 0.54 : 0.5;
  for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = static_cast<float>(a0 - (1 - a0) * std::cos(2 * M_PI * i / n));
  return w;
}

// A one-sided spectrum counts every bin twice except DC and (even N) Nyquist.
double bin_count(std::size_t k, std::size_t n) { return (k == 0 || 2 * k == n) ? 1.0 : 2.0; }

constexpr float kTiny = 1e-20f;  // keeps silent bins finite under PHAT-like weightings

// The per-sample and per-bin loops below run for every window, and are compiled twice: for AVX2 and
// for baseline x86-64 (SSE2); the loader picks one per machine (function multiversioning, an ifunc),
// so the build needs no -march. Both give the same bits: every sum keeps its written order (the
// compiler may not reorder float arithmetic), AVX2 brings no FMA (so nothing is contracted), and
// square root and division are correctly rounded in both.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__) && !defined(PERCEPT_NO_SIMD_CLONES)
#define PERCEPT_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PERCEPT_SIMD_CLONES
#endif

PERCEPT_SIMD_CLONES void apply_taper(const float* x, const float* taper, float* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = x[i] * taper[i];
}

// PHAT: out[k] = c_k / (|c_k| + tiny), c_k = a_k·conj(b_k), for k = first … last.
PERCEPT_SIMD_CLONES void phat_cross(const std::complex<float>* a, const std::complex<float>* b, std::complex<float>* out, std::size_t first,
                                    std::size_t last) {
  for (std::size_t k = first; k <= last; ++k) {
    const float re = a[k].real() * b[k].real() + a[k].imag() * b[k].imag();
    const float im = a[k].imag() * b[k].real() - a[k].real() * b[k].imag();
    const float w = 1.0f / (std::sqrt(re * re + im * im) + kTiny);
    out[k] = {re * w, im * w};
  }
}

// Σ_k c_k·|G_k| of a one-sided spectrum of an N-point signal: every bin twice, then DC and Nyquist
// once; summed in eight lanes (see dot()).
PERCEPT_SIMD_CLONES double weighted_power(const std::complex<float>* cross, std::size_t bins, std::size_t n) {
  const float* g = reinterpret_cast<const float*>(cross);  // re, im pairs (std::complex layout)
  constexpr std::size_t kLanes = 8;
  float lane[kLanes] = {};
  std::size_t k = 0;
  for (; k + kLanes <= bins; k += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) {
      const float re = g[2 * (k + j)], im = g[2 * (k + j) + 1];
      lane[j] += std::sqrt(re * re + im * im);
    }
  double total = 0.0;
  for (; k < bins; ++k) total += std::abs(cross[k]);
  for (float v : lane) total += v;
  total *= 2.0;
  total -= std::abs(cross[0]);
  if (n % 2 == 0 && bins == n / 2 + 1) total -= std::abs(cross[n / 2]);
  return std::max(total, 1e-30);
}

// Σ_k Re((ar + i·ai)·(br + i·bi)) in eight fixed lanes: the compiler may not reorder a float sum, so
// one accumulator would leave the loop scalar and latency-bound; eight give the same result on
// every run and vectorize.
PERCEPT_SIMD_CLONES float dot(const float* ar, const float* ai, const float* br, const float* bi, std::size_t n) {
  constexpr std::size_t kLanes = 8;
  float lane[kLanes] = {};
  std::size_t k = 0;
  for (; k + kLanes <= n; k += kLanes)
    for (std::size_t j = 0; j < kLanes; ++j) lane[j] += ar[k + j] * br[k + j] - ai[k + j] * bi[k + j];
  float sum = 0.0f;
  for (; k < n; ++k) sum += ar[k] * br[k] - ai[k] * bi[k];
  for (float v : lane) sum += v;
  return sum;
}

}  // namespace

Gcc::Gcc(int window_samples, int sample_rate, GccOptions options)
    : window_(window_samples),
      rate_(sample_rate),
      options_(std::move(options)),
      fft_(static_cast<std::size_t>(window_samples)),
      taper_(make_taper(options_.window, window_samples)),
      scratch_(static_cast<std::size_t>(window_samples)),
      cross_(fft_.bins()),
      work_(fft_.bins()),
      coarse_(static_cast<std::size_t>(window_samples)) {
  const double bin_hz = static_cast<double>(rate_) / window_;
  first_bin_ = static_cast<std::size_t>(std::ceil(options_.min_freq_hz / bin_hz));
  last_bin_ = options_.max_freq_hz > 0 ? static_cast<std::size_t>(std::floor(options_.max_freq_hz / bin_hz)) : fft_.bins() - 1;
  last_bin_ = std::min(last_bin_, fft_.bins() - 1);
  if (first_bin_ > last_bin_)
    throw std::invalid_argument(fmt::format(
        "the band min_freq {} Hz to max_freq {} Hz holds no frequency bin of a {}-sample window at {} Hz (bins every {:.4g} Hz up to "
        "the Nyquist frequency {} Hz): expected min_freq below max_freq (0: Nyquist) and below {} Hz",
        options_.min_freq_hz, options_.max_freq_hz > 0 ? fmt::format("{}", options_.max_freq_hz) : std::string("(Nyquist)"), window_, rate_,
        bin_hz, rate_ / 2.0, rate_ / 2.0));
  // The search reaches ±max_lag; lags wrap at half the window.
  if (const double need = 2.0 * std::floor(options_.max_lag_samples) + 2; options_.max_lag_samples > 0 && window_ < need)
    throw std::invalid_argument(
        fmt::format("a window of {} samples cannot hold lags of ±{:.3g} samples (`max_lag` when set, else the microphones' d/c at {} "
                    "Hz): expected frames of at least {} samples (the audio source's window or frame size)",
                    window_, options_.max_lag_samples, rate_, need));
  const std::size_t n = fft_.size(), bins = fft_.bins();
  turn_re_.resize(n);
  turn_im_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    turn_re_[i] = static_cast<float>(std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n)));
    turn_im_[i] = static_cast<float>(std::sin(2 * M_PI * static_cast<double>(i) / static_cast<double>(n)));
  }
  const int factor = interpolation();
  if (factor > 1) {
    const std::size_t rows = 2 * static_cast<std::size_t>(factor) + 3;
    zoom_re_.resize(rows * bins);
    zoom_im_.resize(rows * bins);
    for (std::size_t r = 0; r < rows; ++r) {
      const double offset = (static_cast<double>(r) - factor - 1) / factor;  // in samples
      for (std::size_t k = 0; k < bins; ++k) {
        const double phase = 2 * M_PI * static_cast<double>(k) * offset / static_cast<double>(n);
        zoom_re_[r * bins + k] = static_cast<float>(bin_count(k, n) * std::cos(phase));
        zoom_im_[r * bins + k] = static_cast<float>(bin_count(k, n) * std::sin(phase));
      }
    }
    h_re_.resize(bins);
    h_im_.resize(bins);
    fine_.resize(rows);
  }
}

Gcc::~Gcc() = default;

void Gcc::analyze(const std::vector<std::span<const float>>& channels, double time_s) {
  window_is_noise_ = false;
  spectra_.resize(channels.size());
  const bool smoothed = options_.weighting == Weighting::kScot || options_.weighting == Weighting::kRoth;
  if (smoothed && psd_.size() != channels.size()) psd_.assign(channels.size(), {});
  const auto alpha = static_cast<float>(options_.psd_smoothing);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const float* x = channels[c].data();
    apply_taper(x, taper_.data(), scratch_.data(), scratch_.size());
    spectra_[c].resize(fft_.bins());
    fft_.forward(scratch_, spectra_[c]);
    if (!smoothed) continue;
    auto& g = psd_[c];
    if (g.empty()) {
      g.resize(fft_.bins());
      for (std::size_t k = 0; k < g.size(); ++k) g[k] = std::norm(spectra_[c][k]);
    } else {
      for (std::size_t k = 0; k < g.size(); ++k) g[k] = alpha * g[k] + (1.0f - alpha) * std::norm(spectra_[c][k]);
    }
  }
  if (options_.onset_t60 > 0) update_onsets(time_s);
  // Each channel's speech presence once per window, for every pair that channel is in.
  presence_.resize(noise_psd_.size());
  for (std::size_t c = 0; c < noise_psd_.size() && c < spectra_.size(); ++c) {
    presence_[c].resize(fft_.bins());
    for (std::size_t k = 0; k < presence_[c].size(); ++k) {
      const float xi = std::max(std::norm(spectra_[c][k]) / (noise_psd_[c][k] + kTiny) - 1.0f, 0.0f);
      presence_[c][k] = xi / (1.0f + xi);
    }
  }
}

void Gcc::update_onsets(double time_s) {
  const bool fresh = tail_.size() != spectra_.size() || !(time_s > previous_time_s_);
  // What the tail keeps from one window to the next: the decay of 60 dB per onset_t60 seconds.
  const auto keep = fresh ? 0.0f : static_cast<float>(std::pow(10.0, -6.0 * (time_s - previous_time_s_) / options_.onset_t60));
  previous_time_s_ = time_s;
  tail_.resize(spectra_.size());
  onset_.resize(spectra_.size());
  for (std::size_t c = 0; c < spectra_.size(); ++c) {
    tail_[c].resize(fft_.bins(), 0.0f);
    onset_[c].resize(fft_.bins());
    for (std::size_t k = 0; k < fft_.bins(); ++k) {
      const float power = std::norm(spectra_[c][k]), tail = keep * tail_[c][k];
      onset_[c][k] = std::max(0.0f, 1.0f - tail / (power + kTiny));
      tail_[c][k] = std::max(tail, power);
    }
  }
}

void Gcc::learn_noise() {
  window_is_noise_ = true;
  noise_psd_.resize(spectra_.size());
  ++noise_windows_;
  const float keep = static_cast<float>(noise_windows_ - 1) / static_cast<float>(noise_windows_);
  for (std::size_t c = 0; c < spectra_.size(); ++c) {
    auto& n = noise_psd_[c];
    n.resize(fft_.bins(), 0.0f);
    for (std::size_t k = 0; k < n.size(); ++k) n[k] = keep * n[k] + (1.0f - keep) * std::norm(spectra_[c][k]);
  }
}

void Gcc::cross_spectrum(int i, int j, std::vector<std::complex<float>>& out) const {
  out.resize(fft_.bins());
  fill_cross_spectrum(i, j, out.data());
}

void Gcc::fill_cross_spectrum(int i, int j, std::complex<float>* out) const {
  const auto& a = spectra_[static_cast<std::size_t>(i)];
  const auto& b = spectra_[static_cast<std::size_t>(j)];
  std::fill(out, out + first_bin_, std::complex<float>(0.0f, 0.0f));
  std::fill(out + last_bin_ + 1, out + fft_.bins(), std::complex<float>(0.0f, 0.0f));
  // One loop per weighting, so that each is a straight loop the compiler can vectorize.
  auto fill = [&](auto weight) {
    for (std::size_t k = first_bin_; k <= last_bin_; ++k) {
      const float re = a[k].real() * b[k].real() + a[k].imag() * b[k].imag();
      const float im = a[k].imag() * b[k].real() - a[k].real() * b[k].imag();
      const float w = weight(k, re, im);
      out[k] = {re * w, im * w};
    }
  };
  switch (options_.weighting) {
    case Weighting::kPhat:  // the default: its own loop, in both instruction sets
      phat_cross(a.data(), b.data(), out, first_bin_, last_bin_);
      break;
    case Weighting::kNone:
      fill([](std::size_t, float, float) { return 1.0f; });
      break;
    case Weighting::kScot: {
      const auto& gi = psd_[static_cast<std::size_t>(i)];
      const auto& gj = psd_[static_cast<std::size_t>(j)];
      fill([&](std::size_t k, float, float) { return 1.0f / (std::sqrt(gi[k] * gj[k]) + kTiny); });
      break;
    }
    case Weighting::kRoth: {
      const auto& gi = psd_[static_cast<std::size_t>(i)];
      fill([&](std::size_t k, float, float) { return 1.0f / (gi[k] + kTiny); });
      break;
    }
    case Weighting::kPhatBeta: {
      const auto half_beta = static_cast<float>(0.5 * options_.beta);
      fill([half_beta](std::size_t, float re, float im) { return 1.0f / (std::pow(re * re + im * im, half_beta) + kTiny); });
      break;
    }
  }
  if (!onset_.empty()) {
    const auto& oi = onset_[static_cast<std::size_t>(i)];
    const auto& oj = onset_[static_cast<std::size_t>(j)];
    for (std::size_t k = first_bin_; k <= last_bin_; ++k) out[k] *= oi[k] * oj[k];
  }
  if (window_is_noise_ || static_cast<std::size_t>(std::max(i, j)) >= presence_.size()) return;
  const auto& pi = presence_[static_cast<std::size_t>(i)];
  const auto& pj = presence_[static_cast<std::size_t>(j)];
  for (std::size_t k = first_bin_; k <= last_bin_; ++k) out[k] *= pi[k] * pj[k];
}

double Gcc::total_power(const std::complex<float>* cross, std::size_t bins) const { return weighted_power(cross, bins, fft_.size()); }

void Gcc::correlate(const std::vector<std::complex<float>>& cross) {
  // Zero-pad the spectrum: the inverse of length N·L samples the correlation every 1/L sample.
  const std::size_t n = fft_.size();
  if (!padded_fft_) {
    padded_fft_ = std::make_unique<dsp::RealFft>(n * static_cast<std::size_t>(interpolation()));
    padded_.assign(padded_fft_->bins(), {0.0f, 0.0f});
    correlation_.resize(padded_fft_->size());
  }
  std::copy(cross.begin(), cross.end(), padded_.begin());
  if (n % 2 == 0 && padded_fft_->size() > n) padded_[n / 2] *= 0.5f;  // the Nyquist bin is shared by ±N/2 once padded
  padded_fft_->inverse(padded_, correlation_);
  scale_ = static_cast<double>(padded_fft_->size()) / total_power(cross.data(), cross.size());  // inverse() divides by N·L
}

double Gcc::correlation_at(double lag_samples) const {
  const auto m = static_cast<long>(correlation_.size());
  const double x = lag_samples * interpolation();
  const double below = std::floor(x);
  const double frac = x - below;
  auto at = [&](long i) { return static_cast<double>(correlation_[static_cast<std::size_t>((i % m + m) % m)]); };
  const long i0 = static_cast<long>(below);
  return ((1.0 - frac) * at(i0) + frac * at(i0 + 1)) * scale_;
}

double Gcc::exact_correlation(const std::vector<std::complex<float>>& cross, double lag_samples) const {
  const std::size_t n = fft_.size();
  const double phase = 2.0 * M_PI * lag_samples / static_cast<double>(n);
  const std::complex<double> step(std::cos(phase), std::sin(phase));
  std::complex<double> turn(1.0, 0.0);
  double sum = 0.0, total = 0.0;
  for (std::size_t k = 0; k < cross.size(); ++k) {
    const double c = bin_count(k, n);
    const std::complex<double> g(cross[k]);
    sum += c * (g * turn).real();
    total += c * std::abs(g);
    turn *= step;
  }
  return sum / std::max(total, 1e-30);
}

LagEstimate Gcc::lag_of(const std::vector<std::complex<float>>& cross) {
  work_.assign(cross.begin(), cross.end());  // the inverse FFT overwrites its input
  return peak_of(cross.data(), work_.data(), total_power(cross.data(), cross.size()), cross.size(), options_.max_lag_samples);
}

LagEstimate Gcc::lag(int i, int j) { return lag(i, j, options_.max_lag_samples); }

LagEstimate Gcc::lag(int i, int j, double max_lag_samples) {
  const std::size_t bins = fft_.bins();
  fill_cross_spectrum(i, j, cross_.data());
  const double total = total_power(cross_.data(), bins);
  if (interpolation() == 1) return peak_of(cross_.data(), cross_.data(), total, bins, max_lag_samples);  // nothing reads cross_ after
  work_.assign(cross_.begin(), cross_.end());
  return peak_of(cross_.data(), work_.data(), total, bins, max_lag_samples);
}

LagEstimate Gcc::peak_of(const std::complex<float>* cross, std::complex<float>* work, double total, std::size_t size, double max_lag) {
  const std::size_t n = fft_.size(), bins = fft_.bins();
  const auto m = static_cast<long>(n);
  const int factor = interpolation();
  // coarse_[lag] = Σ c_k·Re(G_k·e^{2πik·lag/N}): N times the correlation, the 1/N folded into norm
  // (for a power-of-two N exactly the values a scaled inverse would give, once normalized). At
  // factor 1, `work` may be `cross` itself: nothing below reads the spectrum then.
  fft_.inverse_unscaled_destroying_input(std::span<std::complex<float>>(work, size), coarse_);
  const double norm = 1.0 / total;
  // |lag| < N/2 here, so negative lags wrap once.
  auto at = [&](long lag) { return static_cast<double>(coarse_[static_cast<std::size_t>(lag < 0 ? lag + m : lag)]); };
  // Fine lags are in units of 1/factor sample; the search covers |lag| ≤ max_lag.
  const long widest = m * factor / 2 - 1;  // lags wrap at half the (padded) window
  const long reach = max_lag * factor < static_cast<double>(widest) ? static_cast<long>(std::floor(max_lag * factor)) : widest;
  // Integer lags within reach; the fine lags around the best one reach out to the fractional limit.
  const long coarse_reach = std::min<long>(reach / factor, m / 2 - 1);
  long best = -coarse_reach;
  for (long lag = -coarse_reach; lag <= coarse_reach; ++lag)
    if (at(lag) > at(best)) best = lag;

  LagEstimate e;
  // Sharpness: against the highest correlation more than one sample (the main lobe) away.
  double second = -std::numeric_limits<double>::infinity();
  for (long lag = -coarse_reach; lag <= coarse_reach; ++lag)
    if (std::abs(lag - best) > 1) second = std::max(second, at(lag));
  // The outer peak (gcc.hpp): scanned from the end of the range inward, the first local maximum at
  // least two samples beyond the highest one and at least `outer_peak_ratio` of its height.
  const double maximum = at(best);
  bool moved = false;
  if (options_.outer_peak_ratio > 0 && best != 0) {
    const long side = best > 0 ? 1 : -1;
    for (long lag = side * coarse_reach; lag != best; lag -= side) {
      if (std::abs(lag) < std::abs(best) + 2) break;
      const double v = at(lag);
      const bool local = v >= at(lag - 1) && v >= at(lag + 1);
      if (local && v >= options_.outer_peak_ratio * maximum) {
        best = lag;
        moved = true;
        break;
      }
    }
  }
  double peak = 0.0, fine_lag = 0.0;
  if (factor == 1) {
    double offset = 0.0;
    if (best > -reach && best < reach) {
      const double l = at(best - 1), c = at(best), r = at(best + 1);
      const double denominator = l - 2 * c + r;
      if (denominator < 0) offset = std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5);
    }
    peak = at(best);
    fine_lag = static_cast<double>(best) + offset;
  } else {
    // The interpolant at best + r/factor, r = −factor − 1 … factor + 1: rotate the spectrum to the
    // coarse peak, then one dot product per fine lag with the precomputed twiddles.
    const std::size_t rotation = static_cast<std::size_t>(((best % m) + m) % m);
    std::size_t t = 0;  // k·rotation mod N
    for (std::size_t k = 0; k < bins; ++k, t = t + rotation >= n ? t + rotation - n : t + rotation) {
      const float gr = cross[k].real(), gi = cross[k].imag();
      h_re_[k] = gr * turn_re_[t] - gi * turn_im_[t];
      h_im_[k] = gr * turn_im_[t] + gi * turn_re_[t];
    }
    const std::size_t rows = fine_.size();
    long best_row = -1;
    for (std::size_t r = 0; r < rows; ++r) {
      const long fine = best * factor + static_cast<long>(r) - factor - 1;
      if (std::abs(fine) > reach) {
        fine_[r] = -std::numeric_limits<float>::infinity();
        continue;
      }
      fine_[r] = dot(h_re_.data(), h_im_.data(), zoom_re_.data() + r * bins, zoom_im_.data() + r * bins, bins);  // unscaled, as coarse_
      if (best_row < 0 || fine_[r] > fine_[static_cast<std::size_t>(best_row)]) best_row = static_cast<long>(r);
    }
    const auto br = static_cast<std::size_t>(best_row);
    double offset = 0.0;
    if (br > 0 && br + 1 < rows && std::isfinite(fine_[br - 1]) && std::isfinite(fine_[br + 1])) {
      const double l = fine_[br - 1], c = fine_[br], r = fine_[br + 1];
      const double denominator = l - 2 * c + r;
      if (denominator < 0) offset = std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5);
    }
    peak = fine_[br];
    fine_lag = (static_cast<double>(best * factor + best_row - factor - 1) + offset) / factor;
  }
  e.lag_samples = fine_lag;
  if (moved) peak = maximum;  // the window's confidence stays the highest peak's
  e.peak = peak * norm;
  e.sharpness = peak > 0 ? std::clamp(1.0 - std::max(second, 0.0) / peak, 0.0, 1.0) : 0.0;
  return e;
}

}  // namespace percept::audio
