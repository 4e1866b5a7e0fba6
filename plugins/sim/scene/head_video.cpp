#include "scene/head_video.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace percept::scene {

namespace fs = std::filesystem;

std::string faces_csv_rows(std::int64_t frame, const std::vector<RenderedFace>& faces) {
  std::string out;
  auto num = [](double v) { return fmt::format("{}", std::round(v * 100) / 100); };
  for (const auto& f : faces) out += fmt::format("{},{},{},{},{},{}\n", frame, f.id, num(f.x), num(f.y), num(f.w), num(f.h));
  return out;
}

VideoReport write_head_video(const Scene& scene, std::uint64_t seed, double duration, const fs::path& dir) {
  HeadCameraRenderer renderer(scene, seed);
  const CameraModel& cam = renderer.camera();
  cam.save(dir / "head_camera.yaml");
  VideoReport report;
  report.fps = renderer.fps();
  report.width = cam.width();
  report.height = cam.height();
  report.appearance = renderer.appearance();
  report.clutter = renderer.clutter();
  report.frames = renderer.frame_count(duration);
  const fs::path video = dir / "video.avi";
  cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), report.fps,
                         cv::Size(cam.width(), cam.height()), true);
  if (!writer.isOpened())
    throw std::runtime_error(fmt::format("cannot write '{}' (OpenCV's FFMPEG MJPG writer did not open)", video.string()));
  std::string faces = kFacesHeader;
  std::vector<double> occluded(scene.visuals.occluders.size(), 0.0);
  std::vector<int> occluded_frames(scene.visuals.occluders.size(), 0);
  double luminance = 0, saturated = 0;
  std::int64_t in_view = 0;
  cv::Mat grey;
  for (std::int64_t k = 0; k < report.frames; ++k) {
    const HeadFrame f = renderer.render(k, scene.head.pan_deg);
    writer.write(f.bgr);
    faces += faces_csv_rows(k, f.faces);
    cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
    luminance += cv::mean(grey)[0];
    saturated += f.saturated;
    in_view += f.target_in_view ? 1 : 0;
    for (std::size_t o = 0; o < scene.visuals.occluders.size(); ++o)
      for (const auto& face : f.faces)
        if (face.person == scene.visuals.occluders[o].person) {
          occluded[o] += face.covered.at(o);
          ++occluded_frames[o];
        }
  }
  writer.release();
  std::ofstream out(dir / "faces.csv", std::ios::binary | std::ios::trunc);
  out << faces;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", (dir / "faces.csv").string()));
  const double n = std::max<double>(1, static_cast<double>(report.frames));
  report.mean_luminance = luminance / n;
  report.saturated = saturated / n;
  report.target_in_view = static_cast<double>(in_view) / n;
  for (std::size_t o = 0; o < occluded.size(); ++o) report.occluded.push_back(occluded_frames[o] ? occluded[o] / occluded_frames[o] : 0.0);
  return report;
}

}  // namespace percept::scene
