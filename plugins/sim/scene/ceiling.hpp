// What a scene's ceiling camera sees (KSERA, seed 001; docs/scenes.md "Ceiling scenes"), as read
// from the scene file's `ceiling_camera`, `floor`, `furniture`, `robot` and `light_switches`
// sections. People are the scene's `people` (their waypoints may carry a `posture` and `facing`);
// the renderer is ceiling_camera.hpp, the robot's motion robot_motion.hpp.
//
// Floor coordinates are the room frame's x and y (metres, a corner at the origin): the ceiling
// camera's image u grows with x and v falls with y (conventions.md: not mirrored), so headings are
// counter-clockwise as displayed, 0 along +x.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "percept/runtime/diagnostics.hpp"
#include "scene/visual.hpp"

namespace percept::scene {

// A camera at `height` m above the floor point `position`, looking straight down.
struct CeilingCameraSpec {
  int width = 640, height_px = 480;
  double fps = 15;
  double height = 2.9;                              // lens above the floor (m)
  std::optional<std::array<double, 2>> position;    // floor point below the lens; absent: the room's centre
  double horizontal_fov_deg = 100;                  // used when `intrinsics` is absent
  std::optional<std::array<double, 4>> intrinsics;  // fx, fy, cx, cy
  std::optional<std::array<double, 4>> fisheye;     // OpenCV's fisheye k1..k4; absent: a pinhole
  SourceLocation where;
};

struct FloorSpec {
  std::string texture = "board";  // a shipped texture or background photo (image_library.hpp)
  double tile = 1.0;              // metres one copy of the photo covers along its width
  SourceLocation where;
};

enum class FurnitureShape { kBox, kRound };

// Where a piece of furniture stands from time `t` on (furniture moved mid-scene).
struct FurniturePlacement {
  double t = 0;
  double x = 0, y = 0;  // floor point of its centre (m)
  double yaw_deg = 0;   // of its length axis from +x, counter-clockwise
  SourceLocation where;
};

struct FurnitureSpec {
  std::string name;
  FurnitureShape shape = FurnitureShape::kBox;
  double length = 1.0, width = 0.6, height = 0.75;  // m: along its axis, across it, top above the floor
  std::array<int, 3> colour{150, 110, 70};          // RGB of its top
  std::vector<FurniturePlacement> placements;       // time-ordered, the first at t = 0
  SourceLocation where;
};

// A velocity command of the robot's schedule, in force from `t` until the next one.
struct RobotCommand {
  double t = 0;
  double speed = 0;      // forward, m/s on the floor
  double turn_rate = 0;  // rad/s, positive turns left (counter-clockwise as displayed)
  SourceLocation where;
};

struct RobotSpec {
  // The start: a floor point (m), or a pixel of the ceiling image (resolved on the robot's top).
  std::optional<std::array<double, 2>> start_floor;
  std::optional<std::array<double, 2>> start_pixel;
  double heading_deg = 0;  // 0 along +x (+u), counter-clockwise
  double radius = 0.2;     // m
  double height = 0.58;    // m: its top, where the heading marker is (a Nao is 0.58 m tall)
  std::vector<RobotCommand> commands;
  SourceLocation where;
};

// From `t` on, the ceiling camera sees the room under `lighting` (a light switched, blinds drawn).
struct LightSwitch {
  double t = 0;
  LightingSpec lighting;
  SourceLocation where;
};

struct CeilingScene {
  CeilingCameraSpec camera;
  FloorSpec floor;
  std::vector<FurnitureSpec> furniture;
  std::optional<RobotSpec> robot;
  std::vector<LightSwitch> light_switches;  // after the scene's `lighting`, time-ordered
};

enum class Posture { kStanding, kSitting };

// A person's posture and facing at a waypoint (ceiling scenes): the posture changes gradually
// between two waypoints that differ (sitting down over their interval).
struct WaypointPose {
  Posture posture = Posture::kStanding;
  std::optional<double> facing_deg;  // room frame, 0 along +x; absent: the direction of walking
};

const char* to_string(FurnitureShape s);
const char* to_string(Posture p);

}  // namespace percept::scene
