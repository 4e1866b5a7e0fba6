#include "scene/head_camera.hpp"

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

constexpr double kDeg = std::numbers::pi / 180.0;

// The crop is tinted 70% of the way from its own mean skin colour to the tone (palette.hpp).
constexpr double kTint = 0.7;

struct Basis {
  Vec3 right, up;  // unit vectors of the plane facing the camera
};

}  // namespace

// One drawable at one time: a person (index into the scene's people), a clutter object, with its
// projection.
struct HeadCameraRenderer::Placed {
  enum Kind { kPerson, kClutter } kind = kPerson;
  int index = 0;
  double depth = 0;     // along the optical axis, m
  double u = 0, v = 0;  // projection of the anchor (face centre; object bottom centre)
  double px_per_m = 0;  // fx / depth
  bool in_view = false;
  Vec3 anchor;  // room frame
};

CameraModel HeadCameraRenderer::camera_model(const CameraSpec& spec) {
  CameraModel m = spec.intrinsics ? CameraModel::from_intrinsics(spec.width, spec.height, (*spec.intrinsics)[0], (*spec.intrinsics)[1],
                                                                 (*spec.intrinsics)[2], (*spec.intrinsics)[3])
                                  : CameraModel::from_horizontal_fov(spec.width, spec.height, spec.horizontal_fov_deg);
  m.with_head_mounting({spec.position.x, spec.position.y, spec.position.z}, 0.0, 0.0);
  return m;
}

