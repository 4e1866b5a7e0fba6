// The metrics of `percept eval` and `percept compare` (conventions.md "Metrics"), on a run folder's
// estimates.csv against a recording's truth.csv, one period (1 s) at a time:
// - the period ending at T covers [T − period, T); its estimate is the last estimates.csv row
//   stamped in (T − period, T] with a finite azimuth and evidence other than "none";
// - its truth is the median of the truth rows in the period; the speaker is present when speaking or
//   in view in at least half of them (fusion/period_truth.hpp); `ScoredSeconds` can narrow that to
//   the seconds in view (a visual branch's own measure) or speaking (an audio branch's);
// - over the periods with the speaker present and a known azimuth: MAE of the reported (sub-bin)
//   azimuth over those with an estimate; accuracy within ±10°, bin accuracy, accuracy within one bin
//   and the fraction with an estimate over all of them (a period without an estimate is a miss).
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "percept/time.hpp"

namespace percept::cli {

struct EstimateRow {
  Timestamp t = 0;
  bool has_azimuth = true;  // false: a period without an estimate (evidence `none`); only its time is read
  double azimuth_head_deg = 0;
  std::optional<int> bin;  // the `bin` column when the file has one
  double confidence = 0;
  std::string evidence;
};

// Reads estimates.csv: the columns t, azimuth_head_deg and evidence are required (confidence and bin
// are optional); rows without an estimate (empty azimuth, evidence none) are left out. Throws
// std::runtime_error as `file:line:column: problem` (missing column, bad cell, times out of order).
std::vector<EstimateRow> read_estimates_csv(const std::filesystem::path& path);

// Which seconds count as "speaker present".
enum class ScoredSeconds { kPresent, kInView, kSpeaking };
// "present", "in_view" or "speaking"; throws std::invalid_argument, saying what is expected, for
// anything else.
ScoredSeconds parse_scored_seconds(const std::string& name);
// What a report says of the scored seconds: empty for kPresent (the default).
std::string scored_seconds_note(ScoredSeconds scored);

// One period of a run against the truth.
struct ScoredPeriod {
  Timestamp end = 0;
  bool present = false;                   // a scored second: the speaker counted (--seconds) with a known azimuth
  bool nobody = false;                    // no speaker at all (an estimate here is a false one)
  std::optional<double> truth_deg;        // median head-frame azimuth
  std::optional<double> estimate_deg;     // the period's estimate, if any
  int truth_bin = -1, estimate_bin = -1;  // bins of 10° over 0–180° (the histograms' bins)
  double error_deg() const;               // |estimate − truth| (head frame, no wrap); NaN without both
};

// Scores every period [T − period, T) up to the end of the truth. `estimates_csv` names the estimates
// in errors (two in one period: the run's period is not `period`).
std::vector<ScoredPeriod> score_run(const std::vector<EstimateRow>& estimates, const std::filesystem::path& truth_csv,
                                    Timestamp period = kNanosPerSecond, ScoredSeconds scored = ScoredSeconds::kPresent,
                                    const std::filesystem::path& estimates_csv = "estimates.csv");

struct Metrics {
  int periods = 0;          // with the speaker present
  int estimated = 0;        // of those, with an estimate
  int within_10 = 0;        // of those, within ±10°
  int bin_correct = 0;      // of those, in the true bin
  int within_one_bin = 0;   // of those, in the true bin or a neighbour
  double error_sum = 0;     // Σ |error| over the estimated ones
  int false_estimates = 0;  // estimates while no speaker was present
  double mae_deg() const;
  double accuracy_10() const;
  double bin_accuracy() const;
  double one_bin_accuracy() const;
  double estimated_fraction() const;
  void add(const ScoredPeriod& p);
  void add(const Metrics& m);
};
Metrics summarize(const std::vector<ScoredPeriod>& periods);

// The bootstrap units of one recording run several times (seed offsets): its k-th period summed over
// the draws (as far as the shortest draw goes). The draws of one second are not independent seconds
// (with a deterministic pipeline they are copies), so they are resampled together.
std::vector<Metrics> periods_over_draws(const std::vector<const std::vector<ScoredPeriod>*>& draws);

// The labels a recording is grouped by: "all", then "key=value" for each entry of the `conditions`
// object of its conditions.json except `split` (none when the file is absent). Throws on a malformed
// file.
std::vector<std::string> condition_labels(const std::filesystem::path& recording);

}  // namespace percept::cli
