#include "scene/ceiling_camera.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "scene/frame_clock.hpp"
#include "scene/image_library.hpp"
#include "scene/lighting.hpp"
#include "scene/palette.hpp"
#include "scene/random.hpp"

namespace percept::scene {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kShift = 4;  // sub-pixel bits of the polygons
constexpr double kSubPixel = 1 << kShift;
constexpr int kOutlinePoints = 24;  // per ellipse
constexpr int kEdgePoints = 8;      // per straight edge (they bend under a fish-eye lens)

// What the camera sees beyond the floor: the walls, plain paint.
const cv::Vec3b kWallBgr(196, 208, 214);
const cv::Scalar kTrousersBgr(70, 56, 50);
// The day window's sunlit floor reaches this far into the room and is this much brighter.
constexpr double kSunlitDepth = 1.2;  // m
constexpr float kSunlitGain = 2.5f;

cv::Scalar bgr(const std::array<int, 3>& rgb, double scale = 1.0) { return cv::Scalar(rgb[2] * scale, rgb[1] * scale, rgb[0] * scale); }

std::vector<std::array<double, 2>> ellipse_outline(double cx, double cy, double along, double across, double direction) {
  std::vector<std::array<double, 2>> out;
  const double c = std::cos(direction), s = std::sin(direction);
  for (int i = 0; i < kOutlinePoints; ++i) {
    const double a = 2 * kPi * i / kOutlinePoints, p = along * std::cos(a), q = across * std::sin(a);
    out.push_back({cx + p * c - q * s, cy + p * s + q * c});
  }
  return out;
}

// A polygon's corners with kEdgePoints points along each edge.
std::vector<std::array<double, 2>> densified(const std::vector<std::array<double, 2>>& corners) {
  std::vector<std::array<double, 2>> out;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const auto& a = corners[i];
    const auto& b = corners[(i + 1) % corners.size()];
    for (int k = 0; k < kEdgePoints; ++k) {
      const double f = static_cast<double>(k) / kEdgePoints;
      out.push_back({a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])});
    }
  }
  return out;
}

std::vector<std::array<double, 2>> furniture_outline(const FurnitureSpec& f, const FurniturePlacement& p) {
  const double yaw = p.yaw_deg * kDeg;
  if (f.shape == FurnitureShape::kRound) return ellipse_outline(p.x, p.y, f.length / 2, f.width / 2, yaw);
  const double c = std::cos(yaw), s = std::sin(yaw), l = f.length / 2, w = f.width / 2;
  std::vector<std::array<double, 2>> corners;
  for (const auto& [a, b] : {std::pair{l, w}, std::pair{-l, w}, std::pair{-l, -w}, std::pair{l, -w}})
    corners.push_back({p.x + a * c - b * s, p.y + a * s + b * c});
  return densified(corners);
}

std::size_t placement_at(const FurnitureSpec& f, double t) {
  std::size_t i = 0;
  while (i + 1 < f.placements.size() && f.placements[i + 1].t <= t) ++i;
  return i;
}

}  // namespace

CameraModel CeilingCameraRenderer::camera_model(const CeilingCameraSpec& spec, const Vec3& room_size) {
  CameraModel m = spec.intrinsics
                      ? CameraModel::from_intrinsics(spec.width, spec.height_px, (*spec.intrinsics)[0], (*spec.intrinsics)[1],
                                                     (*spec.intrinsics)[2], (*spec.intrinsics)[3], CameraMounting::kCeiling)
                      : CameraModel::from_horizontal_fov(spec.width, spec.height_px, spec.horizontal_fov_deg, CameraMounting::kCeiling);
  const FloorPoint below =
      spec.position ? FloorPoint{(*spec.position)[0], (*spec.position)[1]} : FloorPoint{room_size.x / 2, room_size.y / 2};
  m.with_ceiling_mounting(spec.height, below);
  if (spec.fisheye)
    m.with_distortion(LensDistortion::kFisheye, {(*spec.fisheye)[0], (*spec.fisheye)[1], (*spec.fisheye)[2], (*spec.fisheye)[3]});
  return m;
}

