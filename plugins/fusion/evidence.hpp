// One modality's evidence for a fusion rule, read off an AngleHistogram (conventions.md "Angle
// histograms"): a probability vector over the bins this modality observed, renormalized over them,
// or nothing when the histogram says "no evidence". Unobserved bins carry no information.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "percept/messages/angle_histogram.hpp"

namespace percept::fusion {

struct Evidence {
  std::vector<double> p;               // sums to 1 over the observed bins, 0 elsewhere
  std::vector<std::uint8_t> observed;  // 1 where the modality could have seen the bin
  int observed_count() const;
};

// The histogram's evidence, or nullopt when it has none (no evidence, or no mass on observed bins).
// Throws std::invalid_argument for an inconsistent histogram (sizes, negative or non-finite values).
std::optional<Evidence> evidence_of(const AngleHistogram& h, const std::string& what);

// The same evidence spread over every bin so that unobserved bins neither gain nor lose: an
// observed bin keeps p·(observed/N), an unobserved one gets 1/N (the level of an average observed
// bin). Sums to 1. For the untrained rules, which combine raw histograms bin by bin.
std::vector<double> completed(const Evidence& e);

// Throws std::invalid_argument, naming both, when two histograms have different bin edges.
void require_same_edges(const std::vector<double>& a, const std::string& a_name, const std::vector<double>& b, const std::string& b_name);

}  // namespace percept::fusion
