// The tracking half of `percept compare`: runs of a pipeline that scores itself with `clear_mot`
// (clear_mot.json in each run folder, as pipelines/ksera_localization.yaml writes) are pooled per
// condition as the seed's Table 1 does: frames, misses, false positives, identity switches and
// MOTA = 1 - (misses + false positives + switches) / ground-truth boxes, from the pooled counts.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace percept::cli {

struct ClearMotTotals {
  std::int64_t frames = 0, objects = 0, matches = 0, misses = 0, false_positives = 0, switches = 0;
  double distance_sum = 0;  // over matches, in the rule's unit
  std::string rule, gate;   // as clear_mot.json states them, e.g. "floor_distance", "gate_m 0.3"

  void add(const ClearMotTotals& other);
  double mota() const;  // NaN without ground-truth boxes
  double motp() const;  // NaN without matches
  std::int64_t errors() const { return misses + false_positives + switches; }
};

// Reads the counts of one run's clear_mot.json; throws std::runtime_error naming the file and the
// missing or malformed key.
ClearMotTotals read_clear_mot_json(const std::filesystem::path& file);

// The Markdown of a tracking comparison: MOTA per variant and condition with the difference to the
// first variant (paired bootstrap 95% over the recordings of the condition), then the seed's
// Table 1 for every variant. per_recording[v][r] is variant v on recording r; members[c] the
// recordings of column c. Appends the same numbers to `csv` (compare.csv's columns).
std::string tracks_markdown(const std::vector<std::string>& variants, const std::vector<std::string>& columns,
                            const std::vector<std::vector<std::size_t>>& members,
                            const std::vector<std::vector<ClearMotTotals>>& per_recording, int resamples, std::uint64_t seed,
                            std::string& csv);

}  // namespace percept::cli