CeilingCameraRenderer::CeilingCameraRenderer(const Scene& scene, std::uint64_t seed)
    : scene_(scene), seed_(seed), camera_(camera_model(scene.ceiling ? scene.ceiling->camera : CeilingCameraSpec{}, scene.room.size)) {
  if (!scene.ceiling) throw std::invalid_argument("the scene has no `ceiling_camera`");
  const CeilingScene& c = *scene_.ceiling;
  fps_ = c.camera.fps;
  const int W = camera_.width(), H = camera_.height();

  // People: the target is id 1, everyone else 2, 3, … in scene order.
  const Person* target = scene_.target();
  int next_id = kTargetId + 1;
  for (std::size_t i = 0; i < scene_.people.size(); ++i) {
    const Person& p = scene_.people[i];
    motions_.emplace_back(p);
    Rng rng(derive_seed(seed, fmt::format("ceiling/appearance/{}", i)));
    const Appearance a = i < scene_.visuals.appearance.size() ? scene_.visuals.appearance[i] : Appearance{};
    CeilingLook look;
    look.name = p.name;
    look.target = &p == target;
    look.id = look.target ? kTargetId : next_id++;
    const auto& clothing = kClothingColours[rng.below(kClothingColours.size())];
    look.clothing = a.clothing.value_or(clothing);
    look.hair = kHairColours[rng.below(kHairColours.size())];
    const std::size_t tone = rng.below(kSkinTones.size());
    const auto& skin = kSkinTones[a.skin_tone >= 0 ? static_cast<std::size_t>(a.skin_tone) : tone];
    look.skin = {static_cast<int>(skin[0]), static_cast<int>(skin[1]), static_cast<int>(skin[2])};
    look.height_m = a.height_m > 0 ? a.height_m : (p.trajectory.empty() ? 1.5 : p.trajectory.front().position.z) + 0.2;
    looks_.push_back(look);
  }

  robot_ = c.robot;
  if (robot_) {
    RobotState start;
    if (robot_->start_floor) {
      start.x = (*robot_->start_floor)[0];
      start.y = (*robot_->start_floor)[1];
    } else {
      const FloorPoint f = camera_.floor_of({(*robot_->start_pixel)[0], (*robot_->start_pixel)[1]}, robot_->height);
      start.x = f.x;
      start.y = f.y;
    }
    start.heading = robot_->heading_deg * kDeg;
    robot_motion_.emplace(start);
  }

  lightings_.push_back(scene_.visuals.lighting);
  for (const auto& s : c.light_switches) {
    lightings_.push_back(s.lighting);
    switch_times_.push_back(s.t);
  }
  light_maps_.resize(lightings_.size());

  // Each pixel's floor point, from the camera model (fish-eye included).
  floor_x_.create(H, W, CV_32F);
  floor_y_.create(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const FloorPoint f = camera_.floor_of({static_cast<double>(u), static_cast<double>(v)});
      floor_x_.at<float>(v, u) = static_cast<float>(f.x);
      floor_y_.at<float>(v, u) = static_cast<float>(f.y);
    }
  // The floor: the photo tiled `tile` metres wide, upright as the camera sees it (rows along −y),
  // its contrast softened toward its mean as a floor's; the walls beyond it.
  const FloorSpec& fs = c.floor;
  const bool texture = [&] {
    const auto names = texture_names();
    return std::find(names.begin(), names.end(), fs.texture) != names.end();
  }();
  const cv::Mat& photo = texture ? load_texture(fs.texture) : load_background(fs.texture);
  const double texels_per_m = photo.cols / fs.tile;
  cv::Mat mx(H, W, CV_32F), my(H, W, CV_32F);
  const Vec3 room = scene_.room.size;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double x = floor_x_.at<float>(v, u), y = floor_y_.at<float>(v, u);
      double tx = std::fmod(x * texels_per_m, photo.cols), ty = std::fmod((room.y - y) * texels_per_m, photo.rows);
      if (tx < 0) tx += photo.cols;
      if (ty < 0) ty += photo.rows;
      mx.at<float>(v, u) = static_cast<float>(std::min(tx, photo.cols - 1.0));
      my.at<float>(v, u) = static_cast<float>(std::min(ty, photo.rows - 1.0));
    }
  cv::remap(photo, floor_albedo_, mx, my, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  // Softened toward its mean grey, as a floor's pattern is subdued next to the photo's.
  const cv::Scalar mean = cv::mean(floor_albedo_);
  const double grey = (mean[0] + mean[1] + mean[2]) / 3;
  cv::addWeighted(floor_albedo_, 0.6, cv::Mat(floor_albedo_.size(), CV_8UC3, cv::Scalar(grey, grey, grey)), 0.4, 0.0, floor_albedo_);
  for (int v = 0; v < H; ++v) {
    cv::Vec3b* row = floor_albedo_.ptr<cv::Vec3b>(v);
    for (int u = 0; u < W; ++u) {
      const double x = floor_x_.at<float>(v, u), y = floor_y_.at<float>(v, u);
      if (x < 0 || y < 0 || x > room.x || y > room.y) row[u] = kWallBgr;
    }
  }
  labels_.create(H, W, CV_16U);
}

