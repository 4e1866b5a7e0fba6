// The posterior of one modality from soft evidence through a trained likelihood table
// (algorithms.md §A5, eqs. 11–12 with the flat prior):
//
//   P(S_k | E_i) = L'(i|k) / Σ_j L'(i|j)          (the seed's entries are ½ of this; applied by the rule)
//   q(S_k)       = Σ_i P(S_k | E_i) · p(E_i)        (sums to 1 over k)
//
// Only the bins this modality observed take part (unobserved bins carry no information): each row
// is restricted to the observed columns and renormalized over them, with additive smoothing α,
//
//   L'(i|k) = (L(i|k) + α) / Σ_{i' observed} (L(i'|k) + α),
//
// so a row never trained (all zeros) becomes flat over the observed bins and a column never seen in
// training spreads its evidence evenly over the states. With α = 0 a zero row stays zero, and a
// column whose sum is zero gives the flat 1/N_s: nothing is ever divided by zero.
#pragma once

#include <vector>

#include "evidence.hpp"
#include "likelihood_tables.hpp"

namespace percept::fusion {

// P(S | E_i) as a matrix [i][k] over the observed columns i (rows of unobserved i are zero).
Matrix state_posteriors(const Matrix& table, const std::vector<std::uint8_t>& observed, double smoothing);

// q(S) for the evidence `e` through `table`.
std::vector<double> soft_posterior(const Matrix& table, const Evidence& e, double smoothing);

}  // namespace percept::fusion
