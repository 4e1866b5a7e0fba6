#include "evidence.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <stdexcept>

namespace percept::fusion {

int Evidence::observed_count() const {
  int n = 0;
  for (auto o : observed) n += o ? 1 : 0;
  return n;
}

std::optional<Evidence> evidence_of(const AngleHistogram& h, const std::string& what) {
  const std::size_t n = h.probability.size();
  if (n == 0 || h.edges_deg.size() != n + 1 || h.observed.size() != n)
    throw std::invalid_argument(
        fmt::format("the {} histogram is inconsistent: {} bins, {} edges, {} observed flags (expected bins + 1 edges)", what, n,
                    h.edges_deg.size(), h.observed.size()));
  if (!h.has_evidence) return std::nullopt;
  Evidence e{std::vector<double>(n, 0.0), h.observed};
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = h.probability[i];
    if (!std::isfinite(v) || v < 0)
      throw std::invalid_argument(fmt::format("the {} histogram has an invalid value {} in bin {}", what, v, i));
    if (h.observed[i]) {
      e.p[i] = v;
      total += v;
    }
  }
  if (!(total > 0)) return std::nullopt;
  for (double& v : e.p) v /= total;
  return e;
}

std::vector<double> completed(const Evidence& e) {
  const double n = static_cast<double>(e.p.size());
  const double scale = e.observed_count() / n;
  std::vector<double> out(e.p.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = e.observed[i] ? e.p[i] * scale : 1.0 / n;
  return out;
}

void require_same_edges(const std::vector<double>& a, const std::string& a_name, const std::vector<double>& b, const std::string& b_name) {
  bool same = a.size() == b.size();
  for (std::size_t i = 0; same && i < a.size(); ++i) same = std::abs(a[i] - b[i]) <= 1e-9 * std::max(1.0, std::abs(a[i]));
  if (!same)
    throw std::invalid_argument(fmt::format("the {} has bin edges [{}] but the {} has [{}]: fusion needs the same bins on both", a_name,
                                            fmt::join(a, ", "), b_name, fmt::join(b, ", ")));
}

}  // namespace percept::fusion
