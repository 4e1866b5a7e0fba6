// template_cue and its TopViewTemplate on a fish-eye ceiling view drawn here: the robot's top (a light
// disc with a red wedge, the shipped config/ksera/robot_top.png) painted at a known pose on a textured
// floor by projecting its outline through the camera, independently of the template's own sampling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "percept/harness.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/pose.hpp"
#include "pipeline_runner.hpp"
#include "synthetic_ceiling.hpp"
#include "tracking/top_view_template.hpp"

namespace percept::testing {
namespace {

[[maybe_unused]] const int kPluginPath = setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);

using ::testing::HasSubstr;
using namespace percept::tracking;

const std::filesystem::path kTemplate = std::filesystem::path(PERCEPT_SOURCE_DIR) / "config/ksera/robot_top.png";
constexpr double kTop = 0.58, kRadius = 0.2;

// The KSERA data set's lens: an equidistant fish-eye 2.8 m up over the room's middle.
CameraModel ceiling_camera() {
  return CameraModel::from_intrinsics(640, 480, 204.219, 204.219, 319.5, 239.5, CameraMounting::kCeiling)
      .with_distortion(LensDistortion::kFisheye, {0, 0, 0, 0})
      .with_ceiling_mounting(2.8, {3.0, 2.3});
}

struct FloorPose {
  double x, y, heading;
};

std::vector<cv::Point> projected(const CameraModel& camera, const std::vector<std::array<double, 2>>& floor_points) {
  std::vector<cv::Point> out;
  for (const auto& f : floor_points) {
    const PixelPoint p = camera.pixel_of_floor({f[0], f[1]}, kTop);
    out.emplace_back(static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v)));
  }
  return out;
}

// The robot's top painted at `pose` (floor metres, floor heading) on the synthetic boards.
cv::Mat robot_frame(const CameraModel& camera, FloorPose pose) {
  SyntheticCeiling boards;
  boards.width = 640;
  boards.height = 480;
  boards.scale = 2;
  cv::Mat img = boards.floor();
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  auto at = [&](double ahead, double left) { return std::array<double, 2>{pose.x + ahead * c - left * s, pose.y + ahead * s + left * c}; };
  std::vector<std::array<double, 2>> disc;
  for (int k = 0; k < 72; ++k)
    disc.push_back(at(kRadius * std::cos(k * std::numbers::pi / 36), kRadius * std::sin(k * std::numbers::pi / 36)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{projected(camera, disc)}, cv::Scalar(222, 220, 218), cv::LINE_AA);
  const std::vector<std::array<double, 2>> wedge{at(0.9 * kRadius, 0), at(-0.4 * kRadius, 0.5 * kRadius),
                                                 at(-0.4 * kRadius, -0.5 * kRadius)};
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{projected(camera, wedge)}, cv::Scalar(30, 40, 225), cv::LINE_AA);
  return img;
}

TopViewTemplate shipped_template() { return TopViewTemplate(cv::imread(kTemplate.string(), cv::IMREAD_UNCHANGED), 0.5, 4); }

PixelPoint top_pixel(const CameraModel& camera, FloorPose pose) { return camera.pixel_of_floor({pose.x, pose.y}, kTop); }

TEST(TopViewTemplate, ScoresTheRobotAtItsPoseAboveTheSamePoseTurnedOrShifted) {
  const CameraModel camera = ceiling_camera();
  const TopViewTemplate robot = shipped_template();
  // Near the nadir and near the room's edge, where the fish-eye shrinks and squashes the disc.
  for (const FloorPose pose : {FloorPose{3.4, 2.0, 0.7}, FloorPose{1.0, 0.9, -2.2}}) {
    const cv::Mat frame = robot_frame(camera, pose);
    const PixelPoint p = top_pixel(camera, pose);
    const double at_pose = robot.score(frame, camera, kTop, p.u, p.v, pose.heading);
    EXPECT_GT(at_pose, 0.8) << "at (" << pose.x << ", " << pose.y << ")";
    EXPECT_LT(robot.score(frame, camera, kTop, p.u, p.v, pose.heading + std::numbers::pi / 2), at_pose - 0.1) << "turned by 90 degrees";
    EXPECT_LT(robot.score(frame, camera, kTop, p.u, p.v, pose.heading + std::numbers::pi), at_pose - 0.1) << "turned around";
    EXPECT_LT(robot.score(frame, camera, kTop, p.u + 12, p.v, pose.heading), 0.5) << "12 px aside";
    EXPECT_LT(robot.score(frame, camera, kTop, 600, 40, pose.heading), 0.5) << "on the floor";
  }
}