HeadCameraRenderer::HeadCameraRenderer(const Scene& scene, std::uint64_t seed)
    : scene_(scene), seed_(seed), camera_(camera_model(scene.visuals.camera.value_or(CameraSpec{}))) {
  if (!scene.visuals.camera) throw std::invalid_argument("the scene has no `camera`");
  fps_ = scene.visuals.camera->fps;
  for (const auto& p : scene_.people) {
    std::vector<double> times;
    std::vector<Vec3> points;
    for (const auto& w : p.trajectory) {
      times.push_back(w.t);
      points.push_back(w.position);
    }
    if (points.empty())
      paths_.emplace_back();
    else
      paths_.emplace_back(acoustics::Trajectory(times, points));
  }
  // Appearance: what the scene says, the rest from the seed (one stream per person).
  const auto ids = face_ids();
  for (std::size_t i = 0; i < scene_.people.size(); ++i) {
    Rng rng(derive_seed(seed, fmt::format("camera/appearance/{}", i)));
    const Appearance a = i < scene_.visuals.appearance.size() ? scene_.visuals.appearance[i] : Appearance{};
    ResolvedAppearance r;
    const std::size_t pick = rng.below(ids.size());
    r.face = a.face.empty() ? ids[pick] : a.face;
    const int tone = static_cast<int>(rng.below(kSkinTones.size()));
    r.skin_tone = a.skin_tone >= 0 ? a.skin_tone : tone;
    const auto& c = kClothingColours[rng.below(kClothingColours.size())];
    r.clothing = a.clothing.value_or(std::array<int, 3>{c[0], c[1], c[2]});
    const double mouth = paths_[i] ? paths_[i]->at(0).z : 1.5;
    r.height_m = a.height_m > 0 ? a.height_m : mouth + 0.2;
    looks_.push_back(r);

    const FaceCrop& crop = load_face(r.face);
    // Tint: the mean colour of the inner half of the face box moves toward the tone.
    const cv::Rect inner(crop.box.x + crop.box.width / 4, crop.box.y + crop.box.height / 4, std::max(1, crop.box.width / 2),
                         std::max(1, crop.box.height / 2));
    const cv::Scalar mean = cv::mean(crop.bgr(inner & cv::Rect(0, 0, crop.bgr.cols, crop.bgr.rows)));
    const auto& tone_rgb = kSkinTones[static_cast<std::size_t>(r.skin_tone)];
    cv::Mat tinted;
    crop.bgr.convertTo(tinted, CV_32FC3);
    const cv::Scalar gains(1 + kTint * (tone_rgb[2] / std::max(1.0, mean[0]) - 1), 1 + kTint * (tone_rgb[1] / std::max(1.0, mean[1]) - 1),
                           1 + kTint * (tone_rgb[0] / std::max(1.0, mean[2]) - 1));
    cv::multiply(tinted, gains, tinted);
    tinted.convertTo(tinted, CV_8UC3);
    faces_.push_back(tinted);
    boxes_.push_back(crop.box);
    // The head's outline: an ellipse around the box, taller above it (hair), feathered.
    cv::Mat alpha(crop.bgr.size(), CV_32F, cv::Scalar(0));
    const cv::Point2f centre(static_cast<float>(crop.box.x + crop.box.width / 2.0),
                             static_cast<float>(crop.box.y + crop.box.height * 0.42));
    cv::ellipse(alpha, cv::RotatedRect(centre, cv::Size2f(crop.box.width * 1.3f, crop.box.height * 1.6f), 0), cv::Scalar(1), cv::FILLED,
                cv::LINE_AA);
    const double feather = std::max(1.0, crop.box.width * 0.06);
    cv::GaussianBlur(alpha, alpha, cv::Size(0, 0), feather);
    alphas_.push_back(alpha);
  }
  // Clutter: the listed objects and `count` random ones, in front of the body's forward half,
  // below face height so that they never hide a face by chance (occluders do that on purpose).
  clutter_ = scene_.visuals.clutter.objects;
  {
    Rng rng(derive_seed(seed, "camera/clutter"));
    const auto textures = texture_names();
    const HeadPose body = scene_.head.panned(0);
    for (int i = 0; i < scene_.visuals.clutter.count; ++i) {
      ClutterObject o;
      for (int attempt = 0; attempt < 200; ++attempt) {
        const double az = rng.uniform(55.0, 125.0), dist = rng.uniform(1.2, 3.5);
        Vec3 p = body.to_room(head_point(az, dist, 0.0));
        p.z = rng.uniform() < 0.5 ? 0.0 : 0.72;  // on the floor or on a table
        o.position = p;
        if (p.x > 0.2 && p.y > 0.2 && p.x < scene_.room.size.x - 0.2 && p.y < scene_.room.size.y - 0.2) break;
      }
      o.shape = rng.uniform() < 0.6 ? ClutterShape::kBox : ClutterShape::kRound;
      o.width = rng.uniform(0.15, 0.5);
      o.height = std::min(rng.uniform(0.15, 0.5), 0.95 - o.position.z + 0.05);
      o.texture = textures[rng.below(textures.size())];
      clutter_.push_back(o);
    }
    for (std::size_t i = 0; i < clutter_.size(); ++i) {
      const cv::Mat& tex = load_texture(clutter_[i].texture);
      // A random stretch of the photo, a third to a half of it.
      Rng pick(derive_seed(seed, fmt::format("camera/clutter/texture/{}", i)));
      const int w = std::max(8, static_cast<int>(tex.cols * pick.uniform(0.33, 0.5)));
      const int h = std::max(8, static_cast<int>(tex.rows * pick.uniform(0.33, 0.5)));
      const int x = static_cast<int>(pick.below(static_cast<std::uint64_t>(tex.cols) - static_cast<std::uint64_t>(w) + 1));
      const int y = static_cast<int>(pick.below(static_cast<std::uint64_t>(tex.rows) - static_cast<std::uint64_t>(h) + 1));
      clutter_textures_.push_back(tex(cv::Rect(x, y, w, h)).clone());
    }
  }
  for (const auto& o : scene_.visuals.occluders) occluder_textures_.push_back(load_texture(o.texture));
  (void)load_background(scene_.visuals.background.file.empty() ? scene_.visuals.background.image : scene_.visuals.background.file.string());
}

std::int64_t HeadCameraRenderer::frame_count(double duration) const { return frame_count_for(duration, fps_); }

Timestamp HeadCameraRenderer::frame_time(std::int64_t k) const { return frame_time_ns(k, fps_); }

std::optional<cv::Point2d> HeadCameraRenderer::project(const Vec3& room_point, double pan_deg, double* depth) const {
  return project_to_head_camera(camera_, scene_.head.panned(pan_deg), room_point, depth);
}

