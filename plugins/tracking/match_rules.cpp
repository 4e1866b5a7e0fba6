#include "match_rules.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hungarian.hpp"

namespace percept::tracking {

double MatchRule::gated(const Box& truth, const Box& hypothesis) const {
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
  return MatchRule{"iou", "1-IoU", 1.0 - iou_threshold, [](const Box& t, const Box& h) { return 1.0 - iou(t, h); }};
}

MatchRule floor_distance_rule(const FloorCalibration& c, double gate_m) {
  if (!(c.fx > 0 && c.fy > 0 && c.camera_height_m > 0))
    throw std::invalid_argument(
        fmt::format("a floor-distance rule needs fx, fy and camera_height_m above 0, got fx={} fy={} camera_height_m={}", c.fx, c.fy,
                    c.camera_height_m));
  if (!(gate_m > 0)) throw std::invalid_argument(fmt::format("gate_m must be above 0, got {}", gate_m));
  return MatchRule{"floor_distance", "m", gate_m, [c](const Box& t, const Box& h) {
                     const auto a = c.to_floor(t.x + t.width / 2, t.y + t.height / 2);
                     const auto b = c.to_floor(h.x + h.width / 2, h.y + h.height / 2);
                     return std::hypot(a.x - b.x, a.y - b.y);
                   }};
}

}  // namespace percept::tracking
