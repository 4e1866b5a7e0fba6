#include "soft_posterior.hpp"

namespace percept::fusion {

Matrix state_posteriors(const Matrix& table, const std::vector<std::uint8_t>& observed, double smoothing) {
  const std::size_t states = table.size(), n = observed.size();
  Matrix smoothed(states, std::vector<double>(n, 0.0));
  for (std::size_t k = 0; k < states; ++k) {
    double total = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (observed[i]) total += table[k][i] + smoothing;
    if (total > 0)
      for (std::size_t i = 0; i < n; ++i)
        if (observed[i]) smoothed[k][i] = (table[k][i] + smoothing) / total;
  }
  Matrix post(n, std::vector<double>(states, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    if (!observed[i]) continue;
    double column = 0;
    for (std::size_t k = 0; k < states; ++k) column += smoothed[k][i];
    for (std::size_t k = 0; k < states; ++k) post[i][k] = column > 0 ? smoothed[k][i] / column : 1.0 / static_cast<double>(states);
  }
  return post;
}

std::vector<double> soft_posterior(const Matrix& table, const Evidence& e, double smoothing) {
  const Matrix post = state_posteriors(table, e.observed, smoothing);
  std::vector<double> q(table.size(), 0.0);
  for (std::size_t i = 0; i < e.p.size(); ++i)
    if (e.observed[i] && e.p[i] > 0)
      for (std::size_t k = 0; k < q.size(); ++k) q[k] += post[i][k] * e.p[i];
  return q;
}

}  // namespace percept::fusion
