// Steered response power (SRP) over far-field directions in the horizontal plane, for any array
// (DiBiase, Silverman & Brandstein 2001, "Robust localization in reverberant rooms"): the sum over
// every microphone pair of its generalized cross-correlation at the time difference a plane wave
// from direction φ would cause, τ_ij(φ) = (p_j − p_i)·u(φ) / c with u(φ) = (cos φ, sin φ, 0) in
// the head frame. With the PHAT weighting this is SRP-PHAT. The grid is searched on the correlation
// sampled every 1/interpolation sample, and the best grid direction is refined on the exact
// band-limited correlation (Gcc::exact_correlation), so the estimate is not limited by the grid.
#pragma once

#include <span>
#include <vector>

#include "array_geometry.hpp"
#include "gcc.hpp"

namespace percept::audio {

struct SrpOptions {
  GccOptions gcc;               // weighting (PHAT for SRP-PHAT), band, taper, grid interpolation
  double resolution_deg = 1.0;  // grid step
  double speed_of_sound = 343.0;
  bool front_only = false;  // search 0–180° (linear arrays along x), else 0–360°
};

struct SrpEstimate {
  double azimuth_deg = 0.0;  // head frame: 0° right, 90° ahead, 180° left; [0, 360) or [0, 180]
  double power = 0.0;        // mean normalized correlation over the pairs at the estimate, ≤ 1
};

class SteeredResponse {
 public:
  SteeredResponse(const ArrayGeometry& geometry, int window_samples, int sample_rate, SrpOptions options);

  // One window of every microphone (channel c = microphone c).
  SrpEstimate locate(const std::vector<std::span<const float>>& channels, double time_s);
  // The response over the grid of the last locate(), one value per grid direction.
  const std::vector<double>& response() const { return response_; }
  const std::vector<double>& grid_deg() const { return grid_deg_; }

 private:
  double lag_samples(std::size_t pair, double azimuth_deg) const;
  double exact_power(double azimuth_deg) const;

  SrpOptions options_;
  int rate_;
  Gcc gcc_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::array<double, 2>> baselines_;  // (p_j − p_i) in the horizontal plane, metres
  std::vector<std::vector<std::complex<float>>> cross_;
  std::vector<double> grid_deg_, response_;
};

}  // namespace percept::audio
