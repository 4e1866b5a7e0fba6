#include "percept/camera/camera_model.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "percept/angles.hpp"
#include "percept/runtime/diagnostics.hpp"
#include "percept/runtime/yaml_reader.hpp"

namespace percept {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::size_t coefficient_count(LensDistortion d) {
  switch (d) {
    case LensDistortion::kNone:
      return 0;
    case LensDistortion::kRadialTangential:
      return 5;
    case LensDistortion::kFisheye:
      return 4;
  }
  return 0;
}

// Camera axes (x right, y down, z forward) to head axes (x right, y ahead, z up), then the mounting
// pitch (about x, positive tilts up) and yaw (about z, positive turns left like the pan).
std::array<double, 3> camera_to_head(std::array<double, 3> c, double yaw_deg, double pitch_deg) {
  const double x = c[0], y = c[2], z = -c[1];
  const double cp = std::cos(pitch_deg * kDeg), sp = std::sin(pitch_deg * kDeg);
  const double y1 = cp * y - sp * z, z1 = sp * y + cp * z;
  const double cy = std::cos(yaw_deg * kDeg), sy = std::sin(yaw_deg * kDeg);
  return {cy * x - sy * y1, sy * x + cy * y1, z1};
}

std::array<double, 3> head_to_camera(std::array<double, 3> h, double yaw_deg, double pitch_deg) {
  const double cy = std::cos(yaw_deg * kDeg), sy = std::sin(yaw_deg * kDeg);
  const double x = cy * h[0] + sy * h[1], y1 = -sy * h[0] + cy * h[1];
  const double cp = std::cos(pitch_deg * kDeg), sp = std::sin(pitch_deg * kDeg);
  const double y = cp * y1 + sp * h[2], z = -sp * y1 + cp * h[2];
  return {x, -z, y};
}

}  // namespace

const char* to_string(CameraMounting m) { return m == CameraMounting::kHead ? "head" : "ceiling"; }

const char* to_string(LensDistortion d) {
  switch (d) {
    case LensDistortion::kNone:
      return "none";
    case LensDistortion::kRadialTangential:
      return "radial_tangential";
    case LensDistortion::kFisheye:
      return "fisheye";
  }
  return "none";
}

CameraModel CameraModel::from_intrinsics(int width, int height, double fx, double fy, double cx, double cy, CameraMounting mounting) {
  if (width <= 0 || height <= 0)
    throw CameraModelError("camera model: the image size must be positive, got " + std::to_string(width) + "×" + std::to_string(height));
  if (!(fx > 0) || !(fy > 0)) throw CameraModelError("camera model: focal lengths fx and fy must be positive pixels");
  CameraModel m;
  m.width_ = width;
  m.height_ = height;
  m.fx_ = fx;
  m.fy_ = fy;
  m.cx_ = cx;
  m.cy_ = cy;
  m.mounting_ = mounting;
  return m;
}

CameraModel CameraModel::from_horizontal_fov(int width, int height, double horizontal_fov_deg, CameraMounting mounting) {
  if (!(horizontal_fov_deg > 0 && horizontal_fov_deg < 180))
    throw CameraModelError("camera model: the horizontal field of view must lie in (0°, 180°), got " + std::to_string(horizontal_fov_deg) +
                           "°");
  const double f = 0.5 * width / std::tan(0.5 * horizontal_fov_deg * kDeg);
  return from_intrinsics(width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1), mounting);  // centre of the middle pixel
}

CameraModel& CameraModel::with_distortion(LensDistortion model, std::vector<double> coefficients) {
  const std::size_t need = coefficient_count(model);
  if (model == LensDistortion::kRadialTangential && coefficients.size() == 4) coefficients.push_back(0.0);  // k3 optional
  if (coefficients.size() != need)
    throw CameraModelError(std::string("camera model: distortion model ") + to_string(model) + " takes " + std::to_string(need) +
                           " coefficients, got " + std::to_string(coefficients.size()));
  distortion_ = model;
  coefficients_ = std::move(coefficients);
  return *this;
}

CameraModel& CameraModel::with_head_mounting(std::array<double, 3> position_m, double yaw_deg, double pitch_deg) {
  mounting_ = CameraMounting::kHead;
  position_m_ = position_m;
  yaw_deg_ = yaw_deg;
  pitch_deg_ = pitch_deg;
  return *this;
}

CameraModel& CameraModel::with_ceiling_mounting(double height_m, FloorPoint below_lens) {
  if (!(height_m > 0)) throw CameraModelError("camera model: a ceiling camera's mounting height must be positive metres");
  mounting_ = CameraMounting::kCeiling;
  height_m_ = height_m;
  below_lens_ = below_lens;
  return *this;
}