std::optional<cv::Point2d> project_to_head_camera(const CameraModel& camera, const HeadPose& head, const Vec3& room_point, double* depth) {
  const Vec3 h = head.to_head(room_point);
  const auto& m = camera.mounting_position_m();
  const double dx = h.x - m[0], dy = h.y - m[1], dz = h.z - m[2];
  if (depth != nullptr) *depth = dy;
  if (dy <= 0.05) return std::nullopt;
  ViewDirection d;
  d.azimuth_deg = std::atan2(dy, dx) / kDeg;
  d.elevation_deg = std::atan2(dz, std::hypot(dx, dy)) / kDeg;
  const auto px = camera.pixel_of(d);
  if (!px) return std::nullopt;
  return cv::Point2d(px->u, px->v);
}

std::vector<HeadCameraRenderer::Placed> HeadCameraRenderer::place(double t, double pan_deg) const {
  std::vector<Placed> out;
  for (std::size_t i = 0; i < scene_.people.size(); ++i) {
    if (!paths_[i]) continue;
    Placed p;
    p.kind = Placed::kPerson;
    p.index = static_cast<int>(i);
    p.anchor = paths_[i]->at(t);
    p.anchor.z += kFaceAbove;
    const auto px = project(p.anchor, pan_deg, &p.depth);
    if (!px) continue;
    p.u = px->x;
    p.v = px->y;
    p.px_per_m = camera_.fx() / p.depth;
    p.in_view = camera_.contains({p.u, p.v});
    out.push_back(p);
  }
  for (std::size_t i = 0; i < clutter_.size(); ++i) {
    Placed p;
    p.kind = Placed::kClutter;
    p.index = static_cast<int>(i);
    p.anchor = clutter_[i].position;
    const auto px = project(p.anchor, pan_deg, &p.depth);
    if (!px) continue;
    p.u = px->x;
    p.v = px->y;
    p.px_per_m = camera_.fx() / p.depth;
    out.push_back(p);
  }
  // Far to near: the painter's algorithm.
  std::stable_sort(out.begin(), out.end(), [](const Placed& a, const Placed& b) { return a.depth > b.depth; });
  return out;
}

HeadFrame HeadCameraRenderer::geometry(std::int64_t k, double pan_deg) const {
  HeadFrame f;
  const double t = ns_to_seconds(frame_time(k));
  const Person* target = scene_.target();
  for (const auto& p : place(t, pan_deg)) {
    if (p.kind != Placed::kPerson || !p.in_view) continue;
    const Person& person = scene_.people[static_cast<std::size_t>(p.index)];
    RenderedFace face;
    face.id = p.index + 1;
    face.person = person.name;
    face.target = &person == target;
    face.u = p.u;
    face.v = p.v;
    // The box where the crop's labelled box lands (the same arithmetic as draw_person).
    const cv::Rect box = boxes_[static_cast<std::size_t>(p.index)];
    const double side = kFaceSize * p.px_per_m;
    const double s = side / box.width;
    const double x0 = p.u - (box.x + box.width / 2.0) * s, y0 = p.v - (box.y + box.height / 2.0) * s;
    const double bx = x0 + box.x * s, by = y0 + box.y * s, bw = box.width * s, bh = box.height * s;
    const double cx0 = std::max(0.0, bx), cy0 = std::max(0.0, by);
    const double cx1 = std::min<double>(camera_.width(), bx + bw), cy1 = std::min<double>(camera_.height(), by + bh);
    face.x = cx0;
    face.y = cy0;
    face.w = std::max(0.0, cx1 - cx0);
    face.h = std::max(0.0, cy1 - cy0);
    face.covered.assign(scene_.visuals.occluders.size(), 0.0);  // measured as each is drawn
    f.target_in_view = f.target_in_view || face.target;
    f.faces.push_back(face);
  }
  std::sort(f.faces.begin(), f.faces.end(), [](const RenderedFace& a, const RenderedFace& b) { return a.id < b.id; });
  return f;
}

