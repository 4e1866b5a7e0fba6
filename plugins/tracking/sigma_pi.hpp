// The Sigma-Pi combination of KSERA's four cues (seed 001, algorithms.md B2, eqs. 4-7).
//
// Activation (eq. 5) with a threshold: A(x) = 1 / (1 + exp(-g (x - x0))). The seed's A(x) without x0
// gives 0.5 for a cue that sees nothing (x = 0), so an absent cue would still add half of its
// reliability to every particle and 0.125 through each cubic term; centring the sigmoid on x0 (cue
// values are in [0, cap], x0 half-way) makes "nothing seen" an activation near 0.
//
// Terms (eq. 4): the 4 cues alone, the 6 pairs j > k and the 4 triples j > k > l, 14 in this order:
// 0..3 = cue 0..3; 4..9 = (0,1) (0,2) (0,3) (1,2) (1,3) (2,3); 10..13 = (0,1,2) (0,1,3) (0,2,3)
// (1,2,3). A term's activation is the product of its cues' activations, and the particle's weight is
// pi = sum over terms of alpha_term * activation_term.
//
// Reliabilities (eqs. 6-7): alpha_c(t) = (1 - eps) alpha_c(t-1) + eps (f_c(s') + beta), with
// f_c(s') = sum over the other 13 terms i of T_i(s') T_c(s') at the estimated position s': a term that
// agrees with the others gains reliability (Hebbian). Terms marked fixed keep their alpha.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace percept::tracking {

inline constexpr int kSigmaPiCues = 4;
inline constexpr int kSigmaPiTerms = 14;

using CueActivations = std::array<double, kSigmaPiCues>;
using TermValues = std::array<double, kSigmaPiTerms>;

double activation(double x, double gain, double threshold);

// The cues of each term, in the order above.
const std::array<std::vector<int>, kSigmaPiTerms>& sigma_pi_terms();
// "color*shape" for cue names {"color", "shape", ...}.
std::string term_name(int term, const std::array<std::string, kSigmaPiCues>& cue_names);

TermValues term_activations(const CueActivations& a);

// Eq. 4.
double sigma_pi_weight(const TermValues& alpha, const CueActivations& a);
// The ablations: sum_j alpha_j A_j (the 4 linear reliabilities) and prod_j A_j.
double weighted_sum_weight(const TermValues& alpha, const CueActivations& a);
double product_weight(const CueActivations& a);

// Eqs. 6-7 at the estimate's activations; `adaptive[c]` false keeps alpha_c.
TermValues hebbian_update(const TermValues& alpha, const CueActivations& at_estimate, double epsilon, double beta,
                          const std::array<bool, kSigmaPiTerms>& adaptive);

}  // namespace percept::tracking
