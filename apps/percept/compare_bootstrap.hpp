// The paired bootstrap of `percept compare` (conventions.md "Metrics": comparisons report a paired
// bootstrap 95% interval of the difference, not a bare difference). A metric is a ratio of sums over
// units (recordings, or periods): accuracy = Σ hits / Σ periods, MAE = Σ errors / Σ estimates. Each
// resample draws the units with replacement, the same draw for both variants (paired), and
// recomputes ratio_b − ratio_a; the interval holds the central `level` of those differences
// (percentiles with linear interpolation). Resamples whose ratio is undefined (a zero denominator)
// are dropped.
#pragma once

#include <cstdint>
#include <vector>

namespace percept::cli {

struct PairedUnit {
  double num_a = 0, den_a = 0;  // the baseline variant
  double num_b = 0, den_b = 0;  // the variant compared with it
};

struct DifferenceInterval {
  double difference = 0;  // on all units: ratio_b − ratio_a (NaN when undefined)
  double lo = 0, hi = 0;  // NaN when no resample was defined
  int resamples = 0;      // defined resamples
};

DifferenceInterval paired_bootstrap(const std::vector<PairedUnit>& units, int resamples, std::uint64_t seed, double level = 0.95);

}  // namespace percept::cli
