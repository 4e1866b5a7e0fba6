// The head camera's files in a recording folder (conventions.md): video.avi (MJPG at the camera's
// frame rate), faces.csv (`frame, id, x, y, w, h`: every face whose centre is in view, frames from
// 0 at t = frame/fps, ids = person index + 1, pixels, clipped to the image) and head_camera.yaml
// (CameraModel::save). The numbers conditions.json reports about the pictures come back as a report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scene/head_camera.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

struct VideoReport {
  std::int64_t frames = 0;
  double fps = 30;
  int width = 0, height = 0;
  double mean_luminance = 0;     // 8-bit luma, over every frame
  double saturated = 0;          // mean fraction of pixels with a channel at 255
  double target_in_view = 0;     // fraction of frames
  std::vector<double> occluded;  // per occluder: the mean fraction of its face's box it covers (frames in view)
  std::vector<ResolvedAppearance> appearance;
  std::vector<ClutterObject> clutter;
};

// Renders `duration` s and writes the three files into `dir`. Throws std::runtime_error naming a
// file it cannot write or a photograph it cannot load.
VideoReport write_head_video(const Scene& scene, std::uint64_t seed, double duration, const std::filesystem::path& dir);

// One faces.csv line per face (no header).
std::string faces_csv_rows(std::int64_t frame, const std::vector<RenderedFace>& faces);
inline constexpr const char* kFacesHeader = "frame,id,x,y,w,h\n";

}  // namespace percept::scene
