#include "scene/ceiling_video.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "scene/robot_motion.hpp"

namespace percept::scene {

namespace fs = std::filesystem;

namespace {

std::string num(double v, double scale) {
  const double r = std::round(v * scale) / scale;
  return fmt::format("{}", r == 0 ? 0.0 : r);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
}

}  // namespace

std::string gt_rows(std::int64_t k, const std::vector<CeilingObject>& objects) {
  std::string out;
  for (const auto& o : objects)
    out += fmt::format("{},{},{},{},{},{},1,{},{},0\n", k + 1, o.id, o.left, o.top, o.width, o.height, num(o.x, 1e4), num(o.y, 1e4));
  return out;
}

CeilingVideoReport write_ceiling_video(const Scene& scene, std::uint64_t seed, double duration, const fs::path& dir) {
  CeilingCameraRenderer renderer(scene, seed);
  const CameraModel& cam = renderer.camera();
  cam.save(dir / "ceiling_camera.yaml");
  CeilingVideoReport report;
  report.fps = renderer.fps();
  report.width = cam.width();
  report.height = cam.height();
  report.frames = renderer.frame_count(duration);
  report.looks = renderer.looks();
  const fs::path video = dir / "ceiling.avi";
  cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), report.fps,
                         cv::Size(cam.width(), cam.height()), true);
  if (!writer.isOpened())
    throw std::runtime_error(fmt::format("cannot write '{}' (OpenCV's FFMPEG MJPG writer did not open)", video.string()));
  const auto& robot = renderer.robot();
  std::string gt, poses = "t,u,v,heading\n", commands = "t,speed,turn_rate\n";
  std::vector<double> luminance(renderer.lightings().size(), 0.0);
  std::vector<std::int64_t> lit(renderer.lightings().size(), 0);
  double saturated = 0;
  std::int64_t target_frames = 0;
  std::optional<RobotState> last;
  cv::Mat grey;
  for (std::int64_t k = 0; k < report.frames; ++k) {
    const CeilingFrame f = renderer.render(k);
    writer.write(f.bgr);
    gt += gt_rows(k, f.objects);
    for (const auto& o : f.objects) target_frames += o.id == kTargetId ? 1 : 0;
    cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
    luminance[f.lighting] += cv::mean(grey)[0];
    ++lit[f.lighting];
    saturated += f.saturated;
    if (f.robot) {
      const double t = ns_to_seconds(renderer.frame_time(k));
      const auto p = renderer.image_pose(*f.robot);
      poses += fmt::format("{},{},{},{}\n", num(t, 1e9), num(p[0], 1e4), num(p[1], 1e4), num(p[2], 1e6));
      const RobotCommand c = command_at(robot->commands, t);
      commands += fmt::format("{},{},{}\n", num(t, 1e9), num(c.speed, 1e6), num(c.turn_rate, 1e6));
      if (last) report.robot_travelled_m += std::hypot(f.robot->x - last->x, f.robot->y - last->y);
      last = f.robot;
    }
  }
  writer.release();
  write_text(dir / "gt.txt", gt);
  if (robot) {
    write_text(dir / "robot_pose.csv", poses);
    write_text(dir / "robot_commands.csv", commands);
    report.robot_pixels_per_metre = cam.fx() / (cam.mounting_height_m() - robot->height);
  }
  const double n = std::max<double>(1, static_cast<double>(report.frames));
  double total = 0;
  for (std::size_t i = 0; i < luminance.size(); ++i) {
    total += luminance[i];
    report.luminance_by_lighting.push_back(lit[i] > 0 ? luminance[i] / static_cast<double>(lit[i]) : 0.0);
  }
  report.mean_luminance = total / n;
  report.saturated = saturated / n;
  report.target_visible = static_cast<double>(target_frames) / n;
  return report;
}

}  // namespace percept::scene
