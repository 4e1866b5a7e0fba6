// foot_point on a silhouette drawn through the camera model: a person of known floor position,
// body parts as horizontal discs at their heights, seen by a ceiling fish-eye near the image edge.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "percept/camera/camera_model.hpp"
#include "percept/harness.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/tracks.hpp"

namespace percept::testing {
namespace {

[[maybe_unused]] const int kPluginPath = setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);

using ::testing::HasSubstr;

CameraModel ceiling_fisheye() {
  CameraModel c = CameraModel::from_intrinsics(640, 480, 215, 215, 319.5, 239.5, CameraMounting::kCeiling);
  c.with_distortion(LensDistortion::kFisheye, {0, 0, 0, 0}).with_ceiling_mounting(2.9, {3.0, 2.5});
  return c;
}

std::filesystem::path saved(const CameraModel& c) {
  auto path = std::filesystem::temp_directory_path() / ("percept_foot_point_" + std::to_string(::getpid()) + ".yaml");
  c.save(path);
  return path;
}

// The silhouette of a person `height` m tall standing at `feet`: feet, legs, hips, shoulders and head
// as discs at their heights, each projected point by point.
cv::Mat silhouette(const CameraModel& c, FloorPoint feet, double height) {
  cv::Mat mask(c.height(), c.width(), CV_8U, cv::Scalar(0));
  const std::vector<std::pair<double, double>> parts = {{0.05, 0.12}, {0.5, 0.12}, {0.9, 0.15}, {height - 0.3, 0.2}, {height - 0.1, 0.1}};
  for (const auto& [h, r] : parts) {
    std::vector<cv::Point> outline;
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * std::numbers::pi * k / 24;
      const PixelPoint p = c.pixel_of_floor({feet.x + r * std::cos(a), feet.y + r * std::sin(a)}, h);
      outline.emplace_back(static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v)));
    }
    cv::fillConvexPoly(mask, outline, cv::Scalar(255));
  }
  return mask;
}

// A 1.5 m person 2.2 m from the nadir: their silhouette's centroid, mapped to the floor at a standing
// adult's 1.4 m, is more than the 0.3 m gate away; their feet are not.
TEST(FootPointNode, AShortPersonNearTheImageEdgeIsPlacedAtTheirFeet) {
  const CameraModel camera = ceiling_fisheye();
  const FloorPoint truth{5.2, 2.9};
  const cv::Mat mask = silhouette(camera, truth, 1.5);
  const cv::Moments m = cv::moments(mask, true);
  const PixelPoint centroid{m.m10 / m.m00, m.m01 / m.m00};
  const FloorPoint at_shoulders = camera.floor_of(centroid, 1.4);
  ASSERT_GT(std::hypot(at_shoulders.x - truth.x, at_shoulders.y - truth.y), 0.3) << "the case this node is for";

  NodeHarness h("foot_point", {{"camera", saved(camera).string()}});
  h.feed("tracks", 0,
         Tracks{{Track{1, Box{centroid.u - 20, centroid.v - 20, 40, 40}, 0.8, FloorPosition{at_shoulders.x, at_shoulders.y}}}});
  h.feed("foreground", 0, Image{ReadOnlyMat(mask.clone()), 0, "foreground"});
  h.run();
  const auto out = h.values<Tracks>("tracks").at(0);
  ASSERT_EQ(out.items.size(), 1u);
  ASSERT_TRUE(out.items[0].floor);
  // The feet disc's inner edge is 0.12 m nearer the nadir than its centre.
  EXPECT_LT(std::hypot(out.items[0].floor->x - truth.x, out.items[0].floor->y - truth.y), 0.15);
  EXPECT_EQ(out.items[0].id, 1);
  EXPECT_DOUBLE_EQ(out.items[0].confidence, 0.8);
}

TEST(FootPointNode, AMaskOfAnotherSizeThanTheCameraIsAnErrorNamingBothSizes) {
  NodeHarness h("foot_point", {{"camera", saved(ceiling_fisheye()).string()}});
  h.feed("tracks", 0, Tracks{{Track{1, Box{10, 10, 40, 40}, 0.8}}});
  h.feed("foreground", 0, Image{ReadOnlyMat(cv::Mat(240, 320, CV_8U, cv::Scalar(0))), 0, "foreground"});
  try {
    h.run();
    FAIL() << "a 320x240 mask for a 640x480 camera was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("8-bit mask of the camera's 640x480 image, got 320x240"));
  }
}

}  // namespace
}  // namespace percept::testing