void HeadCameraRenderer::update_view(double pan_deg) {
  if (view_pan_ && *view_pan_ == pan_deg) return;
  view_pan_ = pan_deg;
  const int W = camera_.width(), H = camera_.height();
  // Each pixel's direction in the body frame (head-frame azimuth + pan), from the camera model.
  cv::Mat az(H, W, CV_32F), el(H, W, CV_32F);
  if (camera_.distortion() == LensDistortion::kNone) {
    // A pinhole: the ray of (u, v) is (x_n, 1, −y_n) in the head frame, so the azimuth depends on
    // u alone; the normalized coordinates come from the model once per column and row.
    std::vector<double> xn(static_cast<std::size_t>(W)), yn(static_cast<std::size_t>(H));
    for (int u = 0; u < W; ++u) xn[static_cast<std::size_t>(u)] = camera_.normalized_of({static_cast<double>(u), camera_.cy()})[0];
    for (int v = 0; v < H; ++v) yn[static_cast<std::size_t>(v)] = camera_.normalized_of({camera_.cx(), static_cast<double>(v)})[1];
    for (int v = 0; v < H; ++v) {
      float* a = az.ptr<float>(v);
      float* e = el.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        const double x = xn[static_cast<std::size_t>(u)], y = yn[static_cast<std::size_t>(v)];
        a[u] = static_cast<float>(std::atan2(1.0, x) / kDeg + pan_deg);
        e[u] = static_cast<float>(std::atan2(-y, std::hypot(x, 1.0)) / kDeg);
      }
    }
  } else {
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const ViewDirection d = camera_.direction_of({static_cast<double>(u), static_cast<double>(v)});
        az.at<float>(v, u) = static_cast<float>(d.azimuth_deg + pan_deg);
        el.at<float>(v, u) = static_cast<float>(d.elevation_deg);
      }
  }
  // The background: the photo on a cylinder around the head, its centre column at the background's
  // azimuth, square pixels (span_deg / cols degrees each), mirrored copies beyond its edges.
  const BackgroundSpec& bg = scene_.visuals.background;
  const cv::Mat& photo = load_background(bg.file.empty() ? bg.image : bg.file.string());
  const double ppd = photo.cols / bg.span_deg;
  auto mirror = [](double x, int n) {
    const double period = 2.0 * n;
    double m = std::fmod(x, period);
    if (m < 0) m += period;
    return static_cast<float>(m < n ? m : period - m - 1e-3);
  };
  cv::Mat mx(H, W, CV_32F), my(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double col = photo.cols / 2.0 + wrap_deg(bg.azimuth_deg - az.at<float>(v, u)) * ppd;
      const double row = photo.rows / 2.0 - el.at<float>(v, u) * ppd;
      mx.at<float>(v, u) = mirror(col, photo.cols);
      my.at<float>(v, u) = mirror(row, photo.rows);
    }
  cv::remap(photo, background_, mx, my, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  // The window: its view (outside, brighter than anything in the room) saturates the sensor.
  const LightingSpec& l = scene_.visuals.lighting;
  if (l.window)
    for (int v = 0; v < H; ++v) {
      cv::Vec3b* b = background_.ptr<cv::Vec3b>(v);
      for (int u = 0; u < W; ++u)
        if (in_window(l, az.at<float>(v, u), el.at<float>(v, u)))
          for (int c = 0; c < 3; ++c) b[u][c] = cv::saturate_cast<uchar>(150 + b[u][c] * 0.6);
    }
  light_ = illumination_map(l, az);
  if (l.window) {
    // The window itself is far brighter than the room's light on it.
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u)
        if (in_window(l, az.at<float>(v, u), el.at<float>(v, u))) light_.at<cv::Vec3f>(v, u) *= 2.5f;
  }
}