std::int64_t CeilingCameraRenderer::frame_count(double duration) const { return frame_count_for(duration, fps_); }

Timestamp CeilingCameraRenderer::frame_time(std::int64_t k) const { return frame_time_ns(k, fps_); }

std::array<double, 3> CeilingCameraRenderer::image_pose(const RobotState& s) const {
  const double h = robot_ ? robot_->height : 0.0;
  const PixelPoint p = camera_.pixel_of_floor({s.x, s.y}, h);
  constexpr double kStep = 0.01;  // m ahead: the forward direction in the image, where the lens bends it
  const PixelPoint q = camera_.pixel_of_floor({s.x + kStep * std::cos(s.heading), s.y + kStep * std::sin(s.heading)}, h);
  const double image = std::atan2(-(q.v - p.v), q.u - p.u);
  return {p.u, p.v, s.heading + wrap_deg((image - s.heading) / kDeg) * kDeg};
}

std::vector<cv::Point> CeilingCameraRenderer::project(const std::vector<std::array<double, 2>>& floor, double height) const {
  std::vector<cv::Point> out;
  out.reserve(floor.size());
  for (const auto& f : floor) {
    const PixelPoint p = camera_.pixel_of_floor({f[0], f[1]}, height);
    // Clamped far outside the image so that the fixed-point coordinates cannot overflow.
    const double u = std::clamp(p.u, -4.0 * camera_.width(), 5.0 * camera_.width());
    const double v = std::clamp(p.v, -4.0 * camera_.height(), 5.0 * camera_.height());
    out.emplace_back(static_cast<int>(std::lround(u * kSubPixel)), static_cast<int>(std::lround(v * kSubPixel)));
  }
  return out;
}

void CeilingCameraRenderer::fill(cv::Mat& img, const std::vector<cv::Point>& pixels, const cv::Scalar& colour, int id, cv::Rect& bounds) {
  if (pixels.empty()) return;
  cv::fillConvexPoly(img, pixels, colour, cv::LINE_AA, kShift);
  if (id <= 0) return;
  cv::fillConvexPoly(labels_, pixels, cv::Scalar(id), cv::LINE_8, kShift);
  const cv::Rect r = cv::boundingRect(pixels);
  const cv::Rect px(static_cast<int>(std::floor(r.x / kSubPixel)) - 1, static_cast<int>(std::floor(r.y / kSubPixel)) - 1,
                    static_cast<int>(std::ceil(r.width / kSubPixel)) + 3, static_cast<int>(std::ceil(r.height / kSubPixel)) + 3);
  bounds = bounds.empty() ? px : (bounds | px);
}

