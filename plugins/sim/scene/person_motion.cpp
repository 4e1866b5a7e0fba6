#include "scene/person_motion.hpp"

#include <cmath>
#include <numbers>

namespace percept::scene {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double sit_value(Posture p) { return p == Posture::kSitting ? 1.0 : 0.0; }

}  // namespace

PersonMotion::PersonMotion(const Person& person) : points_(person.trajectory) {
  double d = 0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) d += std::hypot(points_[i].position.x - points_[i - 1].position.x, points_[i].position.y - points_[i - 1].position.y);
    walked_.push_back(d);
  }
}

PersonPose PersonMotion::at(double t) const {
  PersonPose p;
  if (points_.empty()) return p;
  // The segment [i, i + 1] holding t (i = last when t is past the end; before the start, hold the first).
  std::size_t i = 0;
  while (i + 1 < points_.size() && points_[i + 1].t <= t) ++i;
  const Waypoint& a = points_[i];
  const bool inside = i + 1 < points_.size() && t > a.t;
  double f = 0;
  if (inside) f = (t - a.t) / (points_[i + 1].t - a.t);
  const Waypoint& b = inside ? points_[i + 1] : a;
  const double dx = b.position.x - a.position.x, dy = b.position.y - a.position.y;
  p.x = a.position.x + f * dx;
  p.y = a.position.y + f * dy;
  const double length = std::hypot(dx, dy);
  p.speed = inside ? length / (b.t - a.t) : 0.0;
  p.gait_phase = 2 * std::numbers::pi * (walked_[i] + f * length) / kStrideLength;
  p.sitting = sit_value(a.pose.posture) + f * (sit_value(b.pose.posture) - sit_value(a.pose.posture));
  if (p.speed >= kWalkingSpeed) {
    p.heading = std::atan2(dy, dx);
    return p;
  }
  if (a.pose.facing_deg) {
    p.heading = *a.pose.facing_deg * kDeg;
    return p;
  }
  // The way they last walked, else the way they will first walk.
  auto walking = [&](std::size_t k) {
    const Waypoint &u = points_[k], &v = points_[k + 1];
    return std::hypot(v.position.x - u.position.x, v.position.y - u.position.y) / (v.t - u.t) >= kWalkingSpeed;
  };
  auto direction = [&](std::size_t k) {
    return std::atan2(points_[k + 1].position.y - points_[k].position.y, points_[k + 1].position.x - points_[k].position.x);
  };
  p.heading = std::numbers::pi / 2;
  for (std::size_t k = i; k-- > 0;)
    if (walking(k)) {
      p.heading = direction(k);
      return p;
    }
  for (std::size_t k = i; k + 1 < points_.size(); ++k)
    if (walking(k)) {
      p.heading = direction(k);
      return p;
    }
  return p;
}

}  // namespace percept::scene
