#include "acoustics/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace percept::acoustics {

Trajectory::Trajectory(std::vector<double> times, std::vector<Vec3> points) : times_(std::move(times)), points_(std::move(points)) {
  if (times_.empty() || times_.size() != points_.size())
    throw std::invalid_argument(
        fmt::format("a trajectory needs one point per time and at least one, got {} times and {} points", times_.size(), points_.size()));
  for (std::size_t i = 1; i < times_.size(); ++i)
    if (!(times_[i] > times_[i - 1]))
      throw std::invalid_argument(fmt::format("trajectory times must increase, but {} follows {}", times_[i], times_[i - 1]));
}

Vec3 Trajectory::at(double t) const {
  if (t <= times_.front()) return points_.front();
  if (t >= times_.back()) return points_.back();
  const auto i = static_cast<std::size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin());
  const double u = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
  const Vec3 &a = points_[i - 1], &b = points_[i];
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
}

MovingSourceRenderer::MovingSourceRenderer(const ShoeboxRoom& room, const RirConfig& rir, const RendererConfig& config,
                                           dsp::FftBackend backend)
    : backend_(backend) {
  if (config.block <= 0 || config.late_every <= 0)
    throw std::invalid_argument(fmt::format("renderer block ({}) and late_every ({}) must be positive", config.block, config.late_every));
  if (config.early_max_order < -1) throw std::invalid_argument("renderer early_max_order must be ≥ −1");
  if (!dsp::fft_backend_available(backend)) throw std::invalid_argument("renderer: the FFT backend is not in this build");
  const ImageSourceModel full(room, rir);
  rir_length_ = full.length();
  const auto block = static_cast<std::size_t>(config.block);
  const int k = config.early_max_order;
  const bool split = k >= 0 && config.late_every > 1 && (rir.max_order < 0 || rir.max_order > k) && rir.min_order <= k;
  if (!split) {
    parts_.push_back({full, block});
    return;
  }
  RirConfig early = rir, late = rir;
  early.max_order = k;
  late.min_order = k + 1;
  // An image of order o is at most (o + 1) room diagonals away; beyond its last arrival the early part
  // needs the delay window and the decay of the high-pass filter's poles (e^−14 ≈ 10⁻⁶ of the peak).
  const double farthest = (k + 1) * room.diagonal() * rir.sample_rate / rir.speed_of_sound;
  double settle = 0;
  if (rir.high_pass) settle = 14.0 / (2.0 * std::numbers::pi * rir.high_pass_hz / rir.sample_rate);
  early.length = std::min(rir_length_, static_cast<std::size_t>(std::ceil(farthest + settle)) + full.lead() +
                                           static_cast<std::size_t>(rir.fractional_delay_taps));
  late.length = rir_length_;
  parts_.push_back({ImageSourceModel(room, early), block});
  parts_.push_back({ImageSourceModel(room, late), block * static_cast<std::size_t>(config.late_every)});
}

std::vector<std::vector<float>> MovingSourceRenderer::render(std::span<const float> signal, const Trajectory& source,
                                                             std::span<const Vec3> mics, RenderStats* stats) const {
  const std::vector<Vec3> fixed(mics.begin(), mics.end());
  return render(
      signal,
      [&](double t) {
        return Placement{source.at(t), fixed};
      },
      stats);
}

std::vector<std::vector<float>> MovingSourceRenderer::render(std::span<const float> signal, const PlacementAt& placement,
                                                             RenderStats* stats) const {
  const std::size_t mics = placement(0.0).mics.size();
  if (mics == 0) throw std::invalid_argument("render: the placement has no microphones");
  std::vector<std::vector<float>> out(mics, std::vector<float>(signal.size(), 0.0f));
  RenderStats local;
  if (!signal.empty())
    for (const Part& part : parts_) render_part(part, signal, placement, out, local);
  if (stats != nullptr) *stats = local;
  return out;
}

