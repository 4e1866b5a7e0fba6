#include "sigma_pi.hpp"

#include <cmath>

namespace percept::tracking {

double activation(double x, double gain, double threshold) { return 1.0 / (1.0 + std::exp(-gain * (x - threshold))); }

const std::array<std::vector<int>, kSigmaPiTerms>& sigma_pi_terms() {
  static const std::array<std::vector<int>, kSigmaPiTerms> terms = [] {
    std::array<std::vector<int>, kSigmaPiTerms> t;
    int n = 0;
    for (int j = 0; j < kSigmaPiCues; ++j) t[n++] = {j};
    for (int j = 0; j < kSigmaPiCues; ++j)
      for (int k = j + 1; k < kSigmaPiCues; ++k) t[n++] = {j, k};
    for (int j = 0; j < kSigmaPiCues; ++j)
      for (int k = j + 1; k < kSigmaPiCues; ++k)
        for (int l = k + 1; l < kSigmaPiCues; ++l) t[n++] = {j, k, l};
    return t;
  }();
  return terms;
}

std::string term_name(int term, const std::array<std::string, kSigmaPiCues>& cue_names) {
  std::string name;
  for (int c : sigma_pi_terms()[static_cast<std::size_t>(term)]) name += (name.empty() ? "" : "*") + cue_names[static_cast<std::size_t>(c)];
  return name;
}

TermValues term_activations(const CueActivations& a) {
  TermValues t{};
  for (int i = 0; i < kSigmaPiTerms; ++i) {
    double v = 1.0;
    for (int c : sigma_pi_terms()[static_cast<std::size_t>(i)]) v *= a[static_cast<std::size_t>(c)];
    t[static_cast<std::size_t>(i)] = v;
  }
  return t;
}

double sigma_pi_weight(const TermValues& alpha, const CueActivations& a) {
  const TermValues t = term_activations(a);
  double pi = 0;
  for (int i = 0; i < kSigmaPiTerms; ++i) pi += alpha[static_cast<std::size_t>(i)] * t[static_cast<std::size_t>(i)];
  return pi;
}

double weighted_sum_weight(const TermValues& alpha, const CueActivations& a) {
  double sum = 0;
  for (int j = 0; j < kSigmaPiCues; ++j) sum += alpha[static_cast<std::size_t>(j)] * a[static_cast<std::size_t>(j)];
  return sum;
}

double product_weight(const CueActivations& a) {
  double p = 1.0;
  for (double v : a) p *= v;
  return p;
}

TermValues hebbian_update(const TermValues& alpha, const CueActivations& at_estimate, double epsilon, double beta,
                          const std::array<bool, kSigmaPiTerms>& adaptive) {
  const TermValues t = term_activations(at_estimate);
  double total = 0;
  for (double v : t) total += v;
  TermValues out = alpha;
  for (std::size_t c = 0; c < out.size(); ++c) {
    if (!adaptive[c]) continue;
    const double f = (total - t[c]) * t[c];  // eq. 7: sum over i != c of T_i T_c
    out[c] = (1 - epsilon) * alpha[c] + epsilon * (f + beta);
  }
  return out;
}

}  // namespace percept::tracking
