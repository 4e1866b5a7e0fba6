// The camera model against the conventions' closed forms: θ = 90° + atan((cx − u)/fx) for a head
// camera, the floor under a straight-down ceiling camera, both lens models against OpenCV's own
// projection, and round trips through them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <opencv2/calib3d.hpp>

#include "percept/camera/camera_model.hpp"

namespace percept {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

class CameraModelFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("percept_camera_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string load_error(const std::string& text) {
    try {
      CameraModel::load(write("cam.yaml", text));
    } catch (const CameraModelError& e) {
      return e.what();
    }
    return "(loaded without error)";
  }
  fs::path dir_;
};

TEST(CameraModel, HeadCameraAzimuthFollowsTheConventionsFormula) {
  const auto cam = CameraModel::from_intrinsics(640, 480, 500, 500, 320, 240);
  for (double u : {0.0, 100.0, 320.0, 511.5, 639.0}) {
    const ViewDirection d = cam.direction_of({u, 240});
    EXPECT_NEAR(d.azimuth_deg, 90.0 + std::atan((320 - u) / 500) / kDeg, 1e-9) << "u = " << u;
    EXPECT_NEAR(d.elevation_deg, 0.0, 1e-9);
  }
  EXPECT_GT(cam.direction_of({0, 240}).azimuth_deg, 90.0) << "the left image edge is toward the robot's left (larger azimuth)";
  EXPECT_NEAR(cam.direction_of({320, 0}).elevation_deg, std::atan(240.0 / 500) / kDeg, 1e-9) << "the top row looks up";
}

TEST(CameraModel, HorizontalFieldOfViewGivesTheFocalLength) {
  const auto cam = CameraModel::from_horizontal_fov(640, 480, 60);
  EXPECT_NEAR(cam.fx(), 320 / std::tan(30 * kDeg), 1e-9);
  EXPECT_NEAR(cam.horizontal_fov_deg(), 60.0, 1e-9);
  const auto range = cam.azimuth_range_deg();
  EXPECT_NEAR(range[0], 60.0, 1e-9) << "the outer edge of the rightmost column";
  EXPECT_NEAR(range[1], 120.0, 1e-9) << "the outer edge of the leftmost column";
  // A camera turned to look behind the robot's left spans ±180°: the range runs on past 180°.
  auto behind = CameraModel::from_horizontal_fov(640, 480, 60);
  behind.with_head_mounting({0, 0, 0}, 90.0, 0.0);
  const auto back = behind.azimuth_range_deg();
  EXPECT_NEAR(back[0], 150.0, 1e-9);
  EXPECT_NEAR(back[1], 210.0, 1e-9);
}

TEST(CameraModel, PixelsAndDirectionsRoundTripWithMountingAndDistortion) {
  auto cam = CameraModel::from_intrinsics(640, 480, 480, 470, 315, 245);
  cam.with_head_mounting({0.01, 0.05, 0.1}, 7.0, -4.0)
      .with_distortion(LensDistortion::kRadialTangential, {-0.2, 0.05, 0.001, -0.0005, 0.0});
  for (double u = 10; u < 640; u += 90)
    for (double v = 10; v < 480; v += 90) {
      const ViewDirection d = cam.direction_of({u, v});
      const auto back = cam.pixel_of(d);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->u, u, 1e-6);
      EXPECT_NEAR(back->v, v, 1e-6);
    }
  // The mounting yaw turns the view like the pan does: the principal point looks 7° to the left.
  auto straight = CameraModel::from_intrinsics(640, 480, 480, 470, 315, 245).with_head_mounting({0, 0, 0}, 7.0, 0.0);
  EXPECT_NEAR(straight.direction_of({315, 245}).azimuth_deg, 97.0, 1e-9);
  EXPECT_FALSE(straight.pixel_of({270.0, 0.0}).has_value()) << "a direction behind the head has no pixel";
}

