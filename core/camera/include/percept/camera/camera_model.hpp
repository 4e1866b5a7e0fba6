// The camera model every part shares (conventions.md, "Frames and angles"): intrinsics, optional lens
// distortion and the mounting of a camera, mapping pixels to directions and back.
//
// Two mountings, one file format:
//   - a head camera looks along the head's +y axis: a pixel maps to a head-frame azimuth (90° straight
//     ahead, falling to the right of the image) and elevation, and to the body frame given the pan;
//   - a ceiling camera looks straight down from `mounting.height` metres: a pixel maps to a floor
//     point (metres, x along +u, y along −v, so that headings are counter-clockwise as displayed).
//
//   const CameraModel head = CameraModel::load("config/cameras/head_camera.yaml");   // throws CameraModelError
//   const auto dir = head.direction_of({u, v});          // {azimuth_deg, elevation_deg}, head frame
//   const double body = CameraModel::body_azimuth_deg(dir.azimuth_deg, pan_deg);
//   const auto px = head.pixel_of({azimuth_deg, elevation_deg});   // nullopt behind the camera
//
// The YAML layout (`percept::CameraModel::save` writes it; every key but `image_size` and one of
// `intrinsics` / `horizontal_fov_deg` is optional):
//   camera: head                       # head | ceiling
//   image_size: [640, 480]             # width, height in pixels
//   intrinsics: {fx: 554.26, fy: 554.26, cx: 319.5, cy: 239.5}
//   horizontal_fov_deg: 60             # instead of intrinsics: square pixels, principal point centred
//   distortion: {model: none}          # none | radial_tangential (k1 k2 p1 p2 [k3]) | fisheye (k1..k4)
//                                      #   distortion: {model: fisheye, coefficients: [k1, k2, k3, k4]}
//   mounting: {position: [0, 0.03, 0.1], yaw_deg: 0, pitch_deg: 0}   # head: in the head frame (m, °)
//   mounting: {height: 3.0, position: [2.5, 2.0]}                     # ceiling: metres above the floor,
//                                      #   and the floor point straight below the lens
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace percept {

// A bad calibration file or value; the message names the file, line and column when there is one.
class CameraModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CameraMounting { kHead, kCeiling };
enum class LensDistortion { kNone, kRadialTangential, kFisheye };

struct PixelPoint {
  double u = 0;  // column, grows to the right
  double v = 0;  // row, grows downwards
};

struct ViewDirection {
  double azimuth_deg = 90;   // head frame: 0° right, 90° ahead, 180° left
  double elevation_deg = 0;  // above the camera's horizontal plane
};

struct FloorPoint {
  double x = 0;  // metres, along +u
  double y = 0;  // metres, along −v
};

class CameraModel {
 public:
  // A distortion-free pinhole camera with square pixels and a centred principal point.
  static CameraModel from_horizontal_fov(int width, int height, double horizontal_fov_deg, CameraMounting mounting = CameraMounting::kHead);
  static CameraModel from_intrinsics(int width, int height, double fx, double fy, double cx, double cy,
                                     CameraMounting mounting = CameraMounting::kHead);
  static CameraModel load(const std::filesystem::path& yaml_file);
  void save(const std::filesystem::path& yaml_file) const;

  CameraModel& with_distortion(LensDistortion model, std::vector<double> coefficients);
  CameraModel& with_head_mounting(std::array<double, 3> position_m, double yaw_deg, double pitch_deg);
  CameraModel& with_ceiling_mounting(double height_m, FloorPoint below_lens);

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  CameraMounting mounting() const { return mounting_; }
  LensDistortion distortion() const { return distortion_; }
  const std::vector<double>& distortion_coefficients() const { return coefficients_; }
  double horizontal_fov_deg() const;
  double mounting_yaw_deg() const { return yaw_deg_; }
  double mounting_pitch_deg() const { return pitch_deg_; }
  const std::array<double, 3>& mounting_position_m() const { return position_m_; }
  double mounting_height_m() const { return height_m_; }
  FloorPoint below_lens() const { return below_lens_; }
  bool contains(PixelPoint p) const { return p.u >= 0 && p.v >= 0 && p.u <= width_ - 1 && p.v <= height_ - 1; }

  // Undistorted normalized image coordinates (x right, y down, on the plane z = 1) and back.
  std::array<double, 2> normalized_of(PixelPoint p) const;
  PixelPoint pixel_of_normalized(std::array<double, 2> xy) const;

  // Head cameras. Directions are in the head frame, the camera's mounting yaw and pitch included.
  ViewDirection direction_of(PixelPoint p) const;
  std::optional<PixelPoint> pixel_of(ViewDirection d) const;  // nullopt: behind the image plane
  // A point in the head frame (metres: x right, y ahead, z up), seen from the camera's mounting position.
  std::optional<PixelPoint> pixel_of_point(std::array<double, 3> head_point_m) const;
  // The head-frame azimuths the image's horizontal extent covers, at the principal row: {right, left},
  // from the outer edge of the rightmost pixel column (u = width − 0.5) counterclockwise to that of
  // the leftmost (u = −0.5); `left` is unwrapped, so left − right is the field of view even when the
  // view crosses ±180°.
  std::array<double, 2> azimuth_range_deg() const;
  // Body frame = head frame + pan, wrapped to (−180°, 180°] (conventions.md).
  static double body_azimuth_deg(double head_azimuth_deg, double head_pan_deg);

  // Ceiling cameras: a pixel to the point on a horizontal plane `plane_height_m` above the floor, and back.
  FloorPoint floor_of(PixelPoint p, double plane_height_m = 0.0) const;
  PixelPoint pixel_of_floor(FloorPoint f, double plane_height_m = 0.0) const;

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
  CameraMounting mounting_ = CameraMounting::kHead;
  LensDistortion distortion_ = LensDistortion::kNone;
  std::vector<double> coefficients_;
  std::array<double, 3> position_m_{0, 0, 0};
  double yaw_deg_ = 0, pitch_deg_ = 0;
  double height_m_ = 3.0;
  FloorPoint below_lens_{};
};

const char* to_string(CameraMounting m);
const char* to_string(LensDistortion d);

}  // namespace percept
