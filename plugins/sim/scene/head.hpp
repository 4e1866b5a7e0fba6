// The robot head's frame in the room (conventions.md "Frames and angles"): x to the robot's right,
// y straight ahead, z up, origin at the head centre. `yaw_deg` turns the head counter-clockwise seen
// from above: at yaw 0 the head looks along the room's +y axis and its x axis is the room's +x. The
// head pan (positive to the left) turns the head, its microphones and camera, on the body: the head
// frame is at yaw + pan, the body frame at yaw (body-frame azimuth = head-frame azimuth + pan).
#pragma once

#include <cmath>
#include <numbers>

#include "acoustics/room.hpp"
#include "percept/angles.hpp"

namespace percept::scene {

using acoustics::Vec3;

struct HeadPose {
  Vec3 position;       // room frame, metres
  double yaw_deg = 0;  // of the body frame relative to the room frame
  double pan_deg = 0;  // of the head on the body (positive: turned left)

  // The same head turned to another pan.
  HeadPose panned(double pan) const { return {position, yaw_deg, pan}; }

  // A point given in the head frame, in room coordinates.
  Vec3 to_room(const Vec3& p) const {
    const double a = (yaw_deg + pan_deg) * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
    return {position.x + c * p.x - s * p.y, position.y + s * p.x + c * p.y, position.z + p.z};
  }
  // A room point in the head frame.
  Vec3 to_head(const Vec3& p) const {
    const double a = (yaw_deg + pan_deg) * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
    const double dx = p.x - position.x, dy = p.y - position.y;
    return {c * dx + s * dy, -s * dx + c * dy, p.z - position.z};
  }
};

// Azimuth from +x toward +y in (−180°, 180°]: 0° right, 90° ahead, 180° left.
inline double azimuth_deg(const Vec3& head_frame_point) {
  return std::atan2(head_frame_point.y, head_frame_point.x) * 180.0 / std::numbers::pi;
}
// Elevation above the head's horizontal plane, in [−90°, 90°].
inline double elevation_deg(const Vec3& head_frame_point) {
  return std::atan2(head_frame_point.z, std::hypot(head_frame_point.x, head_frame_point.y)) * 180.0 / std::numbers::pi;
}
// A point at `azimuth_deg` in the head's horizontal plane, `distance` m from the head centre
// (horizontally), `height` m above it: the inverse of azimuth_deg for placing speakers.
inline Vec3 head_point(double azimuth_deg, double distance, double height) {
  const double a = azimuth_deg * std::numbers::pi / 180.0;
  return {distance * std::cos(a), distance * std::sin(a), height};
}

}  // namespace percept::scene
