// The ceiling camera's files in a recording folder (conventions.md "Recording folders"):
// ceiling.avi (MJPG at the camera's frame rate), ceiling_camera.yaml (CameraModel::save), gt.txt
// (MOTChallenge 2-D: `frame,id,left,top,width,height,conf,x,y,z`, frames from 1, the target person
// id 1, distracters 2, 3, …, the robot 100; the box bounds the object's visible pixels, x and y are
// its floor point in metres, z is 0, on the floor) and, with a robot, robot_pose.csv (`t,u,v,heading`:
// pixels of the centre of its top, radians, one row per frame) and robot_commands.csv
// (`t,speed,turn_rate`: m/s on the floor and rad/s, the command in force from each frame's time).
// The numbers conditions.json reports about the pictures come back as a report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/ceiling_camera.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

struct CeilingVideoReport {
  std::int64_t frames = 0;
  double fps = 15;
  int width = 0, height = 0;
  double mean_luminance = 0;                  // 8-bit luma, over every frame
  std::vector<double> luminance_by_lighting;  // the same over the frames of each lighting (CeilingCameraRenderer::lightings)
  double saturated = 0;                       // mean fraction of pixels with a channel at 255
  double target_visible = 0;                  // fraction of frames showing the target
  double robot_travelled_m = 0;               // path length on the floor
  double robot_pixels_per_metre = 0;          // at the robot's top, below the lens (fx / (height − robot height))
  std::vector<CeilingLook> looks;
};

// Renders `duration` s and writes the files into `dir`. Throws std::runtime_error naming a file it
// cannot write or a photograph it cannot load.
CeilingVideoReport write_ceiling_video(const Scene& scene, std::uint64_t seed, double duration, const std::filesystem::path& dir);

// gt.txt's lines of frame k (0-based; written as k + 1).
std::string gt_rows(std::int64_t k, const std::vector<CeilingObject>& objects);

}  // namespace percept::scene