void CeilingCameraRenderer::build_static_layer(const std::vector<std::size_t>& placements) {
  static_layer_ = floor_albedo_.clone();
  const auto& furniture = scene_.ceiling->furniture;
  std::vector<std::size_t> order(furniture.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return furniture[a].height < furniture[b].height; });
  cv::Rect unused;
  for (std::size_t i : order) {
    const FurnitureSpec& f = furniture[i];
    const auto outline = furniture_outline(f, f.placements[placements[i]]);
    // The sides: the hull of the footprint and the top, darker; then the top.
    std::vector<cv::Point> both = project(outline, 0.0), hull;
    const std::vector<cv::Point> top = project(outline, f.height);
    both.insert(both.end(), top.begin(), top.end());
    cv::convexHull(both, hull);
    fill(static_layer_, hull, bgr(f.colour, 0.6), 0, unused);
    fill(static_layer_, top, bgr(f.colour), 0, unused);
    cv::polylines(static_layer_, top, true, bgr(f.colour, 0.45), 1, cv::LINE_AA, kShift);
  }
  static_placements_ = placements;
}

void CeilingCameraRenderer::draw_person(cv::Mat& img, const CeilingLook& look, const PersonPose& p, cv::Rect& bounds) {
  const double psi = p.heading, fx = std::cos(psi), fy = std::sin(psi), lx = -fy, ly = fx;
  const double sit = p.sitting;
  const double walk = p.speed >= kWalkingSpeed ? std::min(1.0, p.speed / 1.0) * (1.0 - sit) : 0.0;
  const double swing = std::sin(p.gait_phase);
  const double head_h = (1 - sit) * (look.height_m - kHeadBelowTop) + sit * (0.53 * look.height_m + 0.33);
  const double shoulder_h = head_h - kShouldersBelowHead;
  // The shoulders sway toward the standing leg and turn against the hips.
  const double sway = 0.025 * walk * swing, twist = 0.15 * walk * swing;
  auto at = [&](double ahead, double left) { return std::array<double, 2>{p.x + ahead * fx + left * lx, p.y + ahead * fy + left * ly}; };
  auto part = [&](std::array<double, 2> c, double h, double along, double across, double direction, const cv::Scalar& colour) {
    fill(img, project(ellipse_outline(c[0], c[1], along, across, direction), h), colour, look.id, bounds);
  };
  const cv::Scalar clothing = bgr(look.clothing), sleeves = bgr(look.clothing, 0.8);
  // Feet and legs: alternating ahead and behind while walking; thighs forward when sitting.
  for (int side : {1, -1}) {
    const double stride = 0.28 * walk * swing * side;
    part(at(stride + 0.5 * sit, 0.1 * side), 0.08, 0.13, 0.05, psi, kTrousersBgr);
    if (sit > 0) part(at(0.22 * sit, 0.09 * side), 0.5, 0.05 + 0.17 * sit, 0.075, psi, kTrousersBgr);
  }
  // Arms swing against the legs; on the lap when sitting.
  for (int side : {1, -1})
    part(at(-0.15 * walk * swing * side + 0.15 * sit, 0.22 * side + sway), shoulder_h - 0.2, 0.12, 0.05, psi, sleeves);
  part(at(0.0, sway), shoulder_h, 0.12, 0.23, psi + twist, clothing);
  const auto head = at(0.02, sway);
  part(head, head_h, 0.105, 0.085, psi, bgr(look.hair));
  // The face: the skin at the front of the head shows which way the person faces.
  part({head[0] + 0.065 * fx, head[1] + 0.065 * fy}, head_h - 0.05, 0.035, 0.055, psi, bgr(look.skin));
}