// The seed's night: the lamps at a tenth. A normalized correlation ignores the light's level.
TEST(TopViewTemplate, TheScoreAtATenthOfTheLightStaysWithinAFewHundredths) {
  const CameraModel camera = ceiling_camera();
  const TopViewTemplate robot = shipped_template();
  const FloorPose pose{2.4, 1.6, 1.9};
  const cv::Mat day = robot_frame(camera, pose);
  cv::Mat night;
  day.convertTo(night, -1, 0.1);
  const PixelPoint p = top_pixel(camera, pose);
  EXPECT_NEAR(robot.score(night, camera, kTop, p.u, p.v, pose.heading), robot.score(day, camera, kTop, p.u, p.v, pose.heading), 0.05);
}

TEST(TopViewTemplate, TheSearchFindsTheRobotsPositionAndHeadingFirst) {
  const CameraModel camera = ceiling_camera();
  const TopViewTemplate robot = shipped_template();
  const FloorPose pose{4.1, 3.0, -0.9};
  const PixelPoint p = top_pixel(camera, pose);
  const auto found = robot.search(robot_frame(camera, pose), camera, {.plane_height_m = kTop});
  ASSERT_FALSE(found.empty());
  EXPECT_LT(std::hypot(found[0].x - p.u, found[0].y - p.v), 5.0);
  EXPECT_LT(std::abs(std::remainder(found[0].heading - pose.heading, 2 * std::numbers::pi)), 0.6) << "within the 30-degree grid";
}

TEST(TopViewTemplate, ATemplateWithNothingOpaqueOrOneFlatColourIsRejected) {
  EXPECT_THROW(TopViewTemplate(cv::Mat(16, 16, CV_8UC4, cv::Scalar(200, 200, 200, 0)), 0.5, 2), std::invalid_argument);
  EXPECT_THROW(TopViewTemplate(cv::Mat(16, 16, CV_8UC3, cv::Scalar(200, 200, 200)), 0.5, 2), std::invalid_argument);
}

// The node: the particle on the robot scores, the others do not, and the search reports the robot.
TEST(TemplateCueNode, TheParticleOnTheRobotScoresAndTheSearchReportsIt) {
  const CameraModel camera = ceiling_camera();
  const auto dir = fresh_temp_dir("template_cue");
  camera.save(dir / "ceiling.yaml");
  const FloorPose pose{2.0, 3.1, 2.5};
  const PixelPoint p = top_pixel(camera, pose);
  NodeHarness h("template_cue", {{"template", kTemplate.string()},
                                 {"template_width", "0.5"},
                                 {"camera", (dir / "ceiling.yaml").string()},
                                 {"rise", "1"},
                                 {"search_every", "1"}});
  h.feed("image", 0, Image{ReadOnlyMat(robot_frame(camera, pose)), 0, "ceiling"});
  ParticleSet particles;
  particles.particles = {{p.u, p.v, pose.heading, 1.0 / 3}, {p.u + 40, p.v, pose.heading, 1.0 / 3}, {500, 400, pose.heading, 1.0 / 3}};
  h.feed("particles", 0, particles);
  h.run();
  const auto scores = h.values<ParticleSet>("scores").at(0);
  EXPECT_GT(scores.particles[0].weight, 0.8);
  EXPECT_LT(scores.particles[1].weight, 0.3);
  EXPECT_LT(scores.particles[2].weight, 0.3);
  const auto detections = h.values<ParticleSet>("detections").at(0);
  ASSERT_FALSE(detections.particles.empty());
  EXPECT_LT(std::hypot(detections.particles[0].x - p.u, detections.particles[0].y - p.v), 5.0);
}

TEST(TemplateCueNode, AFileThatIsNotAnImageIsAnErrorNamingTheParameterAndTheFile) {
  const auto dir = fresh_temp_dir("template_cue");
  ceiling_camera().save(dir / "ceiling.yaml");
  const auto not_image = dir / "robot.png";
  std::ofstream(not_image) << "not a picture";
  NodeHarness h("template_cue", {{"template", not_image.string()}, {"template_width", "0.5"}, {"camera", (dir / "ceiling.yaml").string()}});
  try {
    h.run();
    FAIL() << "a text file was accepted as the template";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter 'template'"));
    EXPECT_THAT(e.what(), HasSubstr("robot.png"));
    EXPECT_THAT(e.what(), HasSubstr("not an image"));
  }
}

}  // namespace
}  // namespace percept::testing
