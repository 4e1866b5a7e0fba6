#include "acoustics/image_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace percept::acoustics {
namespace {

// The image coordinates along one axis, relative to the microphone. An image's distance is
// √(dx² + dy² + dz²) and its gain the product of the three axes' gains, so the 3-D lattice is the
// product of three short 1-D lists.
struct AxisImage {
  double offset;  // image coordinate − microphone coordinate
  double gain;    // β_low^|m − q| · β_high^|m|
  int order;      // |m − q| + |m|
};

std::vector<AxisImage> axis_images(double source, double mic, double length, double beta_low, double beta_high, double reach,
                                   int max_order) {
  std::vector<AxisImage> images;
  const auto m_max = static_cast<long long>(std::ceil(reach / (2 * length))) + 1;
  for (long long m = -m_max; m <= m_max; ++m) {
    for (int q = 0; q <= 1; ++q) {
      const double offset = (1 - 2 * q) * source - mic + 2.0 * static_cast<double>(m) * length;
      if (std::fabs(offset) > reach) continue;
      const auto low = static_cast<int>(std::llabs(m - q)), high = static_cast<int>(std::llabs(m));
      if (max_order >= 0 && low + high > max_order) continue;
      const double gain = std::pow(beta_low, low) * std::pow(beta_high, high);  // pow(0, 0) = 1: the direct path
      if (gain == 0) continue;
      images.push_back({offset, gain, low + high});
    }
  }
  // Nearest first, so the nested loops below stop at the first image beyond reach.
  std::sort(images.begin(), images.end(), [](const AxisImage& a, const AxisImage& b) {
    const double fa = std::fabs(a.offset), fb = std::fabs(b.offset);
    return fa != fb ? fa < fb : a.offset < b.offset;
  });
  return images;
}

}  // namespace

void allen_berkley_high_pass(std::span<float> signal, double cutoff_hz, int sample_rate) {
  const double w = 2.0 * std::numbers::pi * cutoff_hz / sample_rate;
  const double r = std::exp(-w);
  const double b1 = 2.0 * r * std::cos(w), b2 = -r * r, a1 = -(1.0 + r);
  double y1 = 0, y2 = 0;  // the recursive part's last two outputs
  for (float& x : signal) {
    const double y0 = b1 * y1 + b2 * y2 + x;
    x = static_cast<float>(y0 + a1 * y1 + r * y2);
    y2 = y1;
    y1 = y0;
  }
}

std::size_t ImageSourceModel::default_length(const ShoeboxRoom& room, const RirConfig& config) {
  const double t60 = room.predicted_t60(T60Formula::kImageLattice, config.speed_of_sound);
  if (!std::isfinite(t60))
    throw std::invalid_argument("the RIR never decays (an axis whose two walls absorb nothing): give RirConfig::length");
  const double seconds = std::max(t60, room.diagonal() / config.speed_of_sound);
  return static_cast<std::size_t>(std::ceil(seconds * config.sample_rate)) + static_cast<std::size_t>(config.fractional_delay_taps / 2) +
         static_cast<std::size_t>(config.fractional_delay_taps);
}

ImageSourceModel::ImageSourceModel(const ShoeboxRoom& room, const RirConfig& config)
    : room_(room), config_(config), delay_(config.fractional_delay_taps) {
  if (config.sample_rate <= 0) throw std::invalid_argument(fmt::format("sample rate must be positive, got {}", config.sample_rate));
  if (!(config.speed_of_sound > 0))
    throw std::invalid_argument(fmt::format("speed of sound must be positive, got {}", config.speed_of_sound));
  if (config.min_order < 0 || config.max_order < -1 || (config.max_order >= 0 && config.min_order > config.max_order))
    throw std::invalid_argument(fmt::format("reflection orders must satisfy 0 ≤ min_order ≤ max_order (or max_order = −1), got {} and {}",
                                            config.min_order, config.max_order));
  if (config.high_pass && !(config.high_pass_hz > 0 && config.high_pass_hz < 0.5 * config.sample_rate))
    throw std::invalid_argument(
        fmt::format("high-pass cutoff must be in (0, {}) Hz, got {}", 0.5 * config.sample_rate, config.high_pass_hz));
  for (double b : room.reflection)
    if (!(b >= 0 && b <= 1)) throw std::invalid_argument(fmt::format("reflection coefficients must be in [0, 1], got {}", b));
  // A delayed impulse reaches at most taps / 2 samples before its delay.
  lead_ = static_cast<std::size_t>(config.fractional_delay_taps / 2);
  length_ = config.length > 0 ? config.length : default_length(room, config);
  if (length_ <= lead_) throw std::invalid_argument(fmt::format("an RIR of {} samples is shorter than its lead of {}", length_, lead_));
  max_distance_ = (static_cast<double>(length_ - 1 - lead_) + delay_.half_width()) * config.speed_of_sound / config.sample_rate;
}

std::vector<float> ImageSourceModel::rir(const Vec3& source, const Vec3& mic) const {
  std::vector<float> out(length_, 0.0f);
  add_rir(source, mic, out);
  return out;
}

std::size_t ImageSourceModel::add_rir(const Vec3& source, const Vec3& mic, std::span<float> out) const {
  room_.require_inside(source, "the source");
  room_.require_inside(mic, "the microphone");
  if (distance(source, mic) < 0.01) throw std::invalid_argument("the source is within 1 cm of the microphone");
  if (out.size() < length_) throw std::invalid_argument(fmt::format("add_rir: {} samples do not hold an RIR of {}", out.size(), length_));

  const std::span<float> rir = out.first(length_);
  std::vector<float> scratch;
  std::span<float> target = rir;
  if (config_.high_pass) {  // filter this RIR alone, not what `out` already holds
    scratch.assign(length_, 0.0f);
    target = scratch;
  }

  const double reach = max_distance_, reach2 = reach * reach;
  const int max_order = config_.max_order;
  const auto& b = room_.reflection;
  const auto xs = axis_images(source.x, mic.x, room_.size.x, b[kWallX0], b[kWallX1], reach, max_order);
  const auto ys = axis_images(source.y, mic.y, room_.size.y, b[kWallY0], b[kWallY1], reach, max_order);
  const auto zs = axis_images(source.z, mic.z, room_.size.z, b[kFloor], b[kCeiling], reach, max_order);
  const double samples_per_metre = config_.sample_rate / config_.speed_of_sound;
  std::size_t count = 0;
  for (const AxisImage& ix : xs) {
    const double dx2 = ix.offset * ix.offset;
    if (dx2 > reach2) break;
    for (const AxisImage& iy : ys) {
      const double dxy2 = dx2 + iy.offset * iy.offset;
      if (dxy2 > reach2) break;
      const int order_xy = ix.order + iy.order;
      if (max_order >= 0 && order_xy > max_order) continue;
      const double gain_xy = ix.gain * iy.gain / (4.0 * std::numbers::pi);
      for (const AxisImage& iz : zs) {
        const double d2 = dxy2 + iz.offset * iz.offset;
        if (d2 > reach2) break;
        const int order = order_xy + iz.order;
        if (order < config_.min_order || (max_order >= 0 && order > max_order)) continue;
        const double d = std::sqrt(d2);
        delay_.add(target, static_cast<double>(lead_) + d * samples_per_metre, gain_xy * iz.gain / d);
        ++count;
      }
    }
  }
  if (config_.high_pass) {
    allen_berkley_high_pass(target, config_.high_pass_hz, config_.sample_rate);
    for (std::size_t i = 0; i < length_; ++i) rir[i] += target[i];
  }
  return count;
}

}  // namespace percept::acoustics