void CeilingCameraRenderer::draw_robot(cv::Mat& img, const RobotState& s, cv::Rect& bounds) {
  const double r = robot_->radius, h = robot_->height;
  const auto disc = ellipse_outline(s.x, s.y, r, r, s.heading);
  std::vector<cv::Point> both = project(disc, 0.0), hull;
  const std::vector<cv::Point> top = project(disc, h);
  both.insert(both.end(), top.begin(), top.end());
  cv::convexHull(both, hull);
  fill(img, hull, cv::Scalar(75, 70, 70), kRobotId, bounds);
  fill(img, top, cv::Scalar(222, 220, 218), kRobotId, bounds);
  // The heading marker: a red wedge from behind the centre to the front edge.
  const double c = std::cos(s.heading), sn = std::sin(s.heading);
  auto at = [&](double ahead, double left) { return std::array<double, 2>{s.x + ahead * c - left * sn, s.y + ahead * sn + left * c}; };
  fill(img, project(densified({at(0.9 * r, 0), at(-0.4 * r, 0.5 * r), at(-0.4 * r, -0.5 * r)}), h), cv::Scalar(30, 40, 225), kRobotId,
       bounds);
}

const cv::Mat& CeilingCameraRenderer::light_map(std::size_t lighting) {
  cv::Mat& m = light_maps_[lighting];
  if (!m.empty()) return m;
  const LightingSpec& l = lightings_[lighting];
  const Vec3 room = scene_.room.size;
  const int W = camera_.width(), H = camera_.height();
  const auto colour = colour_temperature_gains(l.colour_temperature_k);
  const double base = l.illumination * l.gain;
  m.create(H, W, CV_32FC3);
  if (!l.window) {
    m.setTo(cv::Scalar(base * colour[0], base * colour[1], base * colour[2]));
    return m;
  }
  // The window is in the wall the direction `azimuth` (room frame) points to from the room's
  // centre, `width` degrees of it seen from there. Its light adds `strength` times the room's at the
  // window, falling off with the distance from it (a Gaussian, σ = spread/25 m: 2 m for the preset's
  // 50°); the sun lights a patch of floor in front of it as wide as the window and kSunlitDepth deep.
  const double a = l.window->azimuth_deg * kDeg, dx = std::cos(a), dy = std::sin(a);
  const bool x_wall = std::fabs(dx) * room.y > std::fabs(dy) * room.x;  // the ray from the centre meets an x wall first
  auto along_wall = [&](double azimuth_deg) {  // where a ray from the centre meets the window's wall (y on an x wall, else x)
    const double b = azimuth_deg * kDeg;
    return x_wall ? room.y / 2 + std::tan(b) * (dx > 0 ? room.x / 2 : -room.x / 2)
                  : room.x / 2 + (dy > 0 ? room.y / 2 : -room.y / 2) / std::tan(b);
  };
  const double e0 = along_wall(l.window->azimuth_deg - l.window->width_deg / 2),
               e1 = along_wall(l.window->azimuth_deg + l.window->width_deg / 2);
  const double lo = std::min(e0, e1), hi = std::max(e0, e1), mid = (lo + hi) / 2;
  const double sigma = l.window->spread_deg / 25.0;
  for (int v = 0; v < H; ++v) {
    cv::Vec3f* row = m.ptr<cv::Vec3f>(v);
    for (int u = 0; u < W; ++u) {
      const double x = floor_x_.at<float>(v, u), y = floor_y_.at<float>(v, u);
      const double depth = std::max(0.0, x_wall ? (dx > 0 ? room.x - x : x) : (dy > 0 ? room.y - y : y));
      const double along = x_wall ? y : x;
      const double d2 = depth * depth + (along - mid) * (along - mid);
      double light = base * (1.0 + l.window->strength * std::exp(-d2 / (2 * sigma * sigma)));
      const bool floor = x >= 0 && y >= 0 && x <= room.x && y <= room.y;
      if (floor && depth <= kSunlitDepth && along >= lo && along <= hi) light *= kSunlitGain;
      row[u] =
          cv::Vec3f(static_cast<float>(light * colour[0]), static_cast<float>(light * colour[1]), static_cast<float>(light * colour[2]));
    }
  }
  return m;
}

