// CLEAR MOT (Bernardin & Stiefelhagen 2008) and the ID measures (Ristani et al. 2016), computed the
// way py-motmetrics computes them, so that its published values on the TUD sequences reproduce:
//
// Per frame, a ground-truth object matched to hypothesis h in the previous frame keeps h while
// their distance is still allowed; the remaining objects and hypotheses are paired by a
// minimum-cost assignment (hungarian.hpp). A pair in which the object's last hypothesis was another
// one is an identity switch. Unpaired objects are misses, unpaired hypotheses false positives.
//
//   MOTA = 1 - (misses + false positives + switches) / ground-truth boxes, from sequence totals;
//   MOTP = mean distance over matched pairs, in the rule's unit;
//   IDF1 = 2·IDTP / (ground-truth boxes + hypotheses), IDTP from one global object-to-track
//          assignment that maximises the frames in which the two could match.
// Every ratio is NaN when its denominator is 0 (nothing to score is not a perfect score).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "hungarian.hpp"
#include "match_rules.hpp"
#include "mot_file.hpp"

namespace percept::tracking {

// Sequence totals. Pooling several sequences adds them (py-motmetrics' "overall" row).
struct ClearMotCounts {
  std::int64_t frames = 0;       // frames with an object or a hypothesis
  std::int64_t objects = 0;      // ground-truth boxes
  std::int64_t predictions = 0;  // hypothesis boxes
  std::int64_t detections = 0;   // matched pairs, switches included (py-motmetrics' num_detections)
  std::int64_t switches = 0;
  std::int64_t false_positives = 0;
  std::int64_t misses = 0;
  std::int64_t unique_objects = 0;
  std::int64_t mostly_tracked = 0;     // matched in >= 80% of the frames it is present in
  std::int64_t partially_tracked = 0;  // between
  std::int64_t mostly_lost = 0;        // matched in < 20%
  std::int64_t fragmentations = 0;     // tracked -> untracked changes that are later tracked again
  std::int64_t id_true_positives = 0;
  double distance_sum = 0;  // over matched pairs

  ClearMotCounts& operator+=(const ClearMotCounts& other);

  double mota() const;
  double motp() const;
  double recall() const;
  double precision() const;
  double idf1() const;
  double idp() const;
  double idr() const;
  std::int64_t id_false_positives() const { return predictions - id_true_positives; }
  std::int64_t id_false_negatives() const { return objects - id_true_positives; }
};

// The rows of one frame as objects or hypotheses.
std::vector<Labeled> labeled(const std::vector<MotRow>& rows);
std::vector<Labeled> labeled(const Tracks& tracks);

class ClearMotAccumulator {
 public:
  // target_id > 0 scores that ground-truth id only: every hypothesis still counts, so a track on
  // another object is a false positive (and the target, unless also tracked, a miss).
  explicit ClearMotAccumulator(MatchRule rule, int target_id = 0);

  // One frame; frames strictly increase. A frame with neither objects nor hypotheses is skipped
  // entirely (as in py-motmetrics, which never sees it), so it does not interrupt kept matches.
  // Throws std::invalid_argument on out-of-order frames or an id repeated within the frame.
  void update(int frame, const std::vector<Labeled>& truth, const std::vector<Labeled>& hypotheses);
  // The same with distances given directly: distances(i, j) between truth_ids[i] and
  // hypothesis_ids[j], +inf or NaN where they may not match (the target filter does not apply).
  void update(int frame, const std::vector<int>& truth_ids, const std::vector<int>& hypothesis_ids, const CostMatrix& distances);

  ClearMotCounts counts() const;
  const MatchRule& rule() const { return rule_; }
  int target_id() const { return target_id_; }

 private:
  struct ObjectState {
    std::int64_t present = 0, tracked = 0, fragmentations = 0;
    std::optional<int> last_hypothesis;
    int last_matched_frame = 0;  // meaningful once last_hypothesis is set
    bool lost_since_tracked = false;
  };

  MatchRule rule_;
  int target_id_ = 0;
  std::optional<int> last_frame_;         // the last frame given, for the order check
  std::optional<int> last_scored_frame_;  // the last frame that had an object or a hypothesis
  ClearMotCounts totals_;                 // the per-frame counts; per-object ones are derived in counts()
  std::map<int, ObjectState> objects_;
  std::map<int, std::int64_t> hypothesis_frames_;
  std::map<std::pair<int, int>, std::int64_t> could_match_;  // (object, hypothesis) -> frames within the rule
};

// Scores a stored sequence: every frame in which either file has a box.
ClearMotCounts score_sequence(const MotFrames& truth, const MotFrames& hypotheses, const MatchRule& rule, int target_id = 0);

}  // namespace percept::tracking
