#include "match_rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hungarian.hpp"

namespace percept::tracking {

double MatchRule::gated(const Labeled& truth, const Labeled& hypothesis) const {
  const double d = distance(truth, hypothesis);
  return d <= max_distance ? d : kForbidden;  // NaN compares false: never a match
}

double iou(const Box& a, const Box& b) {
  const double w = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  const double inter = w > 0 && h > 0 ? w * h : 0.0;
  const double uni = a.width * a.height + b.width * b.height - inter;
  return uni > 0 ? inter / uni : 0.0;
}

MatchRule iou_rule(double iou_threshold) {
  if (!(iou_threshold > 0 && iou_threshold <= 1))
    throw std::invalid_argument(fmt::format("iou_threshold must be in (0, 1], got {}", iou_threshold));
  // Computed as py-motmetrics does (distance 1 - IoU against 1 - threshold), so pairs exactly at
  // the threshold fall on the same side.
  return MatchRule{"iou", "1-IoU", 1.0 - iou_threshold, [](const Labeled& t, const Labeled& h) { return 1.0 - iou(t.box, h.box); }};
}

MatchRule floor_distance_rule(double gate_m) {
  if (!(gate_m > 0)) throw std::invalid_argument(fmt::format("gate_m must be above 0, got {}", gate_m));
  return MatchRule{
      "floor_distance", "m", gate_m, [](const Labeled& t, const Labeled& h) {
        if (!t.floor)
          throw std::invalid_argument(fmt::format(
              "ground-truth object {} has no floor point (columns x, y of gt.txt are -1): the floor_distance rule needs them", t.id));
        if (!h.floor)
          throw std::invalid_argument(
              fmt::format("track {} has no floor point: the floor_distance rule needs a tracker that estimates one (pf_update "
                          "with `camera` set), or rule iou",
                          h.id));
        return std::hypot(t.floor->x - h.floor->x, t.floor->y - h.floor->y);
      }};
}

}  // namespace percept::tracking
