// A synthetic ceiling view with known answers for the KSERA localization tests (and bench/): a
// textured floor, a "person" (a blue ellipse with a dark head) moving on a known ellipse, and a
// "robot" (a light grey disc with a red heading wedge and a dark rim) driven by a known velocity
// schedule through conventions.md's motion update, in pixels. Each frame gets sensor noise.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <string>
#include <vector>

#include "percept/camera/camera_model.hpp"

namespace percept::testing {

struct SyntheticPose {
  double u = 0, v = 0, heading = 0;
};

struct SyntheticCeiling {
  int width = 320, height = 240;
  double fps = 15;
  int frames = 90;
  std::uint64_t seed = 7;
  double scale = 1.0;  // geometry in units of a 320x240 view (2 for 640x480)
  bool with_robot = true;
  double person_period = 8;  // s per lap of the person's ellipse
  double person_phase = 0;   // rad, where on the ellipse the person starts
  SyntheticPose robot_start{70, 190, 0.6};
  double robot_speed = 22;     // px/s (of a 320x240 view)
  double robot_turn = 0.15;    // rad/s
  double robot_start_t = 0.0;  // s: the robot stands still before

  // A ceiling pinhole 2.9 m over the floor, 100 px of focal length per 320 px of width. The robot's
  // 10-px top (per 320 px) is then 0.232 m across at its 0.58 m, so the shipped robot template, 0.5 m
  // wide for a 0.2 m top, is given as `kRobotTemplateWidth` for it.
  static constexpr double kRobotTemplateWidth = 0.58;
  CameraModel pinhole() const {
    return CameraModel::from_intrinsics(width, height, 100 * scale, 100 * scale, width / 2.0, height / 2.0, CameraMounting::kCeiling)
        .with_ceiling_mounting(2.9, {0, 0});
  }

  SyntheticPose person_at(double t) const {
    const double a = person_phase + 2 * std::numbers::pi * t / person_period;
    return {scale * (170 + 95 * std::cos(a)), scale * (110 + 65 * std::sin(a)), 0};
  }
  // Command in force at t (pixels/s of this view's scale).
  std::pair<double, double> command_at(double t) const {
    return t < robot_start_t ? std::pair{0.0, 0.0} : std::pair{robot_speed * scale, robot_turn};
  }
  std::vector<SyntheticPose> robot_path() const {
    std::vector<SyntheticPose> out;
    SyntheticPose p{robot_start.u * scale, robot_start.v * scale, robot_start.heading};
    for (int k = 0; k < frames; ++k) {
      out.push_back(p);
      const auto [s, w] = command_at(k / fps);
      p.u += s * std::cos(p.heading) / fps;
      p.v -= s * std::sin(p.heading) / fps;
      p.heading += w / fps;
    }
    return out;
  }

  cv::Mat floor() const {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> shade(95, 165);
    cv::Mat img(height, width, CV_8UC3);
    const int tile = static_cast<int>(20 * scale);
    for (int r = 0; r < height; r += tile)
      for (int c = 0; c < width; c += tile) {
        const int g = shade(rng);
        cv::rectangle(img, cv::Rect(c, r, tile, tile), cv::Scalar(g - 12, g, g + 10), cv::FILLED);  // beige-grey boards
        cv::line(img, {c, r}, {c + tile, r}, cv::Scalar(60, 65, 70), 1);
      }
    return img;
  }

  cv::Mat render(int k, const cv::Mat& floor_img, const std::vector<SyntheticPose>& robot) const {
    cv::Mat img = floor_img.clone();
    const SyntheticPose p = person_at(k / fps);
    const double along_deg =
        (person_phase + 2 * std::numbers::pi * k / fps / person_period) * 180 / std::numbers::pi;  // shoulders across the path
    cv::ellipse(img, cv::Point2d(p.u, p.v), cv::Size2d(10 * scale, 16 * scale), along_deg, 0, 360, cv::Scalar(150, 70, 40), cv::FILLED,
                cv::LINE_AA);
    cv::circle(img, cv::Point2d(p.u, p.v), static_cast<int>(6 * scale), cv::Scalar(35, 45, 70), cv::FILLED, cv::LINE_AA);
    if (with_robot) {
      const SyntheticPose& r = robot[static_cast<std::size_t>(k)];
      cv::circle(img, cv::Point2d(r.u, r.v), static_cast<int>(12 * scale), cv::Scalar(70, 70, 75), cv::FILLED, cv::LINE_AA);
      cv::circle(img, cv::Point2d(r.u, r.v), static_cast<int>(10 * scale), cv::Scalar(218, 220, 222), cv::FILLED, cv::LINE_AA);
      const double c = std::cos(r.heading), s = -std::sin(r.heading);  // image v grows downwards
      const double R = 10 * scale;
      std::vector<cv::Point> wedge{cv::Point2d(r.u + 0.9 * R * c, r.v + 0.9 * R * s),
                                   cv::Point2d(r.u - 0.4 * R * c - 0.5 * R * s, r.v - 0.4 * R * s + 0.5 * R * c),
                                   cv::Point2d(r.u - 0.4 * R * c + 0.5 * R * s, r.v - 0.4 * R * s - 0.5 * R * c)};
      cv::fillConvexPoly(img, wedge, cv::Scalar(30, 40, 225), cv::LINE_AA);
    }
    cv::Mat noise(img.size(), CV_16SC3);
    cv::randn(noise, 0, 3);
    cv::Mat noisy;
    img.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(img, CV_8UC3);
    return img;
  }

  // Writes a recording folder as conventions.md names it: ceiling.avi (MJPG), gt.txt (person id 1,
  // robot id 100, boxes 32x32 of the 320x240 view), robot_commands.csv, robot_pose.csv.
  void write(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir);
    cv::theRNG().state = seed;
    cv::VideoWriter video((dir / "ceiling.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(width, height));
    const cv::Mat floor_img = floor();
    const auto robot = robot_path();
    std::ofstream gt(dir / "gt.txt"), commands(dir / "robot_commands.csv"), poses(dir / "robot_pose.csv");
    commands << "t,speed,turn_rate\n";
    poses << "t,u,v,heading\n";
    const double half = 16 * scale;
    for (int k = 0; k < frames; ++k) {
      video.write(render(k, floor_img, robot));
      const SyntheticPose p = person_at(k / fps);
      gt << k + 1 << ",1," << p.u - half << "," << p.v - half << "," << 2 * half << "," << 2 * half << ",1,-1,-1,-1\n";
      if (with_robot) {
        const SyntheticPose& r = robot[static_cast<std::size_t>(k)];
        gt << k + 1 << ",100," << r.u - half << "," << r.v - half << "," << 2 * half << "," << 2 * half << ",1,-1,-1,-1\n";
        const auto [s, w] = command_at(k / fps);
        commands << k / fps << "," << s << "," << w << "\n";
        poses << k / fps << "," << r.u << "," << r.v << "," << r.heading << "\n";
      }
    }
  }
};

}  // namespace percept::testing
