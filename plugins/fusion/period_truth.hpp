// The truth of a value that summarizes a period (conventions.md "Metrics"): of the truth.csv rows in
// [T − period, T), the median azimuth, and whether the speaker spoke (audio) and was in view
// (vision) in at least half of them. Shared by the likelihood trainer and `percept eval`.
#pragma once

#include <optional>
#include <vector>

#include "percept/messages/truth.hpp"

namespace percept::fusion {

struct PeriodTruth {
  int rows = 0;
  std::optional<double> azimuth_head_deg;  // median of the known values (the mean of the middle two)
  std::optional<double> azimuth_body_deg;  // likewise
  bool speaking = false;                   // speaking = 1 in at least half of the rows
  bool in_view = false;                    // in_view = 1 in at least half of the rows
  double pan_change_deg = 0;               // largest minus smallest known head pan
  bool present() const { return speaking || in_view; }
};

// Rows with unknown cells count as not speaking / not in view; an azimuth known in fewer than half
// of the rows is unknown.
PeriodTruth period_truth(const std::vector<TruthRow>& rows);

}  // namespace percept::fusion