// A round trip cannot catch a wrong lens formula (the inverse reuses it), so the forward map is
// checked against OpenCV's projection of the same rays with the same K and D.
TEST(CameraModel, BothLensModelsProjectAsOpenCvDoes) {
  const double fx = 480, fy = 470, cx = 315, cy = 245;
  const cv::Matx33d k(fx, 0, cx, 0, fy, cy, 0, 0, 1);
  std::vector<cv::Point3d> rays;
  for (double x = -0.6; x <= 0.61; x += 0.15)
    for (double y = -0.45; y <= 0.46; y += 0.15) rays.emplace_back(x, y, 1.0);
  const cv::Vec3d no_rotation(0, 0, 0), no_translation(0, 0, 0);

  const std::vector<double> radial_tangential{-0.2, 0.05, 0.001, -0.0005, 0.01};
  auto pinhole =
      CameraModel::from_intrinsics(640, 480, fx, fy, cx, cy).with_distortion(LensDistortion::kRadialTangential, radial_tangential);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(rays, no_rotation, no_translation, k, radial_tangential, expected);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const PixelPoint p = pinhole.pixel_of_normalized({rays[i].x, rays[i].y});
    EXPECT_NEAR(p.u, expected[i].x, 1e-9) << "ray (" << rays[i].x << ", " << rays[i].y << ")";
    EXPECT_NEAR(p.v, expected[i].y, 1e-9) << "ray (" << rays[i].x << ", " << rays[i].y << ")";
  }

  const std::vector<double> fisheye{0.05, -0.01, 0.002, -0.0004};
  auto wide =
      CameraModel::from_intrinsics(640, 480, fx, fy, cx, cy, CameraMounting::kCeiling).with_distortion(LensDistortion::kFisheye, fisheye);
  std::vector<cv::Point2d> expected_fisheye;
  cv::fisheye::projectPoints(rays, expected_fisheye, no_rotation, no_translation, k, fisheye);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const PixelPoint p = wide.pixel_of_normalized({rays[i].x, rays[i].y});
    EXPECT_NEAR(p.u, expected_fisheye[i].x, 1e-9) << "ray (" << rays[i].x << ", " << rays[i].y << ")";
    EXPECT_NEAR(p.v, expected_fisheye[i].y, 1e-9) << "ray (" << rays[i].x << ", " << rays[i].y << ")";
  }
}

TEST(CameraModel, PointsProjectFromTheMountingPosition) {
  auto cam = CameraModel::from_intrinsics(640, 480, 500, 500, 320, 240).with_head_mounting({0.0, 0.0, 0.1}, 0.0, 0.0);
  // A point 2 m ahead at the camera's height lands on the principal point; one at the head centre's
  // height lands 0.1 m / 2 m · fx = 25 px lower.
  auto at_lens = cam.pixel_of_point({0.0, 2.0, 0.1});
  auto below = cam.pixel_of_point({0.0, 2.0, 0.0});
  ASSERT_TRUE(at_lens && below);
  EXPECT_NEAR(at_lens->u, 320, 1e-9);
  EXPECT_NEAR(at_lens->v, 240, 1e-9);
  EXPECT_NEAR(below->v, 265, 1e-9);
  // A point 1 m to the right at 2 m ahead: u = cx + fx·0.5.
  EXPECT_NEAR(cam.pixel_of_point({1.0, 2.0, 0.1})->u, 570, 1e-9);
}

TEST(CameraModel, BodyAzimuthAddsThePanAndWraps) {
  EXPECT_DOUBLE_EQ(CameraModel::body_azimuth_deg(90, 30), 120);
  EXPECT_DOUBLE_EQ(CameraModel::body_azimuth_deg(170, 30), 200 - 360);
  EXPECT_DOUBLE_EQ(CameraModel::body_azimuth_deg(10, -190), 180);
  // Turning the head left by φ moves a fixed body-frame direction φ to the right in the head frame.
  const auto cam = CameraModel::from_horizontal_fov(640, 480, 60);
  const double body = 100.0;
  for (double pan : {-20.0, 0.0, 15.0}) {
    const auto px = cam.pixel_of({body - pan, 0.0});
    ASSERT_TRUE(px);
    EXPECT_NEAR(CameraModel::body_azimuth_deg(cam.direction_of(*px).azimuth_deg, pan), body, 1e-9);
  }
}

TEST(CameraModel, CeilingCameraMapsPixelsToTheFloorAndBack) {
  auto cam = CameraModel::from_intrinsics(640, 480, 300, 300, 320, 240, CameraMounting::kCeiling).with_ceiling_mounting(3.0, {2.5, 2.0});
  const FloorPoint centre = cam.floor_of({320, 240});
  EXPECT_NEAR(centre.x, 2.5, 1e-12);
  EXPECT_NEAR(centre.y, 2.0, 1e-12);
  // 100 px right and up at 3 m height with f = 300 px is 1 m along +x and +y.
  const FloorPoint p = cam.floor_of({420, 140});
  EXPECT_NEAR(p.x, 3.5, 1e-12);
  EXPECT_NEAR(p.y, 3.0, 1e-12);
  // A plane 1 m above the floor (a person's torso) is seen bigger: the same pixel is nearer the axis.
  EXPECT_NEAR(cam.floor_of({420, 140}, 1.0).x, 2.5 + 2.0 / 3.0, 1e-12);
  cam.with_distortion(LensDistortion::kFisheye, {0.05, -0.01, 0.002, 0.0});
  for (double u = 0; u < 640; u += 80)
    for (double v = 0; v < 480; v += 80) {
      const PixelPoint back = cam.pixel_of_floor(cam.floor_of({u, v}));
      EXPECT_NEAR(back.u, u, 1e-6);
      EXPECT_NEAR(back.v, v, 1e-6);
    }
}

