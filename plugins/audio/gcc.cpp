#include "gcc.hpp"

#include <algorithm>
#include <cmath>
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
}  // namespace

Gcc::Gcc(int window_samples, int sample_rate, GccOptions options)
    : window_(window_samples),
      rate_(sample_rate),
      options_(std::move(options)),
      fft_(static_cast<std::size_t>(window_samples)),
      inverse_(static_cast<std::size_t>(window_samples) * static_cast<std::size_t>(std::max(1, options_.interpolation))),
      taper_(make_taper(options_.window, window_samples)),
      scratch_(static_cast<std::size_t>(window_samples)),
      padded_(inverse_.bins()),
      correlation_(inverse_.size()) {
  const double bin_hz = static_cast<double>(rate_) / window_;
  first_bin_ = static_cast<std::size_t>(std::ceil(options_.min_freq_hz / bin_hz));
  last_bin_ = options_.max_freq_hz > 0 ? static_cast<std::size_t>(std::floor(options_.max_freq_hz / bin_hz)) : fft_.bins() - 1;
  last_bin_ = std::min(last_bin_, fft_.bins() - 1);
  if (first_bin_ > last_bin_) throw std::invalid_argument("the frequency band holds no FFT bin");
}

void Gcc::analyze(const std::vector<std::span<const float>>& channels) {
  spectra_.resize(channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    for (int n = 0; n < window_; ++n)
      scratch_[static_cast<std::size_t>(n)] = channels[c][static_cast<std::size_t>(n)] * taper_[static_cast<std::size_t>(n)];
    spectra_[c].resize(fft_.bins());
    fft_.forward(scratch_, spectra_[c]);
  }
}

void Gcc::cross_spectrum(int i, int j, std::vector<std::complex<float>>& out) const {
  const auto& a = spectra_[static_cast<std::size_t>(i)];
  const auto& b = spectra_[static_cast<std::size_t>(j)];
  out.assign(fft_.bins(), {0.0f, 0.0f});
  constexpr double kTiny = 1e-20;  // keeps silent bins finite under PHAT-like weightings
  for (std::size_t k = first_bin_; k <= last_bin_; ++k) {
    const std::complex<double> cross = std::complex<double>(a[k]) * std::conj(std::complex<double>(b[k]));
    double weight = 1.0;
    switch (options_.weighting) {
      case Weighting::kPhat:
        weight = 1.0 / (std::abs(cross) + kTiny);
        break;
      case Weighting::kNone:
        weight = 1.0;
        break;
      case Weighting::kScot:
        weight = 1.0 / (std::sqrt(std::norm(std::complex<double>(a[k])) * std::norm(std::complex<double>(b[k]))) + kTiny);
        break;
      case Weighting::kRoth:
        weight = 1.0 / (std::norm(std::complex<double>(a[k])) + kTiny);
        break;
      case Weighting::kPhatBeta:
        weight = 1.0 / (std::pow(std::abs(cross), options_.beta) + kTiny);
        break;
    }
    out[k] = std::complex<float>(cross * weight);
  }
}

LagEstimate Gcc::lag_of(const std::vector<std::complex<float>>& cross) {
  // Zero-pad the spectrum: the inverse of length N·L samples the correlation every 1/L sample.
  const std::size_t n = fft_.size();
  std::fill(padded_.begin(), padded_.end(), std::complex<float>(0.0f, 0.0f));
  double total = 0.0;
  for (std::size_t k = 0; k < cross.size(); ++k) {
    padded_[k] = cross[k];
    total += (k == 0 || k == n / 2 ? 1.0 : 2.0) * std::abs(cross[k]);
  }
  if (n % 2 == 0 && inverse_.size() > n) padded_[n / 2] *= 0.5f;  // the Nyquist bin is shared by ±N/2 once padded
  inverse_.inverse(padded_, correlation_);
  const int factor = std::max(1, options_.interpolation);
  const double scale = static_cast<double>(inverse_.size()) / std::max(total, 1e-30);  // inverse() divides by N·L
  const auto m = static_cast<long>(correlation_.size());
  const long reach = std::min<long>(static_cast<long>(std::floor(options_.max_lag_samples * factor)), m / 2 - 1);
  auto at = [&](long lag) { return static_cast<double>(correlation_[static_cast<std::size_t>((lag % m + m) % m)]); };
  long best = -reach;
  for (long lag = -reach; lag <= reach; ++lag)
    if (at(lag) > at(best)) best = lag;
  double offset = 0.0;
  if (best > -reach && best < reach) {
    const double l = at(best - 1), c = at(best), r = at(best + 1);
    const double denominator = l - 2 * c + r;
    if (denominator < 0) offset = std::clamp(0.5 * (l - r) / denominator, -0.5, 0.5);
  }
  LagEstimate e;
  e.lag_samples = (static_cast<double>(best) + offset) / factor;
  e.peak = at(best) * scale;
  // Sharpness: against the highest correlation more than one sample (the main lobe) away.
  double second = 0.0;
  for (long lag = -reach; lag <= reach; ++lag)
    if (std::abs(lag - best) > factor) second = std::max(second, at(lag));
  e.sharpness = at(best) > 0 ? std::clamp(1.0 - second / at(best), 0.0, 1.0) : 0.0;
  return e;
}

LagEstimate Gcc::lag(int i, int j) {
  cross_spectrum(i, j, cross_);
  return lag_of(cross_);
}

}  // namespace percept::audio
