// The motion model of `bayes_filter`: how far the speaker's bin may move between two estimates.
// Over dt seconds the bin moves by a Gaussian step of standard deviation speed·dt / bin width (in
// bins; the speaker walks at most a few bins per second), truncated at the ends of the range and
// renormalized per row, and with probability `jump` it reappears anywhere (a new speaker):
//
//   K[j][k] = (1 − jump)·g(k − j) / Σ_k' g(k' − j) + jump / N,    g(d) = exp(−d² / 2σ²)
//
// σ below 1e-6 bins is the identity (the speaker stands still).
#pragma once

#include <vector>

#include "likelihood_tables.hpp"

namespace percept::fusion {

Matrix transition_kernel(int bins, double bin_width_deg, double dt_s, double speed_deg_s, double jump);

// The belief one step later: prior[k] = Σ_j belief[j]·K[j][k].
std::vector<double> predict(const Matrix& kernel, const std::vector<double>& belief);

}  // namespace percept::fusion
