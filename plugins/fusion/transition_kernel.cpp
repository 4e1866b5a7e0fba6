#include "transition_kernel.hpp"

#include <cmath>

namespace percept::fusion {

Matrix transition_kernel(int bins, double bin_width_deg, double dt_s, double speed_deg_s, double jump) {
  const auto n = static_cast<std::size_t>(bins);
  const double sigma = speed_deg_s * dt_s / bin_width_deg;
  Matrix k(n, std::vector<double>(n, 0.0));
  for (std::size_t j = 0; j < n; ++j) {
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(i) - static_cast<double>(j);
      k[j][i] = sigma < 1e-6 ? (i == j ? 1.0 : 0.0) : std::exp(-d * d / (2 * sigma * sigma));
      total += k[j][i];
    }
    for (std::size_t i = 0; i < n; ++i) k[j][i] = (1 - jump) * k[j][i] / total + jump / static_cast<double>(n);
  }
  return k;
}

std::vector<double> predict(const Matrix& kernel, const std::vector<double>& belief) {
  std::vector<double> prior(belief.size(), 0.0);
  for (std::size_t j = 0; j < belief.size(); ++j)
    for (std::size_t i = 0; i < prior.size(); ++i) prior[i] += belief[j] * kernel[j][i];
  return prior;
}

}  // namespace percept::fusion