CeilingFrame CeilingCameraRenderer::render(std::int64_t k, const std::optional<RobotCommand>& command) {
  CeilingFrame frame;
  const double t = ns_to_seconds(frame_time(k));
  if (robot_motion_) {
    if (command)
      robot_motion_->advance(t, command->speed, command->turn_rate);
    else
      robot_motion_->advance(t, robot_->commands);
    frame.robot = robot_motion_->state();
  }
  std::vector<std::size_t> placements;
  for (const auto& f : scene_.ceiling->furniture) placements.push_back(placement_at(f, t));
  if (!static_placements_ || *static_placements_ != placements) build_static_layer(placements);
  cv::Mat img = static_layer_.clone();
  labels_.setTo(0);

  // Lowest first: the robot, then people by the height of their heads.
  struct Drawn {
    int id;
    std::string name;
    double x, y;
    cv::Rect bounds;
  };
  std::vector<Drawn> drawn;
  if (frame.robot) {
    Drawn d{kRobotId, "robot", frame.robot->x, frame.robot->y, {}};
    draw_robot(img, *frame.robot, d.bounds);
    drawn.push_back(d);
  }
  std::vector<std::pair<double, std::size_t>> order;
  std::vector<PersonPose> poses;
  for (std::size_t i = 0; i < motions_.size(); ++i) {
    poses.push_back(motions_[i].at(t));
    const double sit = poses.back().sitting;
    order.emplace_back((1 - sit) * looks_[i].height_m + sit * 0.53 * looks_[i].height_m, i);
  }
  std::stable_sort(order.begin(), order.end());
  for (const auto& [height, i] : order) {
    Drawn d{looks_[i].id, looks_[i].name, poses[i].x, poses[i].y, {}};
    draw_person(img, looks_[i], poses[i], d.bounds);
    drawn.push_back(d);
  }
  // Boxes from the label image: the pixels each object still shows.
  const cv::Rect image(0, 0, img.cols, img.rows);
  for (const Drawn& d : drawn) {
    const cv::Rect roi = d.bounds & image;
    CeilingObject o{d.id, d.name, 0, 0, 0, 0, d.x, d.y, 0};
    int u0 = img.cols, v0 = img.rows, u1 = -1, v1 = -1;
    for (int v = roi.y; v < roi.y + roi.height; ++v) {
      const std::uint16_t* row = labels_.ptr<std::uint16_t>(v);
      for (int u = roi.x; u < roi.x + roi.width; ++u)
        if (row[u] == d.id) {
          ++o.pixels;
          u0 = std::min(u0, u);
          u1 = std::max(u1, u);
          v0 = std::min(v0, v);
          v1 = std::max(v1, v);
        }
    }
    if (o.pixels == 0) continue;
    o.left = u0;
    o.top = v0;
    o.width = u1 - u0 + 1;
    o.height = v1 - v0 + 1;
    frame.objects.push_back(o);
  }
  std::sort(frame.objects.begin(), frame.objects.end(), [](const CeilingObject& a, const CeilingObject& b) { return a.id < b.id; });

  frame.lighting = static_cast<std::size_t>(std::upper_bound(switch_times_.begin(), switch_times_.end(), t) - switch_times_.begin());
  cv::RNG rng(derive_seed(seed_, fmt::format("ceiling/noise/{}", k)));
  expose(img, light_map(frame.lighting), lightings_[frame.lighting], rng, work_, frame.bgr);
  cv::Mat ch[3], maxc;
  cv::split(frame.bgr, ch);
  cv::max(ch[0], ch[1], maxc);
  cv::max(maxc, ch[2], maxc);
  frame.saturated = static_cast<double>(cv::countNonZero(maxc == 255)) / static_cast<double>(maxc.total());
  return frame;
}

}  // namespace percept::scene
