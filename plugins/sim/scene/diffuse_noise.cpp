#include "scene/diffuse_noise.hpp"

#include <cmath>
#include <complex>
#include <numbers>

#include "percept/dsp/fft.hpp"

namespace percept::scene {

double diffuse_coherence(DiffuseField field, double frequency, double distance, double speed_of_sound) {
  const double x = 2.0 * std::numbers::pi * frequency * distance / speed_of_sound;
  if (field == DiffuseField::kCylindrical) return std::cyl_bessel_j(0.0, x);
  return std::fabs(x) < 1e-9 ? 1.0 : std::sin(x) / x;
}

void symmetric_eigen(std::vector<double>& a, std::vector<double>& v, std::size_t n) {
  v.assign(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) v[i * n + i] = 1.0;
  for (int sweep = 0; sweep < 64; ++sweep) {
    double off = 0, total = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) (i == j ? total : off) += a[i * n + j] * a[i * n + j];
    if (off <= 1e-24 * (total + off)) return;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        const double apq = a[p * n + q];
        if (std::fabs(apq) < 1e-300) continue;
        // The rotation that zeroes a[p][q] (Golub & Van Loan, algorithm 8.4.1).
        const double theta = (a[q * n + q] - a[p * n + p]) / (2.0 * apq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (std::size_t k = 0; k < n; ++k) {
          const double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = c * akp - s * akq;
          a[k * n + q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = c * apk - s * aqk;
          a[q * n + k] = s * apk + c * aqk;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
  }
}

std::vector<std::vector<float>> diffuse_noise(std::span<const Vec3> mics, std::size_t samples, int sample_rate, double speed_of_sound,
                                              DiffuseField field, NoiseSpectrum spectrum, Rng& rng) {
  const std::size_t m = mics.size();
  std::vector<std::vector<float>> out(m, std::vector<float>(samples, 0.0f));
  if (m == 0 || samples == 0) return out;
  std::size_t n = dsp::good_fft_size(samples);
  while (n % 2 != 0) n = dsp::good_fft_size(n + 1);
  dsp::RealFft fft(n);
  std::vector<std::vector<std::complex<float>>> white(m, std::vector<std::complex<float>>(fft.bins()));
  std::vector<float> frame(n);
  for (std::size_t c = 0; c < m; ++c) {
    for (float& x : frame) x = static_cast<float>(rng.normal());
    fft.forward(frame, white[c]);
  }
  std::vector<double> gamma(m * m), vectors;
  std::vector<std::vector<std::complex<float>>> mixed(m, std::vector<std::complex<float>>(fft.bins()));
  std::vector<double> mixing(m * m);
  for (std::size_t k = 1; k < fft.bins(); ++k) {
    const double f = static_cast<double>(k) * sample_rate / static_cast<double>(n);
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m; ++b)
        gamma[a * m + b] = a == b ? 1.0 : diffuse_coherence(field, f, acoustics::distance(mics[a], mics[b]), speed_of_sound);
    symmetric_eigen(gamma, vectors, m);
    // Pink: power ∝ 1/f, held below 50 Hz so the lowest bins do not dominate.
    const double shape = spectrum == NoiseSpectrum::kPink ? std::sqrt(50.0 / std::max(f, 50.0)) : 1.0;
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = 0; b < m; ++b) mixing[a * m + b] = vectors[a * m + b] * std::sqrt(std::max(0.0, gamma[b * m + b])) * shape;
    for (std::size_t a = 0; a < m; ++a) {
      std::complex<double> sum = 0;
      for (std::size_t b = 0; b < m; ++b) sum += mixing[a * m + b] * std::complex<double>(white[b][k]);
      mixed[a][k] = std::complex<float>(sum);
    }
  }
  double power = 0;
  for (std::size_t c = 0; c < m; ++c) {
    mixed[c][0] = 0;
    fft.inverse(mixed[c], frame);
    std::copy(frame.begin(), frame.begin() + static_cast<std::ptrdiff_t>(samples), out[c].begin());
    for (std::size_t i = 0; i < samples; ++i) power += static_cast<double>(out[c][i]) * out[c][i];
  }
  power /= static_cast<double>(m * samples);
  const auto gain = static_cast<float>(power > 0 ? 1.0 / std::sqrt(power) : 0.0);
  for (auto& ch : out)
    for (float& x : ch) x *= gain;
  return out;
}

}  // namespace percept::scene
