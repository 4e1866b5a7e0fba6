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

// One part's FFTs, RIR spectra and cross-fade weights; anchor(j) adds anchor j's convolution to `out`.
class MovingSourceRenderer::PartState {
 public:
  PartState(const Part& part, std::size_t total, std::size_t mics, dsp::FftBackend backend)
      : part_(part),
        hop_(part.hop),
        length_(part.model.length()),
        total_(total),
        lead_(static_cast<long long>(part.model.lead())),
        rate_(part.model.config().sample_rate),
        // Anchor j's convolution covers outputs [j·hop − hop, j·hop + hop), which are the convolution's
        // samples `lead` later (image_source.hpp) and need the inputs from j·hop − hop + lead − (length − 1)
        // on; an FFT of at least 2·hop + length − 1 holds them without wrap-around (overlap-save: the first
        // length − 1 outputs of the frame are discarded).
        span_(2 * hop_ + length_ - 1),
        fft_(dsp::good_fft_size(span_), backend),
        frame_(fft_.size()),
        rir_(fft_.size()),
        input_spectrum_(fft_.bins()),
        product_(fft_.bins()),
        rir_spectra_(mics, std::vector<std::complex<float>>(fft_.bins())),
        last_mics_(mics),
        have_(mics, false),
        weight_(2 * hop_) {  // cos² over the anchor's two hops, 1 at the anchor
    for (std::size_t i = 0; i < 2 * hop_; ++i) {
      const double u = (static_cast<double>(i) - static_cast<double>(hop_)) / static_cast<double>(hop_);
      const double c = std::cos(0.5 * std::numbers::pi * u);
      weight_[i] = static_cast<float>(c * c);
    }
  }

  std::size_t hop() const { return hop_; }
  std::size_t anchors() const { return (total_ + hop_ - 1) / hop_ + 1; }
  double anchor_time(std::size_t j) const { return static_cast<double>(j * hop_) / rate_; }

  void anchor(std::size_t j, const Placement& p, std::span<const float> signal, std::vector<std::vector<float>>& out, RenderStats& stats) {
    const std::size_t mics = out.size();
    const auto anchor = static_cast<long long>(j * hop_);
    if (p.mics.size() != mics)
      throw std::invalid_argument(fmt::format("render: the placement has {} microphones at t = {} s, {} at t = 0", p.mics.size(),
                                              static_cast<double>(anchor) / rate_, mics));
    for (std::size_t m = 0; m < mics; ++m) {
      if (have_[m] && p.source == last_source_ && p.mics[m] == last_mics_[m]) continue;
      std::fill(rir_.begin(), rir_.end(), 0.0f);
      part_.model.add_rir(p.source, p.mics[m], rir_);
      fft_.forward(rir_, rir_spectra_[m]);
      last_mics_[m] = p.mics[m];
      have_[m] = true;
      ++stats.rirs;
    }
    last_source_ = p.source;
    ++stats.anchors;

    const long long first_input = anchor - static_cast<long long>(hop_) + lead_ - static_cast<long long>(length_ - 1);
    std::fill(frame_.begin(), frame_.end(), 0.0f);
    const long long lo = std::max<long long>(0, first_input);
    const long long hi = std::min<long long>(static_cast<long long>(total_), first_input + static_cast<long long>(span_));
    for (long long i = lo; i < hi; ++i) frame_[static_cast<std::size_t>(i - first_input)] = signal[static_cast<std::size_t>(i)];
    fft_.forward(frame_, input_spectrum_);

    const long long first_output = anchor - static_cast<long long>(hop_);
    const auto i_lo = static_cast<std::size_t>(std::max<long long>(0, -first_output));
    const auto i_hi =
        static_cast<std::size_t>(std::clamp<long long>(static_cast<long long>(total_) - first_output, 0, 2 * static_cast<long long>(hop_)));
    if (i_lo >= i_hi) return;
    for (std::size_t m = 0; m < mics; ++m) {
      for (std::size_t k = 0; k < product_.size(); ++k) product_[k] = input_spectrum_[k] * rir_spectra_[m][k];
      fft_.inverse(product_, frame_);
      std::vector<float>& dst = out[m];
      const float* y = frame_.data() + (length_ - 1);
      for (std::size_t i = i_lo; i < i_hi; ++i)
        dst[static_cast<std::size_t>(first_output + static_cast<long long>(i))] += weight_[i] * y[i];
    }
  }

 private:
  const Part& part_;
  std::size_t hop_, length_, total_;
  long long lead_;
  int rate_;
  std::size_t span_;
  dsp::RealFft fft_;
  std::vector<float> frame_, rir_;
  std::vector<std::complex<float>> input_spectrum_, product_;
  std::vector<std::vector<std::complex<float>>> rir_spectra_;
  std::vector<Vec3> last_mics_;
  Vec3 last_source_;
  std::vector<bool> have_;
  std::vector<float> weight_;
};

void MovingSourceRenderer::render_part(const Part& part, std::span<const float> signal, const PlacementAt& placement,
                                       std::vector<std::vector<float>>& out, RenderStats& stats) const {
  PartState state(part, signal.size(), out.size(), backend_);
  for (std::size_t j = 0; j < state.anchors(); ++j) state.anchor(j, placement(state.anchor_time(j)), signal, out, stats);
}

StreamingRender::StreamingRender(const MovingSourceRenderer& renderer, std::vector<float> signal, std::size_t microphones)
    : signal_(std::move(signal)) {
  if (microphones == 0) throw std::invalid_argument("render: the placement has no microphones");
  for (const auto& part : renderer.parts_) {
    parts_.push_back(std::make_unique<MovingSourceRenderer::PartState>(part, signal_.size(), microphones, renderer.backend_));
    out_.emplace_back(microphones, std::vector<float>(signal_.size(), 0.0f));
    next_anchor_.push_back(0);
  }
}

StreamingRender::~StreamingRender() = default;
StreamingRender::StreamingRender(StreamingRender&&) noexcept = default;
StreamingRender& StreamingRender::operator=(StreamingRender&&) noexcept = default;

void StreamingRender::render_until(std::size_t n, const PlacementAt& placement) {
  n = std::min(n, signal_.size());
  RenderStats stats;
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    MovingSourceRenderer::PartState& part = *parts_[k];
    // Output i is final once every anchor whose two hops cover it is in: anchors up to ⌊i / hop⌋ + 1.
    const std::size_t needed = n == 0 ? 0 : std::min(part.anchors(), (n - 1) / part.hop() + 2);
    for (; next_anchor_[k] < needed; ++next_anchor_[k])
      part.anchor(next_anchor_[k], placement(part.anchor_time(next_anchor_[k])), signal_, out_[k], stats);
  }
}

float StreamingRender::sample(std::size_t m, std::size_t i) const {
  float sum = 0.0f;
  for (const auto& part : out_) sum += part[m][i];
  return sum;
}

}  // namespace percept::acoustics