TEST_F(CameraModelFiles, SaveAndLoadRoundTrip) {
  auto cam = CameraModel::from_intrinsics(800, 600, 610.5, 611.25, 399.5, 301.0).with_head_mounting({0.0, 0.04, 0.12}, 1.5, -2.0);
  cam.with_distortion(LensDistortion::kRadialTangential, {-0.1, 0.02, 0.0, 0.0, 0.001});
  cam.save(dir_ / "head_camera.yaml");
  const CameraModel back = CameraModel::load(dir_ / "head_camera.yaml");
  EXPECT_EQ(back.width(), 800);
  EXPECT_EQ(back.distortion(), LensDistortion::kRadialTangential);
  for (double u : {0.0, 250.0, 799.0}) {
    EXPECT_NEAR(back.direction_of({u, 100}).azimuth_deg, cam.direction_of({u, 100}).azimuth_deg, 1e-9);
    EXPECT_NEAR(back.direction_of({u, 100}).elevation_deg, cam.direction_of({u, 100}).elevation_deg, 1e-9);
  }
  auto ceiling = CameraModel::from_horizontal_fov(640, 480, 100, CameraMounting::kCeiling).with_ceiling_mounting(2.8, {3, 2});
  ceiling.with_distortion(LensDistortion::kFisheye, {0.1, 0.0, 0.0, 0.0});
  ceiling.save(dir_ / "ceiling_camera.yaml");
  const CameraModel c = CameraModel::load(dir_ / "ceiling_camera.yaml");
  EXPECT_EQ(c.mounting(), CameraMounting::kCeiling);
  EXPECT_NEAR(c.floor_of({10, 20}).x, ceiling.floor_of({10, 20}).x, 1e-6) << "written with 10 significant digits";
}

TEST_F(CameraModelFiles, BadCalibrationsNameTheLineAndWhatWasExpected) {
  EXPECT_THAT(load_error("image_size: [640, 480]\nhorizontal_fov_deg: 200\n"),
              HasSubstr("cam.yaml:2:21: error: the horizontal field of view must lie in (0, 180) degrees"));
  EXPECT_THAT(load_error("image_size: [640]\nhorizontal_fov_deg: 60\n"), HasSubstr("cam.yaml:1:13:"));
  EXPECT_THAT(load_error("image_size: [640, 480]\n"), HasSubstr("neither intrinsics nor horizontal_fov_deg"));
  EXPECT_THAT(load_error("image_size: [1e12, 480]\nhorizontal_fov_deg: 60\n"),
              ::testing::AllOf(HasSubstr("cam.yaml:1:13:"), HasSubstr("the image size 1000000000000×480 is beyond any camera's")));
  EXPECT_THAT(load_error("image_size: [640, 480]\nhorizontal_fov_deg: 60\ndistortion: {model: fisheye, coefficients: [0.1]}\n"),
              HasSubstr("cam.yaml:3:44: error: distortion model fisheye takes 4 coefficients, got 1"));
  EXPECT_THAT(load_error("image_size: [640, 480]\nintrinsics: {fx: 500, fy: 500, cx: 320}\n"), HasSubstr("the intrinsics have no cy"));
  EXPECT_THAT(load_error("image_size: [640, 480]\nhorizontal_fov: 60\n"), HasSubstr("did you mean"));
  EXPECT_THAT(load_error("camera: ceiling\nimage_size: [640, 480]\nhorizontal_fov_deg: 90\n"), HasSubstr("has no mounting"));
  EXPECT_THAT(load_error("image_size: [640, 480\n"), HasSubstr("cam.yaml:"));
  try {
    CameraModel::load(dir_ / "absent.yaml");
    ADD_FAILURE() << "a missing file loaded";
  } catch (const CameraModelError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.yaml"));
  }
}

}  // namespace
}  // namespace percept
