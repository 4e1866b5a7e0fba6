// When may a ground-truth object and a hypothesis be the same thing, and how far apart are they?
// conventions.md "Metrics": IoU >= 0.5 for box trackers (and the TUD peer values); a 0.3 m gate on
// the floor for the KSERA ceiling tracker, which estimates a position rather than a box.
#pragma once

#include <functional>
#include <string>

#include "percept/messages/detections.hpp"

namespace percept::tracking {

struct MatchRule {
  std::string name;  // "iou" or "floor_distance"
  std::string unit;  // of distance(): "1-IoU" or "m"
  double max_distance = 0;
  std::function<double(const Box& truth, const Box& hypothesis)> distance;

  // The distance, or +inf when the pair may not match (beyond max_distance, or undefined).
  double gated(const Box& truth, const Box& hypothesis) const;
};

// Intersection over union of two boxes (no +1 pixel convention, as in py-motmetrics); 0 when both
// are empty.
double iou(const Box& a, const Box& b);

// Distance 1 - IoU; a pair matches when IoU >= iou_threshold.
MatchRule iou_rule(double iou_threshold = 0.5);

// A camera looking straight down from camera_height_m (pinhole, no distortion): the image point
// (u, v) lies on the floor at x = (u - cx)·h/fx, y = (v - cy)·h/fy metres from the point below the
// camera.
struct FloorCalibration {
  double fx = 0, fy = 0, cx = 0, cy = 0, camera_height_m = 0;

  struct Point {
    double x = 0, y = 0;
  };
  Point to_floor(double u, double v) const { return {(u - cx) * camera_height_m / fx, (v - cy) * camera_height_m / fy}; }
};

// Euclidean floor distance between the boxes' centres (seen from above, a person's centre is where
// they stand); a pair matches within gate_m.
MatchRule floor_distance_rule(const FloorCalibration& calibration, double gate_m = 0.3);

}  // namespace percept::tracking
