#include "azimuth_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "percept/angles.hpp"
#include "percept/messages/direction_estimate.hpp"

namespace percept::vision {

AzimuthHistogramBuilder::AzimuthHistogramBuilder(CameraModel camera, AngleHistogram empty, bool body_frame)
    : camera_(std::move(camera)), empty_(std::move(empty)), body_frame_(body_frame), fov_deg_(camera_.azimuth_range_deg()) {}

void AzimuthHistogramBuilder::add_view(double pan_deg) {
  if (view_pans_.empty() || view_pans_.back() != pan_deg) view_pans_.push_back(pan_deg);
}

void AzimuthHistogramBuilder::add(PixelPoint p, double pan_deg, double weight) {
  votes_.push_back({camera_.direction_of(p).azimuth_deg, pan_deg, weight});
}

double AzimuthHistogramBuilder::to_output(double head_azimuth_deg, double pan_deg, double end_pan_deg) const {
  const double deg = body_frame_ ? head_azimuth_deg + pan_deg : head_azimuth_deg + pan_deg - end_pan_deg;
  return body_frame_ ? wrap_deg(deg) : deg;
}

AngleHistogram AzimuthHistogramBuilder::take(double end_pan_deg) {
  AngleHistogram h = empty_;
  std::fill(h.observed.begin(), h.observed.end(), 0);
  // A bin is observed when the view overlaps it at all, so that every vote lands in an observed bin;
  // a view that ends on a bin edge (a 60° camera on 10° bins) does not observe the bin beyond it.
  constexpr double kEdge = 1e-6;  // degrees: rounding at a shared edge is not overlap
  for (double pan : view_pans_) {
    const double lo = to_output(fov_deg_[0], pan, end_pan_deg), width = fov_deg_[1] - fov_deg_[0];
    for (int b = 0; b < h.bins(); ++b) {
      const double bin_lo = h.edges_deg[static_cast<std::size_t>(b)];
      const double bin_width = h.edges_deg[static_cast<std::size_t>(b) + 1] - bin_lo;
      if (degrees_ahead(lo, bin_lo) < width - kEdge || degrees_ahead(bin_lo, lo) < bin_width - kEdge)
        h.observed[static_cast<std::size_t>(b)] = 1;
    }
  }
  double total = 0;
  for (const Vote& v : votes_) {
    const int bin = h.bin_of(to_output(v.azimuth_head_deg, v.pan_deg, end_pan_deg));
    if (bin < 0) continue;
    h.probability[static_cast<std::size_t>(bin)] += v.weight;
    total += v.weight;
  }
  if (total > 0) {
    for (double& p : h.probability) p /= total;
    h.has_evidence = true;
  } else {
    std::fill(h.probability.begin(), h.probability.end(), 0.0);
    h.has_evidence = false;  // explicit "no evidence"; the observed mask still says where the camera looked
  }
  view_pans_.clear();
  votes_.clear();
  return h;
}

}  // namespace percept::vision
