// What a scene's head camera sees, as read from the scene file's `camera`, `lighting`, `background`,
// `clutter` and `occluders` sections and each person's `appearance` (docs/scenes.md). The renderer
// is head_camera.hpp; the real photographs it draws from are image_library.hpp.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "percept/runtime/diagnostics.hpp"
#include "scene/head.hpp"

namespace percept::scene {

// The head camera: a pinhole on the head's pan joint looking along the head's +y (conventions.md).
struct CameraSpec {
  int width = 640, height = 480;
  double fps = 30;
  double horizontal_fov_deg = 60;                   // used when `intrinsics` is absent
  std::optional<std::array<double, 4>> intrinsics;  // fx, fy, cx, cy
  Vec3 position{0, 0.03, 0.1};                      // optical centre in the head frame (m)
  SourceLocation where;
};

// The room-fixed window of a day scene: everything seen within it (the view outside) saturates, and
// its light falls on the room with a gradient across azimuth.
struct WindowSpec {
  double azimuth_deg = 100;  // body frame (the head's frame at pan 0): 90 = straight ahead
  double width_deg = 30;
  double elevation_low_deg = 0, elevation_high_deg = 40;
  double strength = 0.8;   // extra illumination at the window's centre direction (1 = as much as the room's)
  double spread_deg = 50;  // Gaussian falloff of that extra light with azimuth
};

struct LightingSpec {
  std::string preset = "day";  // day | night | custom (the base the keys below override)
  double illumination = 1.0;   // scene irradiance relative to the day's ambient light
  double gain = 1.0;           // camera gain
  double colour_temperature_k = 5500;
  std::optional<WindowSpec> window;  // day: a window; night: none
  double noise_sigma = 1.5;          // sensor noise, 8-bit levels (after gain)
  double blur_sigma = 0.6;           // optics, pixels (0: none)
  SourceLocation where;
};

struct BackgroundSpec {
  std::string image = "home";  // a shipped name (image_library.hpp) or a file
  std::filesystem::path file;  // resolved
  double azimuth_deg = 90;     // body-frame azimuth of the photo's centre column
  double span_deg = 100;       // horizontal angle the photo covers; mirrored copies fill the rest
  SourceLocation where;
};

enum class ClutterShape { kBox, kRound };

struct ClutterObject {
  ClutterShape shape = ClutterShape::kBox;
  Vec3 position;                     // room frame: the bottom centre of the object
  double width = 0.3, height = 0.3;  // m
  std::string texture = "fruits";    // a shipped texture name (image_library.hpp)
  SourceLocation where;
};

struct ClutterSpec {
  std::vector<ClutterObject> objects;  // listed, plus `count` random ones drawn from the seed
  int count = 0;
  SourceLocation where;
};

enum class OccluderSide { kLeft, kRight, kBottom, kTop };

// Something in front of a person's face (a hand-held object, a plant leaf) covering `fraction` of
// the face box from one side.
struct OccluderSpec {
  std::string person;  // the person's name
  double fraction = 0.45;
  OccluderSide side = OccluderSide::kLeft;
  std::string texture = "leaves";
  SourceLocation where;
};

// How a person looks: a real face crop, a skin tone tint, clothing.
struct Appearance {
  std::string face;                            // image_library face id; empty: drawn from the seed
  int skin_tone = -1;                          // 0-4 (light to dark); −1: drawn from the seed
  std::optional<std::array<int, 3>> clothing;  // RGB; absent: drawn from the seed
  double height_m = 0;                         // body height; 0: mouth height + 0.2 m
  SourceLocation where;
};

struct Visuals {
  std::optional<CameraSpec> camera;  // no camera: no video (audio-only scene)
  LightingSpec lighting;
  BackgroundSpec background;
  ClutterSpec clutter;
  std::vector<OccluderSpec> occluders;
  std::vector<Appearance> appearance;  // per person, in scene order
};

const char* to_string(ClutterShape s);
const char* to_string(OccluderSide s);

}  // namespace percept::scene
