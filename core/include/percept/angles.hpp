// Angles in Percept (docs/conventions.md, "The robot head"): degrees, counter-clockwise from the
// frame's +x axis (the robot's right). A body-frame azimuth is the head-frame azimuth plus the head's
// pan, wrapped to (−180°, 180°]; so is a signed difference of two azimuths.
#pragma once

#include <cmath>

namespace percept {

// `deg` wrapped to (−180°, 180°].
inline double wrap_deg(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w <= -180.0) w += 360.0;
  if (w > 180.0) w -= 360.0;
  return w;
}

// How far counter-clockwise `to_deg` lies from `from_deg`, in [0°, 360°).
inline double degrees_ahead(double from_deg, double to_deg) {
  const double w = std::fmod(to_deg - from_deg, 360.0);
  return w < 0 ? std::fmod(w + 360.0, 360.0) : w;  // a tiny negative w would round to 360 otherwise
}

}  // namespace percept