double CameraModel::horizontal_fov_deg() const {
  // Pixel centres are at whole coordinates, so the image spans [−0.5, width − 0.5].
  const double left = std::atan(normalized_of({-0.5, cy_})[0]);
  const double right = std::atan(normalized_of({width_ - 0.5, cy_})[0]);
  return (right - left) / kDeg;
}

PixelPoint CameraModel::pixel_of_normalized(std::array<double, 2> xy) const {
  double x = xy[0], y = xy[1];
  const auto& k = coefficients_;
  if (distortion_ == LensDistortion::kRadialTangential) {
    const double r2 = x * x + y * y;
    const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
    const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
    const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
    x = xd;
    y = yd;
  } else if (distortion_ == LensDistortion::kFisheye) {
    const double r = std::hypot(x, y);
    if (r > 1e-12) {
      const double t = std::atan(r), t2 = t * t;
      const double td = t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
      x *= td / r;
      y *= td / r;
    }
  }
  return {fx_ * x + cx_, fy_ * y + cy_};
}

std::array<double, 2> CameraModel::normalized_of(PixelPoint p) const {
  const double xd = (p.u - cx_) / fx_, yd = (p.v - cy_) / fy_;
  const auto& k = coefficients_;
  if (distortion_ == LensDistortion::kFisheye) {
    // Invert θd = θ(1 + k1θ² + …) by Newton's method; θ stays below 90°.
    const double rd = std::hypot(xd, yd);
    if (rd < 1e-12) return {xd, yd};
    double t = std::min(rd, 1.5);
    for (int i = 0; i < 30; ++i) {
      const double t2 = t * t;
      const double f = t * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])))) - rd;
      const double df = 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
      const double step = f / df;
      t = std::clamp(t - step, 0.0, 1.5607);
      if (std::fabs(step) < 1e-14) break;
    }
    const double scale = std::tan(t) / rd;
    return {xd * scale, yd * scale};
  }
  if (distortion_ == LensDistortion::kRadialTangential) {
    // Newton's method on the 2-D distortion map, from the distorted point.
    double x = xd, y = yd;
    for (int i = 0; i < 30; ++i) {
      const PixelPoint forward = pixel_of_normalized({x, y});
      const double ex = (forward.u - cx_) / fx_ - xd, ey = (forward.v - cy_) / fy_ - yd;
      if (std::hypot(ex, ey) < 1e-14) break;
      const double h = 1e-7;
      const PixelPoint fxp = pixel_of_normalized({x + h, y}), fyp = pixel_of_normalized({x, y + h});
      const double a = ((fxp.u - cx_) / fx_ - xd - ex) / h, c = ((fxp.v - cy_) / fy_ - yd - ey) / h;
      const double b = ((fyp.u - cx_) / fx_ - xd - ex) / h, d = ((fyp.v - cy_) / fy_ - yd - ey) / h;
      const double det = a * d - b * c;
      if (std::fabs(det) < 1e-12) break;
      x -= (d * ex - b * ey) / det;
      y -= (-c * ex + a * ey) / det;
    }
    return {x, y};
  }
  return {xd, yd};
}

ViewDirection CameraModel::direction_of(PixelPoint p) const {
  const auto n = normalized_of(p);
  const auto h = camera_to_head({n[0], n[1], 1.0}, yaw_deg_, pitch_deg_);
  return {std::atan2(h[1], h[0]) / kDeg, std::atan2(h[2], std::hypot(h[0], h[1])) / kDeg};
}

std::optional<PixelPoint> CameraModel::pixel_of(ViewDirection d) const {
  const double a = d.azimuth_deg * kDeg, e = d.elevation_deg * kDeg;
  const auto c = head_to_camera({std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)}, yaw_deg_, pitch_deg_);
  if (c[2] <= 1e-9) return std::nullopt;
  return pixel_of_normalized({c[0] / c[2], c[1] / c[2]});
}

std::optional<PixelPoint> CameraModel::pixel_of_point(std::array<double, 3> head_point_m) const {
  const std::array<double, 3> rel{head_point_m[0] - position_m_[0], head_point_m[1] - position_m_[1], head_point_m[2] - position_m_[2]};
  const auto c = head_to_camera(rel, yaw_deg_, pitch_deg_);
  if (c[2] <= 1e-9) return std::nullopt;
  return pixel_of_normalized({c[0] / c[2], c[1] / c[2]});
}

std::array<double, 2> CameraModel::azimuth_range_deg() const {
  const double right = direction_of({width_ - 0.5, cy_}).azimuth_deg;
  const double left = direction_of({-0.5, cy_}).azimuth_deg;
  return {right, right + degrees_ahead(right, left)};
}

double CameraModel::body_azimuth_deg(double head_azimuth_deg, double head_pan_deg) { return wrap_deg(head_azimuth_deg + head_pan_deg); }

