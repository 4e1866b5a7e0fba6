// Where a person is and how they hold themselves at a time, for the ceiling camera: the floor point
// (waypoints interpolated linearly, as the sound follows them), the walking speed and direction, the
// gait's phase (one cycle per stride of two steps, from the distance walked) and how far they have
// sat down (0 standing, 1 sitting; a change of posture between two waypoints happens over their
// interval). A person standing still faces their waypoint's `facing`, else the way they last walked
// (or will first walk), else +y.
#pragma once

#include <vector>

#include "scene/scene.hpp"

namespace percept::scene {

inline constexpr double kStrideLength = 1.3;   // m per gait cycle (two steps) at an ordinary pace
inline constexpr double kWalkingSpeed = 0.05;  // m/s: slower than this is standing

struct PersonPose {
  double x = 0, y = 0;    // floor, m
  double heading = 0;     // rad, 0 along +x, counter-clockwise
  double speed = 0;       // m/s
  double gait_phase = 0;  // rad
  double sitting = 0;     // 0-1
};

class PersonMotion {
 public:
  explicit PersonMotion(const Person& person);
  PersonPose at(double t) const;

 private:
  std::vector<Waypoint> points_;
  std::vector<double> walked_;  // distance walked up to each waypoint (m)
};

}  // namespace percept::scene