void MovingSourceRenderer::render_part(const Part& part, std::span<const float> signal, const PlacementAt& placement,
                                       std::vector<std::vector<float>>& out, RenderStats& stats) const {
  const std::size_t hop = part.hop, length = part.model.length(), mics = out.size(), total = signal.size();
  const auto lead = static_cast<long long>(part.model.lead());
  const int rate = part.model.config().sample_rate;
  // Anchor j's convolution covers outputs [j·hop − hop, j·hop + hop), which are the convolution's
  // samples `lead` later (image_source.hpp) and need the inputs from j·hop − hop + lead − (length − 1)
  // on; an FFT of at least 2·hop + length − 1 holds them without wrap-around (overlap-save: the first
  // length − 1 outputs of the frame are discarded).
  const std::size_t span = 2 * hop + length - 1;
  dsp::RealFft fft(dsp::good_fft_size(span), backend_);
  const std::size_t n = fft.size();
  std::vector<float> frame(n), rir(n);
  std::vector<std::complex<float>> input_spectrum(fft.bins()), product(fft.bins());
  std::vector<std::vector<std::complex<float>>> rir_spectra(mics, std::vector<std::complex<float>>(fft.bins()));
  std::vector<Vec3> last_mics(mics);
  Vec3 last_source;
  std::vector<bool> have(mics, false);

  std::vector<float> weight(2 * hop);  // cos² over the anchor's two hops, 1 at the anchor
  for (std::size_t i = 0; i < 2 * hop; ++i) {
    const double u = (static_cast<double>(i) - static_cast<double>(hop)) / static_cast<double>(hop);
    const double c = std::cos(0.5 * std::numbers::pi * u);
    weight[i] = static_cast<float>(c * c);
  }

  const std::size_t anchors = (total + hop - 1) / hop + 1;
  for (std::size_t j = 0; j < anchors; ++j) {
    const auto anchor = static_cast<long long>(j * hop);
    const Placement p = placement(static_cast<double>(anchor) / rate);
    if (p.mics.size() != mics)
      throw std::invalid_argument(fmt::format("render: the placement has {} microphones at t = {} s, {} at t = 0", p.mics.size(),
                                              static_cast<double>(anchor) / rate, mics));
    for (std::size_t m = 0; m < mics; ++m) {
      if (have[m] && p.source == last_source && p.mics[m] == last_mics[m]) continue;
      std::fill(rir.begin(), rir.end(), 0.0f);
      part.model.add_rir(p.source, p.mics[m], rir);
      fft.forward(rir, rir_spectra[m]);
      last_mics[m] = p.mics[m];
      have[m] = true;
      ++stats.rirs;
    }
    last_source = p.source;
    ++stats.anchors;

    const long long first_input = anchor - static_cast<long long>(hop) + lead - static_cast<long long>(length - 1);
    std::fill(frame.begin(), frame.end(), 0.0f);
    const long long lo = std::max<long long>(0, first_input);
    const long long hi = std::min<long long>(static_cast<long long>(total), first_input + static_cast<long long>(span));
    for (long long i = lo; i < hi; ++i) frame[static_cast<std::size_t>(i - first_input)] = signal[static_cast<std::size_t>(i)];
    fft.forward(frame, input_spectrum);

    const long long first_output = anchor - static_cast<long long>(hop);
    const auto i_lo = static_cast<std::size_t>(std::max<long long>(0, -first_output));
    const auto i_hi =
        static_cast<std::size_t>(std::clamp<long long>(static_cast<long long>(total) - first_output, 0, 2 * static_cast<long long>(hop)));
    if (i_lo >= i_hi) continue;
    for (std::size_t m = 0; m < mics; ++m) {
      for (std::size_t k = 0; k < product.size(); ++k) product[k] = input_spectrum[k] * rir_spectra[m][k];
      fft.inverse(product, frame);
      std::vector<float>& dst = out[m];
      const float* y = frame.data() + (length - 1);
      for (std::size_t i = i_lo; i < i_hi; ++i) dst[static_cast<std::size_t>(first_output + static_cast<long long>(i))] += weight[i] * y[i];
    }
  }
}

}  // namespace percept::acoustics