FloorPoint CameraModel::floor_of(PixelPoint p, double plane_height_m) const {
  const auto n = normalized_of(p);
  const double depth = height_m_ - plane_height_m;
  return {below_lens_.x + n[0] * depth, below_lens_.y - n[1] * depth};
}

PixelPoint CameraModel::pixel_of_floor(FloorPoint f, double plane_height_m) const {
  const double depth = height_m_ - plane_height_m;
  return pixel_of_normalized({(f.x - below_lens_.x) / depth, -(f.y - below_lens_.y) / depth});
}

// ---- YAML ----

CameraModel CameraModel::load(const std::filesystem::path& yaml_file) {
  Diagnostics diag;
  YamlReader r(yaml_file.string(), diag);
  const auto fail = [&]() -> CameraModelError { return CameraModelError(diag.format_problems()); };
  const auto root = r.load("camera calibration file");
  if (!root) throw fail();
  if (!r.check_map(*root, "", {"camera", "image_size", "intrinsics", "horizontal_fov_deg", "distortion", "mounting"},
                   "the camera calibration"))
    throw fail();
  const YAML::Node doc = *root;

  CameraMounting mounting = CameraMounting::kHead;
  if (const YAML::Node kind = doc["camera"]) {
    const auto text = r.scalar(kind, "camera", "the camera kind");
    if (text && *text == "ceiling")
      mounting = CameraMounting::kCeiling;
    else if (text && *text != "head")
      r.error(kind, "camera", "unknown camera kind '" + *text + "'", "write head or ceiling");
  }
  std::optional<std::vector<double>> size;
  if (const YAML::Node s = doc["image_size"])
    size = r.reals(s, "image_size", "the image size [width, height] in pixels", 2);
  else
    r.error(doc, "", "the camera calibration has no image_size", "add image_size: [width, height] in pixels");
  if (size && ((*size)[0] < 1 || (*size)[1] < 1 || (*size)[0] != std::floor((*size)[0]) || (*size)[1] != std::floor((*size)[1]))) {
    r.error(doc["image_size"], "image_size", "the image size must be two positive whole numbers of pixels");
    size.reset();
  } else if (constexpr double kLargest = 1 << 20; size && ((*size)[0] > kLargest || (*size)[1] > kLargest)) {
    r.error(doc["image_size"], "image_size", fmt::format("the image size {}×{} is beyond any camera's", (*size)[0], (*size)[1]),
            fmt::format("give the calibrated image's width and height, at most {} pixels each", kLargest));
    size.reset();
  }
  const YAML::Node intr = doc["intrinsics"], fov = doc["horizontal_fov_deg"];
  if (intr && fov) r.error(fov, "horizontal_fov_deg", "both intrinsics and horizontal_fov_deg are given", "keep one of them");
  if (!intr && !fov)
    r.error(doc, "", "the camera calibration has neither intrinsics nor horizontal_fov_deg",
            "add intrinsics: {fx, fy, cx, cy} or horizontal_fov_deg");
  if (!diag.empty() || !size) throw fail();

  const int width = static_cast<int>((*size)[0]), height = static_cast<int>((*size)[1]);
  std::optional<CameraModel> model;
  if (intr) {
    if (r.check_map(intr, "intrinsics", {"fx", "fy", "cx", "cy"}, "the intrinsics")) {
      std::array<std::optional<double>, 4> v;
      const char* keys[] = {"fx", "fy", "cx", "cy"};
      for (int i = 0; i < 4; ++i) {
        const YAML::Node n = intr[keys[i]];
        if (!n)
          r.error(intr, "intrinsics", std::string("the intrinsics have no ") + keys[i], "give fx, fy, cx and cy in pixels");
        else
          v[static_cast<std::size_t>(i)] = r.real(n, YamlReader::join("intrinsics", keys[i]), keys[i]);
      }
      if (v[0] && v[1] && (*v[0] <= 0 || *v[1] <= 0)) r.error(intr, "intrinsics", "fx and fy must be positive pixels");
      if (diag.empty()) model = from_intrinsics(width, height, *v[0], *v[1], *v[2], *v[3], mounting);
    }
  } else if (const auto f = r.real(fov, "horizontal_fov_deg", "the horizontal field of view in degrees")) {
    if (*f <= 0 || *f >= 180)
      r.error(fov, "horizontal_fov_deg", "the horizontal field of view must lie in (0, 180) degrees");
    else
      model = from_horizontal_fov(width, height, *f, mounting);
  }
  if (!model) throw fail();

  if (const YAML::Node d = doc["distortion"]; d && r.check_map(d, "distortion", {"model", "coefficients"}, "the distortion")) {
    const YAML::Node kind = d["model"];
    const auto name = kind ? r.scalar(kind, "distortion.model", "the distortion model") : std::optional<std::string>("none");
    std::optional<LensDistortion> lens;
    if (name == "none")
      lens = LensDistortion::kNone;
    else if (name == "radial_tangential")
      lens = LensDistortion::kRadialTangential;
    else if (name == "fisheye")
      lens = LensDistortion::kFisheye;
    else if (name)
      r.error(kind, "distortion.model", "unknown distortion model '" + *name + "'",
              "write none, radial_tangential (k1 k2 p1 p2 [k3]) or fisheye (k1 k2 k3 k4)");
    std::vector<double> coefficients;
    if (const YAML::Node c = d["coefficients"]) {
      if (auto list = r.reals(c, "distortion.coefficients", "the distortion coefficients")) coefficients = *list;
    }
    if (lens) {
      try {
        model->with_distortion(*lens, coefficients);
      } catch (const CameraModelError& e) {
        r.error(d["coefficients"] ? d["coefficients"] : d, "distortion.coefficients",
                std::string(e.what()).substr(std::string("camera model: ").size()));
      }
    }
  }
  if (const YAML::Node m = doc["mounting"]) {
    if (mounting == CameraMounting::kHead && r.check_map(m, "mounting", {"position", "yaw_deg", "pitch_deg"}, "a head camera's mounting")) {
      std::array<double, 3> position{0, 0, 0};
      double yaw = 0, pitch = 0;
      if (const YAML::Node p = m["position"])
        if (auto v = r.reals(p, "mounting.position", "the camera position [x, y, z] in metres (head frame)", 3))
          position = {(*v)[0], (*v)[1], (*v)[2]};
      if (const YAML::Node y = m["yaw_deg"]) yaw = r.real(y, "mounting.yaw_deg", "the mounting yaw in degrees").value_or(0);
      if (const YAML::Node p = m["pitch_deg"]) pitch = r.real(p, "mounting.pitch_deg", "the mounting pitch in degrees").value_or(0);
      model->with_head_mounting(position, yaw, pitch);
    } else if (mounting == CameraMounting::kCeiling && r.check_map(m, "mounting", {"height", "position"}, "a ceiling camera's mounting")) {
      double height_m = 3.0;
      FloorPoint below{};
      if (const YAML::Node h = m["height"]) {
        height_m = r.real(h, "mounting.height", "the mounting height in metres").value_or(height_m);
        if (height_m <= 0) r.error(h, "mounting.height", "the mounting height must be positive metres");
      }
      if (const YAML::Node p = m["position"])
        if (auto v = r.reals(p, "mounting.position", "the floor point [x, y] below the lens in metres", 2)) below = {(*v)[0], (*v)[1]};
      if (height_m > 0) model->with_ceiling_mounting(height_m, below);
    }
  } else if (mounting == CameraMounting::kCeiling) {
    r.error(doc, "", "a ceiling camera's calibration has no mounting", "add mounting: {height: metres, position: [x, y]}");
  }
  if (!diag.empty()) throw fail();
  return *model;
}

