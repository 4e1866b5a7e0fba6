// From a posterior over the bins to the FusedEstimate every rule emits: the bin of the maximum (the
// lowest one on a tie), its centre moved by the vertex of the parabola through the maximum and its
// two neighbours (at most half a bin, none at the first and last bin), and as confidence the
// posterior mass of that bin.
#pragma once

#include <string>
#include <vector>

#include "percept/messages/fused_estimate.hpp"

namespace percept::fusion {

// v / Σv; false (v untouched) when the sum is not positive and finite.
bool normalize(std::vector<double>& v);

// The sub-bin offset in bins, in [−0.5, 0.5], of the peak of `p` at `bin`.
double sub_bin_offset(const std::vector<double>& p, int bin);

// The estimate for `posterior` (normalized here) over the bins of `edges`. An empty or all-zero
// posterior, or evidence "none", gives the no-estimate message.
FusedEstimate make_estimate(std::vector<double> posterior, const std::vector<double>& edges, const std::string& evidence);

}  // namespace percept::fusion
