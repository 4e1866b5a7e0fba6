// When may a ground-truth object and a hypothesis be the same thing, and how far apart are they?
// conventions.md "Metrics": IoU >= 0.5 for box trackers (and the TUD peer values); a 0.3 m gate on
// the floor for the KSERA ceiling tracker, which estimates a position rather than a box.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "percept/messages/detections.hpp"
#include "percept/messages/tracks.hpp"

namespace percept::tracking {

// An object or hypothesis in one frame: its box, and its floor point when it has one.
struct Labeled {
  Labeled() = default;
  Labeled(int id_, Box box_, std::optional<FloorPosition> floor_ = std::nullopt) : id(id_), box(box_), floor(floor_) {}

  int id = 0;
  Box box;
  std::optional<FloorPosition> floor;
};

struct MatchRule {
  std::string name;  // "iou" or "floor_distance"
  std::string unit;  // of distance(): "1-IoU" or "m"
  double max_distance = 0;
  std::function<double(const Labeled& truth, const Labeled& hypothesis)> distance;

  // The distance, or +inf when the pair may not match (beyond max_distance, or undefined).
  double gated(const Labeled& truth, const Labeled& hypothesis) const;
};

// Intersection over union of two boxes (no +1 pixel convention, as in py-motmetrics); 0 when both
// are empty.
double iou(const Box& a, const Box& b);

// Distance 1 - IoU; a pair matches when IoU >= iou_threshold.
MatchRule iou_rule(double iou_threshold = 0.5);

// Euclidean distance between the floor points (metres, room frame) of the truth (gt.txt's x, y) and
// of the hypothesis (a tracker that knows its camera's calibration estimates it); a pair matches
// within gate_m. Either side without a floor point throws std::invalid_argument naming it: a box
// alone says nothing about where a person seen from above stands.
MatchRule floor_distance_rule(double gate_m = 0.3);

}  // namespace percept::tracking