void CameraModel::save(const std::filesystem::path& yaml_file) const {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::BeginMap;
  out << YAML::Key << "camera" << YAML::Value << to_string(mounting_);
  out << YAML::Key << "image_size" << YAML::Value << YAML::Flow << YAML::BeginSeq << width_ << height_ << YAML::EndSeq;
  out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "fx" << YAML::Value << fx_ << YAML::Key
      << "fy" << YAML::Value << fy_ << YAML::Key << "cx" << YAML::Value << cx_ << YAML::Key << "cy" << YAML::Value << cy_ << YAML::EndMap;
  out << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "model" << YAML::Value
      << to_string(distortion_);
  if (!coefficients_.empty()) out << YAML::Key << "coefficients" << YAML::Value << YAML::Flow << coefficients_;
  out << YAML::EndMap;
  out << YAML::Key << "mounting" << YAML::Value << YAML::Flow << YAML::BeginMap;
  if (mounting_ == CameraMounting::kHead) {
    out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << position_m_[0] << position_m_[1] << position_m_[2]
        << YAML::EndSeq;
    out << YAML::Key << "yaw_deg" << YAML::Value << yaw_deg_ << YAML::Key << "pitch_deg" << YAML::Value << pitch_deg_;
  } else {
    out << YAML::Key << "height" << YAML::Value << height_m_;
    out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << below_lens_.x << below_lens_.y << YAML::EndSeq;
  }
  out << YAML::EndMap << YAML::EndMap;
  std::ofstream file(yaml_file, std::ios::binary | std::ios::trunc);
  file << "# Camera calibration (core/camera/include/percept/camera/camera_model.hpp describes the keys)\n" << out.c_str() << "\n";
  if (!file.flush()) throw CameraModelError("camera model: cannot write " + yaml_file.string());
}

}  // namespace percept
