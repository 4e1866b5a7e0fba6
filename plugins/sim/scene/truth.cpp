#include "scene/truth.hpp"

#include <optional>

#include "acoustics/renderer.hpp"
#include "scene/head_camera.hpp"

namespace percept::scene {

std::vector<TruthSample> truth_rows(const Scene& scene, const Simulation& sim) {
  const Person* target = scene.target();
  std::vector<double> times;
  std::vector<Vec3> points;
  if (target != nullptr)
    for (const auto& w : target->trajectory) {
      times.push_back(w.t);
      points.push_back(w.position);
    }
  std::optional<acoustics::Trajectory> path;
  if (!points.empty()) path.emplace(times, points);
  const double pan = scene.head.pan_deg;
  // With a camera: one row per video frame, and whether the target's face centre is in the image.
  std::optional<CameraModel> camera;
  if (scene.visuals.camera) camera = HeadCameraRenderer::camera_model(*scene.visuals.camera);
  const double fps = scene.visuals.camera ? scene.visuals.camera->fps : kTruthRate;
  const auto whole = static_cast<std::int64_t>(fps);
  std::vector<TruthSample> rows;
  const auto end = static_cast<Timestamp>(std::llround(sim.duration * 1e9));
  for (std::int64_t k = 0;; ++k) {
    // k/fps s exactly, rounded to the nanosecond (in integers for whole rates).
    const Timestamp t = static_cast<double>(whole) == fps ? (k * kNanosPerSecond * 2 + whole) / (2 * whole)
                                                          : static_cast<Timestamp>(std::llround(static_cast<double>(k) * 1e9 / fps));
    if (t >= end) break;
    const double seconds = ns_to_seconds(t);
    TruthSample s;
    s.t = t;
    s.row.head_pan_deg = pan;
    s.row.speaking = false;
    if (path) {
      const Vec3 v = scene.head.to_head(path->at(seconds));
      s.row.speaker_azimuth_head_deg = azimuth_deg(v);
      s.row.speaker_elevation_head_deg = elevation_deg(v);
      s.row.speaker_azimuth_body_deg = wrap_deg(*s.row.speaker_azimuth_head_deg + pan);
      for (const auto& i : sim.speaking) s.row.speaking = *s.row.speaking || (seconds >= i.begin && seconds < i.end);
      if (camera) {
        Vec3 face = path->at(seconds);
        face.z += kFaceAbove;
        const auto px = project_to_head_camera(*camera, scene.head, face);
        s.row.in_view = px && camera->contains({px->x, px->y});
      }
    }
    rows.push_back(s);
  }
  return rows;
}

}  // namespace percept::scene
