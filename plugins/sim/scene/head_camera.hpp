// The robot head's camera (issue 6): a pinhole on the head's pan joint (percept::CameraModel) that
// sees the scene's people, with real face crops (image_library.hpp) at their true azimuth and
// distance, tinted to several skin tones, on simple bodies in clothing colours; a real photograph as
// the room's background (a cylinder around the head, fixed in the body frame, so the view turns with
// the pan); clutter objects; occluders in front of faces; lighting and sensor (lighting.hpp).
//
// Geometry. A person's position is their mouth; the face centre is kFaceAbove above it and the face
// box (the labelled box of the crop) is kFaceSize metres wide and tall, facing the camera. A point is
// projected from the camera's optical centre (`camera.position` in the head frame) with
// CameraModel::pixel_of; its size in pixels is fx·size/depth, depth along the optical axis. The face
// box written to faces.csv is where the crop's labelled box lands in the frame, clipped to the image.
// A face is in view when its centre projects inside the image (CameraModel::contains).
//
// Deterministic: frame k of a scene and seed is the same bytes on every run and machine (appearance
// from the seed's "camera/..." streams, sensor noise from cv::RNG seeded per frame).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acoustics/renderer.hpp"
#include "percept/camera/camera_model.hpp"
#include "percept/time.hpp"
#include "scene/scene.hpp"

namespace percept::scene {

inline constexpr double kFaceSize = 0.16;   // m, the face box's side
inline constexpr double kFaceAbove = 0.05;  // m, face centre above the mouth

struct RenderedFace {
  int id = 0;  // person index + 1 (scene order)
  std::string person;
  bool target = false;
  double x = 0, y = 0, w = 0, h = 0;  // the face box in the frame (clipped to it), pixels
  double u = 0, v = 0;                // where the face centre projects
  std::vector<double> covered;        // per occluder of the scene: the fraction of the box it covers
};

struct HeadFrame {
  cv::Mat bgr;                      // CV_8UC3, width × height
  std::vector<RenderedFace> faces;  // the faces in view
  bool target_in_view = false;
  double saturated = 0;  // fraction of pixels with a channel at 255
};

// What a person looks like once resolved from the scene and seed.
struct ResolvedAppearance {
  std::string face;
  int skin_tone = 0;
  std::array<int, 3> clothing{0, 0, 0};  // RGB
  double height_m = 1.7;
};

// A room point seen by a head camera on `head` (its pan included): the pixel, and the depth along the
// optical axis (m); nullopt behind or within 5 cm of the camera.
std::optional<cv::Point2d> project_to_head_camera(const CameraModel& camera, const HeadPose& head, const Vec3& room_point,
                                                  double* depth = nullptr);

class HeadCameraRenderer {
 public:
  // Throws std::runtime_error when a photograph cannot be loaded, std::invalid_argument when the
  // scene has no camera.
  HeadCameraRenderer(const Scene& scene, std::uint64_t seed);

  static CameraModel camera_model(const CameraSpec& spec);
  const CameraModel& camera() const { return camera_; }
  double fps() const { return fps_; }
  // Frames of a recording of `duration` s: k/fps < duration.
  std::int64_t frame_count(double duration) const;
  // Frame k's capture time, ns (k/fps rounded to the nanosecond).
  Timestamp frame_time(std::int64_t k) const;

  // Frame k with the head at `pan_deg` (positive: turned left).
  HeadFrame render(std::int64_t k, double pan_deg);
  // The same geometry without pixels (truth.csv's in_view, faces.csv).
  HeadFrame geometry(std::int64_t k, double pan_deg) const;

  const std::vector<ResolvedAppearance>& appearance() const { return looks_; }
  const std::vector<ClutterObject>& clutter() const { return clutter_; }

 private:
  struct Placed;
  std::vector<Placed> place(double t, double pan_deg) const;
  void update_view(double pan_deg);
  void draw_person(cv::Mat& img, const Placed& p) const;
  void draw_clutter(cv::Mat& img, const Placed& p) const;
  void draw_occluder(cv::Mat& img, const Placed& p, RenderedFace& face) const;
  std::optional<cv::Point2d> project(const Vec3& room_point, double pan_deg, double* depth = nullptr) const;

  Scene scene_;
  std::uint64_t seed_;
  CameraModel camera_;
  double fps_ = 30;
  std::vector<std::optional<acoustics::Trajectory>> paths_;
  std::vector<ResolvedAppearance> looks_;
  std::vector<cv::Mat> faces_;   // tinted crops, per person
  std::vector<cv::Mat> alphas_;  // CV_32F masks of the crops
  std::vector<cv::Rect> boxes_;  // labelled box in each crop
  std::vector<ClutterObject> clutter_;
  std::vector<cv::Mat> clutter_textures_;
  std::vector<cv::Mat> occluder_textures_;  // per occluder
  // The view for the current pan: background (window included), light and direction maps.
  std::optional<double> view_pan_;
  cv::Mat background_, light_;
  cv::Mat work_;
};

}  // namespace percept::scene
