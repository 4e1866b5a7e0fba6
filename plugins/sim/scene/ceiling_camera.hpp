// The ceiling camera (issue 6, KSERA seed 001): a camera looking straight down from the ceiling
// (percept::CameraModel with ceiling mounting, optionally fish-eye) that sees the room's floor (a
// real photo as its texture, walls beyond it), furniture as boxes and discs (moved mid-scene when
// the scene says), people from above (feet, arms, shoulders and head as horizontal ellipses at
// their heights, with the gait's leg alternation, arm swing and shoulder sway while walking, lower
// when sitting) and the robot (a disc with a red heading wedge on its top), under the scene's
// lighting and its light switches (lighting.hpp: illumination, colour temperature, the day window's
// light and its sunlit, saturating patch of floor, blur and sensor noise).
//
// Geometry. Every shape is a horizontal outline at a height above the floor, projected point by
// point with CameraModel::pixel_of_floor(point, height): perspective and fish-eye come from the
// model alone. The floor frame is the room's x, y (ceiling.hpp). A person's floor point is the
// centre of their shoulders; the head's centre is kHeadBelowTop below the top of their head.
//
// Ground truth. Each person and the robot are also drawn as their id into a label image: an
// object's box (gt.txt) is the bounding box of the pixels that show it, so a part hidden under
// someone taller or outside the image does not count.
//
// Deterministic: frame k of a scene and seed is the same bytes on every run (appearance from the
// seed's "ceiling/..." streams, sensor noise from cv::RNG seeded per frame).
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "percept/camera/camera_model.hpp"
#include "percept/time.hpp"
#include "scene/person_motion.hpp"
#include "scene/robot_motion.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

inline constexpr int kTargetId = 1;  // gt.txt: the target person; distracters 2, 3, … in scene order
inline constexpr int kRobotId = 100;
inline constexpr double kHeadBelowTop = 0.11;        // m: the head's centre below the top of the head
inline constexpr double kShouldersBelowHead = 0.22;  // m: the shoulders' plane below the head's centre

// One object the ceiling camera shows in a frame (one gt.txt row).
struct CeilingObject {
  int id = 0;
  std::string name;
  int left = 0, top = 0, width = 0, height = 0;  // bounding box of its visible pixels
  double x = 0, y = 0;                           // its floor point, m
  std::int64_t pixels = 0;                       // how many pixels show it
};

struct CeilingFrame {
  cv::Mat bgr;                         // CV_8UC3
  std::vector<CeilingObject> objects;  // the visible ones, by id
  std::optional<RobotState> robot;     // where the robot is at the frame's time
  std::size_t lighting = 0;            // 0: the scene's `lighting`; i: light switch i − 1
  double saturated = 0;                // fraction of pixels with a channel at 255
};

// What a person looks like from above once resolved from the scene and seed.
struct CeilingLook {
  int id = 0;
  std::string name;
  bool target = false;
  std::array<int, 3> clothing{0, 0, 0}, hair{0, 0, 0}, skin{0, 0, 0};  // RGB
  double height_m = 1.7;
};

class CeilingCameraRenderer {
 public:
  // Throws std::invalid_argument when the scene has no ceiling camera, std::runtime_error when the
  // floor's photo cannot be loaded.
  CeilingCameraRenderer(const Scene& scene, std::uint64_t seed);

  static CameraModel camera_model(const CeilingCameraSpec& spec, const Vec3& room_size);
  const CameraModel& camera() const { return camera_; }
  double fps() const { return fps_; }
  std::int64_t frame_count(double duration) const;
  Timestamp frame_time(std::int64_t k) const;

  // Frame k. Frames come in increasing k: the robot moves on from the previous one, along the
  // scene's command schedule, or, when `command` is given, at that velocity since the previous frame.
  CeilingFrame render(std::int64_t k, const std::optional<RobotCommand>& command = std::nullopt);

  // The robot's pose in the image (conventions.md): the pixel of the centre of its top, and the
  // heading ψ = atan2(−Δv, Δu) of its forward direction there (unwrapped like the floor heading).
  std::array<double, 3> image_pose(const RobotState& s) const;
  const std::optional<RobotSpec>& robot() const { return robot_; }
  const std::vector<CeilingLook>& looks() const { return looks_; }
  // The lightings in force over the scene: the scene's `lighting`, then each switch's.
  const std::vector<LightingSpec>& lightings() const { return lightings_; }

 private:
  void build_static_layer(const std::vector<std::size_t>& placements);
  void draw_person(cv::Mat& img, const CeilingLook& look, const PersonPose& pose, cv::Rect& bounds);
  void draw_robot(cv::Mat& img, const RobotState& s, cv::Rect& bounds);
  void fill(cv::Mat& img, const std::vector<cv::Point>& pixels, const cv::Scalar& bgr, int id, cv::Rect& bounds);
  std::vector<cv::Point> project(const std::vector<std::array<double, 2>>& floor, double height) const;
  const cv::Mat& light_map(std::size_t lighting);

  Scene scene_;
  std::uint64_t seed_;
  CameraModel camera_;
  double fps_ = 15;
  std::vector<PersonMotion> motions_;
  std::vector<CeilingLook> looks_;
  std::optional<RobotSpec> robot_;
  std::optional<RobotMotion> robot_motion_;
  std::vector<LightingSpec> lightings_;
  std::vector<double> switch_times_;
  cv::Mat floor_x_, floor_y_;  // CV_32F: each pixel's floor point (m)
  cv::Mat floor_albedo_;       // the floor and walls, no furniture
  std::vector<cv::Mat> light_maps_;
  std::optional<std::vector<std::size_t>> static_placements_;
  cv::Mat static_layer_;  // floor and furniture for `static_placements_`
  cv::Mat labels_, work_;
};

}  // namespace percept::scene
