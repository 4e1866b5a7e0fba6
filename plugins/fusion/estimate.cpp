#include "estimate.hpp"

#include <algorithm>
#include <cmath>

namespace percept::fusion {

bool normalize(std::vector<double>& v) {
  double total = 0;
  for (double x : v) total += x;
  if (!(total > 0) || !std::isfinite(total)) return false;
  for (double& x : v) x /= total;
  return true;
}

double sub_bin_offset(const std::vector<double>& p, int bin) {
  const auto b = static_cast<std::size_t>(bin);
  if (bin <= 0 || b + 1 >= p.size()) return 0.0;
  const double left = p[b - 1], centre = p[b], right = p[b + 1];
  const double curvature = left - 2 * centre + right;
  if (!(curvature < 0)) return 0.0;
  return std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
}

FusedEstimate make_estimate(std::vector<double> posterior, const std::vector<double>& edges, const std::string& evidence) {
  FusedEstimate e;
  const std::size_t n = edges.size() > 0 ? edges.size() - 1 : 0;
  e.posterior.edges_deg = edges;
  e.posterior.observed.assign(n, 1);
  e.posterior.probability.assign(n, 0.0);
  if (evidence == "none" || posterior.size() != n || !normalize(posterior)) return e;
  e.posterior.probability = posterior;
  e.posterior.has_evidence = true;
  e.evidence = evidence;
  const auto best = std::max_element(posterior.begin(), posterior.end());  // the first maximum
  e.bin = static_cast<int>(best - posterior.begin());
  const double width = edges[static_cast<std::size_t>(e.bin) + 1] - edges[static_cast<std::size_t>(e.bin)];
  e.azimuth_head_deg = e.posterior.centre_deg(e.bin) + sub_bin_offset(posterior, e.bin) * width;
  e.confidence = *best;
  return e;
}

}  // namespace percept::fusion
