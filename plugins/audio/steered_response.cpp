#include "steered_response.hpp"

#include <cmath>
#include <stdexcept>

namespace percept::audio {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

SteeredResponse::SteeredResponse(const ArrayGeometry& geometry, int window_samples, int sample_rate, SrpOptions options)
    : options_(std::move(options)), rate_(sample_rate), gcc_(window_samples, sample_rate, options_.gcc) {
  if (!(options_.resolution_deg > 0)) throw std::invalid_argument("the grid resolution must be > 0°");
  for (int i = 0; i < geometry.size(); ++i)
    for (int j = i + 1; j < geometry.size(); ++j) {
      const auto& a = geometry.microphones[static_cast<std::size_t>(i)].position;
      const auto& b = geometry.microphones[static_cast<std::size_t>(j)].position;
      pairs_.emplace_back(i, j);
      baselines_.push_back({b[0] - a[0], b[1] - a[1]});
    }
  cross_.resize(pairs_.size());
  const double span = options_.front_only ? 180.0 : 360.0;
  const int steps = static_cast<int>(std::round(span / options_.resolution_deg));
  // 0–180° includes both ends (the axis directions); 0–360° wraps, so 360° is 0°.
  for (int s = 0; s < steps + (options_.front_only ? 1 : 0); ++s) grid_deg_.push_back(s * span / steps);
  response_.assign(grid_deg_.size(), 0.0);
}

double SteeredResponse::lag_samples(std::size_t pair, double azimuth_deg) const {
  const auto& b = baselines_[pair];
  return (b[0] * std::cos(azimuth_deg * kDeg) + b[1] * std::sin(azimuth_deg * kDeg)) / options_.speed_of_sound * rate_;
}

double SteeredResponse::exact_power(double azimuth_deg) const {
  double sum = 0.0;
  for (std::size_t p = 0; p < pairs_.size(); ++p) sum += gcc_.exact_correlation(cross_[p], lag_samples(p, azimuth_deg));
  return sum / static_cast<double>(pairs_.size());
}

SrpEstimate SteeredResponse::locate(const std::vector<std::span<const float>>& channels, double time_s) {
  gcc_.analyze(channels, time_s);
  std::fill(response_.begin(), response_.end(), 0.0);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    gcc_.cross_spectrum(pairs_[p].first, pairs_[p].second, cross_[p]);
    gcc_.correlate(cross_[p]);
    for (std::size_t g = 0; g < grid_deg_.size(); ++g) response_[g] += gcc_.correlation_at(lag_samples(p, grid_deg_[g]));
  }
  for (double& r : response_) r /= static_cast<double>(pairs_.size());
  std::size_t best = 0;
  for (std::size_t g = 1; g < response_.size(); ++g)
    if (response_[g] > response_[best]) best = g;
  // Golden-section search for the maximum of the exact response within one grid step either side.
  const double step = options_.resolution_deg;
  double lo = grid_deg_[best] - step, hi = grid_deg_[best] + step;
  if (options_.front_only) lo = std::max(lo, 0.0), hi = std::min(hi, 180.0);
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double fa = exact_power(a), fb = exact_power(b);
  while (hi - lo > 1e-4) {
    if (fa < fb) {
      lo = a, a = b, fa = fb;
      b = lo + ratio * (hi - lo), fb = exact_power(b);
    } else {
      hi = b, b = a, fb = fa;
      a = hi - ratio * (hi - lo), fa = exact_power(a);
    }
  }
  SrpEstimate e;
  e.azimuth_deg = 0.5 * (lo + hi);
  e.power = exact_power(e.azimuth_deg);
  // The grid point itself may beat the refined one when the peak sits at the edge of the range.
  if (exact_power(grid_deg_[best]) > e.power) {
    e.azimuth_deg = grid_deg_[best];
    e.power = exact_power(e.azimuth_deg);
  }
  if (!options_.front_only) e.azimuth_deg = std::fmod(e.azimuth_deg + 360.0, 360.0);
  return e;
}

}  // namespace percept::audio
