#include "clear_mot.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace percept::tracking {

namespace {

double ratio(double num, std::int64_t den) { return den == 0 ? std::numeric_limits<double>::quiet_NaN() : num / static_cast<double>(den); }

void check_unique(const std::vector<int>& ids, int frame, const char* what) {
  std::set<int> seen;
  for (int id : ids)
    if (!seen.insert(id).second) throw std::invalid_argument(fmt::format("frame {}: {} id {} appears more than once", frame, what, id));
}

}  // namespace

ClearMotCounts& ClearMotCounts::operator+=(const ClearMotCounts& o) {
  frames += o.frames;
  objects += o.objects;
  predictions += o.predictions;
  detections += o.detections;
  switches += o.switches;
  false_positives += o.false_positives;
  misses += o.misses;
  unique_objects += o.unique_objects;
  mostly_tracked += o.mostly_tracked;
  partially_tracked += o.partially_tracked;
  mostly_lost += o.mostly_lost;
  fragmentations += o.fragmentations;
  id_true_positives += o.id_true_positives;
  distance_sum += o.distance_sum;
  return *this;
}

double ClearMotCounts::mota() const { return 1.0 - ratio(static_cast<double>(misses + false_positives + switches), objects); }
double ClearMotCounts::motp() const { return ratio(distance_sum, detections); }
double ClearMotCounts::recall() const { return ratio(static_cast<double>(detections), objects); }
double ClearMotCounts::precision() const { return ratio(static_cast<double>(detections), detections + false_positives); }
double ClearMotCounts::idf1() const { return ratio(2.0 * static_cast<double>(id_true_positives), objects + predictions); }
double ClearMotCounts::idp() const { return ratio(static_cast<double>(id_true_positives), predictions); }
double ClearMotCounts::idr() const { return ratio(static_cast<double>(id_true_positives), objects); }

std::vector<Labeled> labeled(const std::vector<MotRow>& rows) {
  std::vector<Labeled> out;
  for (const MotRow& r : rows) out.emplace_back(r.id, r.box, floor_position(r));
  return out;
}

std::vector<Labeled> labeled(const Tracks& tracks) {
  std::vector<Labeled> out;
  for (const Track& t : tracks.items) out.emplace_back(t.id, t.box, t.floor);
  return out;
}

ClearMotAccumulator::ClearMotAccumulator(MatchRule rule, int target_id) : rule_(std::move(rule)), target_id_(target_id) {}

void ClearMotAccumulator::update(int frame, const std::vector<Labeled>& truth, const std::vector<Labeled>& hypotheses) {
  std::vector<const Labeled*> scored;
  for (const Labeled& t : truth)
    if (target_id_ == 0 || t.id == target_id_) scored.push_back(&t);
  std::vector<int> truth_ids, hypothesis_ids;
  for (const Labeled* t : scored) truth_ids.push_back(t->id);
  for (const Labeled& h : hypotheses) hypothesis_ids.push_back(h.id);
  CostMatrix d(static_cast<int>(scored.size()), static_cast<int>(hypotheses.size()));
  for (int i = 0; i < d.rows(); ++i)
    for (int j = 0; j < d.cols(); ++j) d(i, j) = rule_.gated(*scored[i], hypotheses[j]);
  update(frame, truth_ids, hypothesis_ids, d);
}