void HeadCameraRenderer::draw_person(cv::Mat& img, const Placed& p) const {
  const auto i = static_cast<std::size_t>(p.index);
  const ResolvedAppearance& look = looks_[i];
  const double s_m = p.px_per_m;
  const cv::Scalar clothing(look.clothing[2], look.clothing[1], look.clothing[0]);
  const cv::Scalar darker = clothing * 0.75;
  const auto& tone = kSkinTones[static_cast<std::size_t>(look.skin_tone)];
  const cv::Scalar skin(tone[2] * 0.85, tone[1] * 0.85, tone[0] * 0.85);
  const cv::Scalar trousers(50, 45, 40);
  // Heights below the face centre, metres; the body stands on the floor.
  const double face_z = p.anchor.z;
  auto pt = [&](double dx_m, double z_m) {
    return cv::Point(static_cast<int>(std::lround((p.u + dx_m * s_m) * 16)),
                     static_cast<int>(std::lround((p.v + (face_z - z_m) * s_m) * 16)));
  };
  auto quad = [&](double xl0, double xr0, double z0, double xl1, double xr1, double z1, const cv::Scalar& colour) {
    const cv::Point q[4] = {pt(xl0, z0), pt(xr0, z0), pt(xr1, z1), pt(xl1, z1)};
    cv::fillConvexPoly(img, q, 4, colour, cv::LINE_AA, 4);
  };
  const double shoulder = face_z - 0.17, waist = face_z - 0.72, floor_z = std::max(0.0, face_z - look.height_m + 0.12);
  quad(-0.05, 0.05, face_z - 0.06, -0.05, 0.05, shoulder + 0.02, skin);  // neck
  quad(-0.15, -0.01, waist, -0.13, -0.03, floor_z, trousers);            // legs
  quad(0.01, 0.15, waist, 0.03, 0.13, floor_z, trousers);
  quad(-0.25, -0.19, shoulder - 0.02, -0.25, -0.19, waist - 0.03, darker);  // arms
  quad(0.19, 0.25, shoulder - 0.02, 0.19, 0.25, waist - 0.03, darker);
  quad(-0.21, 0.21, shoulder, -0.17, 0.17, waist, clothing);  // torso
  // The face crop, scaled so that its labelled box is kFaceSize wide, its centre on the projection.
  const cv::Mat& crop = faces_[i];
  const cv::Rect box = boxes_[i];
  const double side = kFaceSize * s_m;
  const double s = side / box.width;
  const double x0 = p.u - (box.x + box.width / 2.0) * s, y0 = p.v - (box.y + box.height / 2.0) * s;
  const int ix0 = static_cast<int>(std::floor(x0)), iy0 = static_cast<int>(std::floor(y0));
  const int iw = static_cast<int>(std::ceil(x0 + crop.cols * s)) - ix0 + 1, ih = static_cast<int>(std::ceil(y0 + crop.rows * s)) - iy0 + 1;
  const cv::Rect roi = cv::Rect(ix0, iy0, iw, ih) & cv::Rect(0, 0, img.cols, img.rows);
  if (roi.empty()) return;
  // Sub-pixel placement: crop pixel (c, r) lands at (x0 + c·s, y0 + r·s).
  const cv::Matx23d warp(s, 0, x0 - roi.x, 0, s, y0 - roi.y);
  cv::Mat face, alpha;
  cv::warpAffine(crop, face, warp, roi.size(), cv::INTER_AREA, cv::BORDER_REPLICATE);
  cv::warpAffine(alphas_[i], alpha, warp, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat dst = img(roi);
  for (int r = 0; r < roi.height; ++r) {
    const float* a = alpha.ptr<float>(r);
    const cv::Vec3b* f = face.ptr<cv::Vec3b>(r);
    cv::Vec3b* d = dst.ptr<cv::Vec3b>(r);
    for (int c = 0; c < roi.width; ++c)
      if (a[c] > 0.002f)
        for (int k = 0; k < 3; ++k) d[c][k] = cv::saturate_cast<uchar>(a[c] * f[c][k] + (1 - a[c]) * d[c][k]);
  }
}

void HeadCameraRenderer::draw_clutter(cv::Mat& img, const Placed& p) const {
  const auto i = static_cast<std::size_t>(p.index);
  const ClutterObject& o = clutter_[i];
  const double w = o.width * p.px_per_m, h = o.height * p.px_per_m;
  const cv::Rect rect(static_cast<int>(std::lround(p.u - w / 2)), static_cast<int>(std::lround(p.v - h)),
                      std::max(1, static_cast<int>(std::lround(w))), std::max(1, static_cast<int>(std::lround(h))));
  const cv::Rect roi = rect & cv::Rect(0, 0, img.cols, img.rows);
  if (roi.empty()) return;
  cv::Mat tex;
  cv::resize(clutter_textures_[i], tex, rect.size(), 0, 0, cv::INTER_AREA);
  const cv::Mat src = tex(cv::Rect(roi.x - rect.x, roi.y - rect.y, roi.width, roi.height));
  if (o.shape == ClutterShape::kBox) {
    src.copyTo(img(roi));
    cv::rectangle(img, rect, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  } else {
    cv::Mat mask(rect.size(), CV_8U, cv::Scalar(0));
    cv::ellipse(mask, cv::Point(rect.width / 2, rect.height / 2), cv::Size(rect.width / 2, rect.height / 2), 0, 0, 360, cv::Scalar(255),
                cv::FILLED, cv::LINE_AA);
    src.copyTo(img(roi), mask(cv::Rect(roi.x - rect.x, roi.y - rect.y, roi.width, roi.height)));
  }
}

void HeadCameraRenderer::draw_occluder(cv::Mat& img, const Placed& p, RenderedFace& face) const {
  const Person& person = scene_.people[static_cast<std::size_t>(p.index)];
  for (std::size_t k = 0; k < scene_.visuals.occluders.size(); ++k) {
    const OccluderSpec& o = scene_.visuals.occluders[k];
    if (o.person != person.name) continue;
    // The unclipped face box, and the part of it the occluder covers (it reaches beyond the box on
    // the far sides, so only `fraction` of the box is hidden).
    const double side = kFaceSize * p.px_per_m;
    const double bx = p.u - side / 2, by = p.v - side / 2;
    double x0 = bx - side * 0.3, x1 = bx + side * 1.3, y0 = by - side * 0.3, y1 = by + side * 1.3;
    switch (o.side) {
      case OccluderSide::kLeft:
        x1 = bx + o.fraction * side;
        break;
      case OccluderSide::kRight:
        x0 = bx + (1 - o.fraction) * side;
        break;
      case OccluderSide::kTop:
        y1 = by + o.fraction * side;
        break;
      case OccluderSide::kBottom:
        y0 = by + (1 - o.fraction) * side;
        break;
    }
    const cv::Rect rect(static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y0)), static_cast<int>(std::lround(x1 - x0)),
                        static_cast<int>(std::lround(y1 - y0)));
    const cv::Rect roi = rect & cv::Rect(0, 0, img.cols, img.rows);
    if (roi.empty() || rect.width < 1 || rect.height < 1) continue;
    cv::Mat tex;
    cv::resize(occluder_textures_[k], tex, rect.size(), 0, 0, cv::INTER_AREA);
    tex(cv::Rect(roi.x - rect.x, roi.y - rect.y, roi.width, roi.height)).copyTo(img(roi));
    // What it really covers of the box in the frame, in whole pixels.
    const cv::Rect box(static_cast<int>(std::lround(face.x)), static_cast<int>(std::lround(face.y)), static_cast<int>(std::lround(face.w)),
                       static_cast<int>(std::lround(face.h)));
    const double area = static_cast<double>(box.area());
    face.covered[k] = area > 0 ? static_cast<double>((box & roi).area()) / area : 0.0;
  }
}

HeadFrame HeadCameraRenderer::render(std::int64_t k, double pan_deg) {
  update_view(pan_deg);
  HeadFrame f = geometry(k, pan_deg);
  cv::Mat img = background_.clone();
  const double t = ns_to_seconds(frame_time(k));
  for (const auto& p : place(t, pan_deg)) {
    if (p.kind == Placed::kClutter) {
      draw_clutter(img, p);
      continue;
    }
    draw_person(img, p);
    for (auto& face : f.faces)
      if (face.id == p.index + 1) draw_occluder(img, p, face);
  }
  cv::RNG rng(derive_seed(seed_, fmt::format("camera/noise/{}", k)));
  expose(img, light_, scene_.visuals.lighting, rng, work_, f.bgr);
  // Saturated pixels: any channel at 255.
  cv::Mat maxc;
  cv::Mat ch[3];
  cv::split(f.bgr, ch);
  cv::max(ch[0], ch[1], maxc);
  cv::max(maxc, ch[2], maxc);
  f.saturated = static_cast<double>(cv::countNonZero(maxc == 255)) / static_cast<double>(maxc.total());
  return f;
}

}  // namespace percept::scene
