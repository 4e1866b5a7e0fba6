// foot_point on silhouettes drawn through the camera model: a person of known floor position, body
// parts as horizontal ellipses at their heights, seen by a ceiling fish-eye near the image edge.
// Seated people: test_ksera_seated.cpp, on the simulator's seated scene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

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

// The camera saved to this process's temporary file, which is removed at exit.
std::filesystem::path saved(const CameraModel& c) {
  struct RemovedAtExit {
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("percept_foot_point_" + std::to_string(::getpid()) + ".yaml");
    ~RemovedAtExit() {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  };
  static const RemovedAtExit file;
  c.save(file.path);
  return file.path;
}

// A body part: an ellipse `ahead` m in front of the person's floor point and `left` m to their left,
// `height` up, with half-axes `along` (the way they face) and `across`.
struct Part {
  double ahead, left, height, along, across;
};

// The silhouette of the parts of a person at `at` facing +x, each ellipse projected point by point.
cv::Mat silhouette(const CameraModel& c, FloorPoint at, const std::vector<Part>& parts) {
  cv::Mat mask(c.height(), c.width(), CV_8U, cv::Scalar(0));
  for (const Part& part : parts) {
    std::vector<cv::Point> outline;
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * std::numbers::pi * k / 24;
      const double ahead = part.ahead + part.along * std::cos(a), side = part.left + part.across * std::sin(a);
      const PixelPoint p = c.pixel_of_floor({at.x + ahead, at.y + side}, part.height);
      outline.emplace_back(static_cast<int>(std::lround(p.u)), static_cast<int>(std::lround(p.v)));
    }
    cv::fillConvexPoly(mask, outline, cv::Scalar(255));
  }
  return mask;
}

// Standing, `height` m tall: feet, legs, hips, arms at the sides, shoulders (0.46 m wide, 0.24 m
// deep) and head above one floor point.
std::vector<Part> standing(double height) {
  return {{0, 0.1, 0.05, 0.13, 0.05},
          {0, -0.1, 0.05, 0.13, 0.05},
          {0, 0.09, 0.5, 0.07, 0.07},
          {0, -0.09, 0.5, 0.07, 0.07},
          {0, 0, 0.9, 0.1, 0.17},
          {0, 0.22, height - 0.53, 0.12, 0.05},
          {0, -0.22, height - 0.53, 0.12, 0.05},
          {0, 0, height - 0.33, 0.12, 0.23},
          {0.02, 0, height - 0.12, 0.105, 0.085}};
}

Tracks track_at_centroid(const CameraModel& camera, const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  const PixelPoint centroid{m.m10 / m.m00, m.m01 / m.m00};
  const FloorPoint at_shoulders = camera.floor_of(centroid, 1.4);
  return Tracks{{Track{1, Box{centroid.u - 20, centroid.v - 20, 40, 40}, 0.8, FloorPosition{at_shoulders.x, at_shoulders.y}}}};
}

// foot_point's floor positions for masks given one a frame, each with a track on its centroid (one
// harness: one plugin load a test, for LeakSanitizer).
std::vector<FloorPosition> placed(const CameraModel& camera, const std::vector<cv::Mat>& masks,
                                  std::map<std::string, std::string> params = {}) {
  params["camera"] = saved(camera).string();
  NodeHarness h("foot_point", params);
  for (std::size_t k = 0; k < masks.size(); ++k) {
    const auto t = static_cast<Timestamp>(k) * 66'666'667;
    h.feed("tracks", t, track_at_centroid(camera, masks[k]));
    h.feed("foreground", t, Image{ReadOnlyMat(masks[k].clone()), t, "foreground"});
  }
  h.run();
  std::vector<FloorPosition> out;
  for (const Tracks& tracks : h.values<Tracks>("tracks")) {
    if (tracks.items.size() != 1 || !tracks.items[0].floor) throw std::runtime_error("foot_point gave no floor position");
    out.push_back(*tracks.items[0].floor);
  }
  return out;
}

// A 1.5 m person 2.2 m from the nadir: their silhouette's centroid, mapped to the floor at a standing
// adult's 1.4 m, is more than the 0.3 m gate away; their feet are not.
TEST(FootPointNode, AShortPersonNearTheImageEdgeIsPlacedAtTheirFeet) {
  const CameraModel camera = ceiling_fisheye();
  const FloorPoint truth{5.2, 2.9};
  const cv::Mat mask = silhouette(camera, truth, standing(1.5));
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

// Standing people, short and tall, anywhere off the nadir, are placed at their feet: the seated rule
// does not take them for seated.
TEST(FootPointNode, APersonStandingAnywhereOffTheNadirIsNotTakenForSeated) {
  const CameraModel camera = ceiling_fisheye();
  std::vector<cv::Mat> masks;
  std::vector<std::pair<double, FloorPoint>> people;
  for (const double height : {1.5, 1.9})
    for (const double x : {4.0, 4.6, 5.2}) {
      people.emplace_back(height, FloorPoint{x, 2.9});
      masks.push_back(silhouette(camera, people.back().second, standing(height)));
    }
  const std::vector<FloorPosition> placed_at = placed(camera, masks);
  ASSERT_EQ(placed_at.size(), people.size());
  for (std::size_t i = 0; i < people.size(); ++i) {
    const auto& [height, truth] = people[i];
    EXPECT_LT(std::hypot(placed_at[i].x - truth.x, placed_at[i].y - truth.y), 0.15) << height << " m tall at x = " << truth.x;
  }
}

// By night a walker's legs can be as dark as the floor: only the upper body is foreground, and its
// pixel nearest the nadir is a shoulder. Walking at 1 m/s, the track keeps its own floor position
// (the shoulders' centroid mapped at 1.4 m); believed, the "feet" lie far out.
std::vector<FloorPosition> upper_body_walker(std::map<std::string, std::string> params, std::vector<FloorPoint>& truths) {
  const CameraModel camera = ceiling_fisheye();
  std::vector<Part> upper;
  for (const Part& p : standing(1.7))
    if (p.height >= 1.0) upper.push_back(p);
  std::vector<cv::Mat> masks;
  for (int k = 0; k < 24; ++k) {
    truths.push_back({4.0 + k / 15.0, 2.9});
    masks.push_back(silhouette(camera, truths.back(), upper));
  }
  return placed(camera, masks, std::move(params));
}

TEST(FootPointNode, AWalkerWhoseLegsAreNotForegroundKeepsTheTracksOwnFloorPosition) {
  std::vector<FloorPoint> truths;
  const auto at = upper_body_walker({}, truths);
  ASSERT_EQ(at.size(), truths.size());
  for (std::size_t k = 8; k < at.size(); ++k)  // walking is known after half a second
    EXPECT_LT(std::hypot(at[k].x - truths[k].x, at[k].y - truths[k].y), 0.3) << "frame " << k;
}

TEST(FootPointNode, WithoutTheWalkingCheckAWalkersShoulderIsTakenForTheirFeet) {
  std::vector<FloorPoint> truths;
  const auto at = upper_body_walker({{"walking_speed", "0"}}, truths);
  ASSERT_EQ(at.size(), truths.size());
  int far = 0;
  for (std::size_t k = 8; k < at.size(); ++k) far += std::hypot(at[k].x - truths[k].x, at[k].y - truths[k].y) > 0.3;
  EXPECT_GT(far, 12) << "of 16 frames";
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