void ClearMotAccumulator::update(int frame, const std::vector<int>& truth_ids, const std::vector<int>& hypothesis_ids,
                                 const CostMatrix& distances) {
  const int n = static_cast<int>(truth_ids.size()), m = static_cast<int>(hypothesis_ids.size());
  if (distances.rows() != n || distances.cols() != m)
    throw std::invalid_argument(
        fmt::format("frame {}: a {}x{} distance matrix for {} objects and {} hypotheses", frame, distances.rows(), distances.cols(), n, m));
  if (last_frame_ && frame <= *last_frame_)
    throw std::invalid_argument(fmt::format("frame {} comes after frame {}: frames must increase", frame, *last_frame_));
  check_unique(truth_ids, frame, "ground-truth");
  check_unique(hypothesis_ids, frame, "hypothesis");
  last_frame_ = frame;
  if (n == 0 && m == 0) return;

  ++totals_.frames;
  totals_.objects += n;
  totals_.predictions += m;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j)
      if (CostMatrix::allowed(distances(i, j))) ++could_match_[{truth_ids[i], hypothesis_ids[j]}];
  for (int h : hypothesis_ids) ++hypothesis_frames_[h];

  std::vector<int> hypothesis_of(n, -1);
  std::vector<char> taken(m, 0);
  auto pair = [&](int i, int j, bool is_switch) {
    hypothesis_of[i] = j;
    taken[j] = 1;
    ++totals_.detections;
    if (is_switch) ++totals_.switches;
    totals_.distance_sum += distances(i, j);
  };

  // 1. Pairs of the previous scored frame stay together while they may still match.
  for (int i = 0; i < n; ++i) {
    const ObjectState& o = objects_[truth_ids[i]];
    if (!o.last_hypothesis || !last_scored_frame_ || o.last_matched_frame != *last_scored_frame_) continue;
    for (int j = 0; j < m; ++j) {
      if (taken[j] || hypothesis_ids[j] != *o.last_hypothesis) continue;
      if (CostMatrix::allowed(distances(i, j))) pair(i, j, false);
      break;
    }
  }

  // 2. The rest by minimum cost.
  std::vector<int> rows, cols;
  for (int i = 0; i < n; ++i)
    if (hypothesis_of[i] < 0) rows.push_back(i);
  for (int j = 0; j < m; ++j)
    if (!taken[j]) cols.push_back(j);
  CostMatrix rest(static_cast<int>(rows.size()), static_cast<int>(cols.size()));
  for (int r = 0; r < rest.rows(); ++r)
    for (int c = 0; c < rest.cols(); ++c) rest(r, c) = distances(rows[r], cols[c]);
  const std::vector<int> assigned = min_cost_assignment(rest);
  for (int r = 0; r < rest.rows(); ++r) {
    if (assigned[r] < 0) continue;
    const int i = rows[r], j = cols[assigned[r]];
    const ObjectState& o = objects_[truth_ids[i]];
    pair(i, j, o.last_hypothesis && *o.last_hypothesis != hypothesis_ids[j]);
  }

  // 3. What is left: misses and false positives; and each object's history.
  for (int i = 0; i < n; ++i) {
    ObjectState& o = objects_[truth_ids[i]];
    ++o.present;
    if (hypothesis_of[i] < 0) {
      ++totals_.misses;
      if (o.tracked > 0) o.lost_since_tracked = true;
      continue;
    }
    if (o.lost_since_tracked) ++o.fragmentations;
    o.lost_since_tracked = false;
    ++o.tracked;
    o.last_hypothesis = hypothesis_ids[hypothesis_of[i]];
    o.last_matched_frame = frame;
  }
  for (int j = 0; j < m; ++j)
    if (!taken[j]) ++totals_.false_positives;
  last_scored_frame_ = frame;
}

ClearMotCounts ClearMotAccumulator::counts() const {
  ClearMotCounts c = totals_;
  for (const auto& [id, o] : objects_) {
    ++c.unique_objects;
    const double tracked = static_cast<double>(o.tracked) / static_cast<double>(o.present);
    if (tracked >= 0.8)
      ++c.mostly_tracked;
    else if (tracked >= 0.2)
      ++c.partially_tracked;
    else
      ++c.mostly_lost;
    c.fragmentations += o.fragmentations;
  }

  // IDTP: the one-to-one object-to-hypothesis assignment with the most frames in which the pair could
  // match (py-motmetrics' id_global_assignment, whose cost differs from -frames by a constant).
  std::vector<int> object_ids, hypothesis_ids;
  for (const auto& [id, o] : objects_) object_ids.push_back(id);
  for (const auto& [id, frames] : hypothesis_frames_) hypothesis_ids.push_back(id);
  // Pairs that never could match cost 0 rather than being forbidden: forbidding them would make the
  // solver pair more objects at the expense of fewer shared frames.
  CostMatrix cost(static_cast<int>(object_ids.size()), static_cast<int>(hypothesis_ids.size()), 0.0);
  for (int i = 0; i < cost.rows(); ++i)
    for (int j = 0; j < cost.cols(); ++j)
      if (auto it = could_match_.find({object_ids[i], hypothesis_ids[j]}); it != could_match_.end())
        cost(i, j) = -static_cast<double>(it->second);
  const std::vector<int> assigned = min_cost_assignment(cost);
  for (int i = 0; i < cost.rows(); ++i)
    if (assigned[i] >= 0) c.id_true_positives -= static_cast<std::int64_t>(cost(i, assigned[i]));
  return c;
}

ClearMotCounts score_sequence(const MotFrames& truth, const MotFrames& hypotheses, const MatchRule& rule, int target_id) {
  std::set<int> frames;
  for (const auto& [f, rows] : truth) frames.insert(f);
  for (const auto& [f, rows] : hypotheses) frames.insert(f);
  auto rows_of = [](const MotFrames& all, int f) {
    const auto it = all.find(f);
    return it != all.end() ? labeled(it->second) : std::vector<Labeled>{};
  };
  ClearMotAccumulator acc(rule, target_id);
  for (int f : frames) acc.update(f, rows_of(truth, f), rows_of(hypotheses, f));
  return acc.counts();
}

}  // namespace percept::tracking
