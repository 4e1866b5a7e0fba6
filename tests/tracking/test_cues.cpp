// The four KSERA cues on images with known content, and their errors on bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include <fmt/format.h>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "percept/harness.hpp"
#include "percept/messages/image.hpp"
#include "percept/messages/pose.hpp"
#include "percept/messages/tracks.hpp"
#include "pipeline_runner.hpp"
#include "synthetic_ceiling.hpp"
#include "tracking/color_histogram.hpp"
#include "tracking/cue_common.hpp"
#include "tracking/shape_network.hpp"

namespace percept::testing {
namespace {

// NodeHarness finds node types on the plugin path.
[[maybe_unused]] const int kPluginPath = setenv("PERCEPT_PLUGIN_PATH", PERCEPT_PLUGIN_DIR, 1);

using ::testing::HasSubstr;
using namespace percept::tracking;

Image image_of(cv::Mat bgr) { return Image{ReadOnlyMat(std::move(bgr)), 0, "ceiling"}; }

ParticleSet particles_at(const std::vector<cv::Point2d>& points) {
  ParticleSet s;
  for (const auto& p : points) s.particles.push_back(Particle{p.x, p.y, 0, 1.0 / static_cast<double>(points.size())});
  return s;
}

cv::Mat cloth(const cv::Scalar& bgr, double brightness) {
  cv::Mat m(32, 32, CV_8UC3, bgr * brightness);
  cv::Mat noise(m.size(), CV_8UC3);
  cv::theRNG().state = 4;
  cv::randu(noise, 0, 12);
  return m + noise;
}

// What color_histogram.hpp claims: hue-saturation ignores the brightness a light change scales.
TEST(ColorMemory, HueSaturationHistogramOfTheSameClothAtHalfTheLightStaysAbovePointNine) {
  const HsBins bins;
  const cv::Rect all(0, 0, 32, 32);
  const auto day = patch_histogram(hs_bin_image(cloth({150, 70, 40}, 1.0), bins), all, bins.count());
  const auto dusk = patch_histogram(hs_bin_image(cloth({150, 70, 40}, 0.5), bins), all, bins.count());
  const auto red = patch_histogram(hs_bin_image(cloth({40, 50, 170}, 1.0), bins), all, bins.count());
  EXPECT_GT(bhattacharyya_coefficient(day, dusk), 0.9);
  EXPECT_LT(bhattacharyya_coefficient(day, red), 0.2);
  EXPECT_NEAR(bhattacharyya_coefficient(day, day), 1.0, 1e-6);
}

TEST(CueCommon, DetectionLevelRisesWhileDetectingAndIsCapped) {
  DetectionLevel level(0.25, 0.1, 1.0, 0.5);
  EXPECT_DOUBLE_EQ(level.update(0.9), 0.25);
  EXPECT_DOUBLE_EQ(level.update(0.9), 0.5);
  for (int i = 0; i < 10; ++i) level.update(0.9);
  EXPECT_DOUBLE_EQ(level.level(), 1.0) << "capped";
  EXPECT_NEAR(level.update(0.1), 0.9, 1e-12) << "falls when nothing is detected";
}

TEST(CueCommon, PatchAtTheBorderIsShiftedInsideAndAnImageSmallerThanThePatchIsAnError) {
  EXPECT_EQ(patch_at(2, 300, 32, {320, 240}), cv::Rect(0, 208, 32, 32));
  EXPECT_THROW(patch_at(5, 5, 32, {16, 16}), std::invalid_argument);
}

TEST(ColorMemoryNode, ScoresTheRememberedColourAboveTheFloor) {
  SyntheticCeiling scene;
  const auto robot = scene.robot_path();
  const cv::Mat frame = scene.render(0, scene.floor(), robot);
  const auto person = scene.person_at(0);
  // The robot's known colours (as pipelines/ksera_localization.yaml gives them): its particle scores, the floor's does not.
  NodeHarness h("color_memory",
                {{"patch", "20"}, {"reference_bgr", "[218, 220, 222, 218, 220, 222, 70, 70, 75, 30, 40, 225]"}, {"rise", "1"}});
  h.feed("image", 0, image_of(frame));
  h.feed("particles", 0, particles_at({{robot[0].u, robot[0].v}, {person.u, person.v}, {300, 20}}));
  h.run();
  const auto s = h.values<ParticleSet>("scores").at(0);
  EXPECT_GT(s.particles[0].weight, 0.5) << "on the robot";
  EXPECT_LT(s.particles[1].weight, 0.2) << "on the person";
  EXPECT_LT(s.particles[2].weight, 0.2) << "on the floor";
}

TEST(ColorMemoryNode, ImageSmallerThanThePatchIsAnErrorNamingTheParameter) {
  NodeHarness h("color_memory", {{"patch", "32"}, {"reference_bgr", "[0, 0, 255]"}});
  h.feed("image", 0, image_of(cv::Mat(16, 16, CV_8UC3, cv::Scalar(0, 0, 255))));
  h.feed("particles", 0, particles_at({{8, 8}}));
  try {
    h.run();
    FAIL() << "a 16x16 image with a 32-px patch was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("smaller than parameter 'patch' = 32 px"));
  }
}

TEST(MotionCueNode, ParticlesOnTheMovingBlobScoreAndRaiseTheMovingFlag) {
  SyntheticCeiling scene;
  scene.with_robot = false;
  cv::theRNG().state = 5;  // the frames' sensor noise, the same whichever tests ran before
  const cv::Mat floor = scene.floor();
  NodeHarness h("motion_cue", {{"patch", "20"}, {"rise", "1"}, {"scale", "1"}});
  const int frames = 40;
  for (int k = 0; k < frames; ++k) {
    const Timestamp t = seconds_to_ns(k / scene.fps);
    // The floor alone first (the background is learnt), then the person walks in.
    const cv::Mat frame = k < 30 ? floor.clone() : scene.render(k, floor, {});
    const auto p = scene.person_at(k / scene.fps);
    h.feed("image", t, image_of(frame));
    h.feed("particles", t, particles_at({{p.u, p.v}, {p.u + 100 > 300 ? p.u - 100 : p.u + 100, p.v}}));
  }
  h.run();
  const auto scores = h.values<ParticleSet>("scores");
  const auto moving = h.values<Flag>("moving");
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(frames));
  EXPECT_GT(scores.back().particles[0].weight, 0.9) << "on the person";
  EXPECT_LT(scores.back().particles[1].weight, 0.25) << "100 px away (sensor noise only)";
  EXPECT_FALSE(moving[20].value) << "static floor";
  EXPECT_TRUE(moving.back().value);
}

// The seed's night light change (as the simulator's night scene has it): the lamps go down to a
// quarter at frame kDimmedFrom while the person walks, and the sensor noise (sigma 5 grey levels)
// grows to 6. Returns the scores of a particle on the person and of one 100 px away.
constexpr int kSwitchFrames = 60, kDimmedFrom = 45;
std::vector<ParticleSet> motion_scores_through_a_light_switch(const char* normalize_gain) {
  SyntheticCeiling scene;
  scene.with_robot = false;
  const cv::Mat floor = scene.floor();
  cv::theRNG().state = 6;
  NodeHarness h("motion_cue", {{"patch", "20"}, {"rise", "1"}, {"normalize_gain", normalize_gain}});
  for (int k = 0; k < kSwitchFrames; ++k) {
    const Timestamp t = seconds_to_ns(k / scene.fps);
    const cv::Mat picture = k < 30 ? floor.clone() : scene.render(k, floor, {});
    cv::Mat exposed, noise(picture.size(), CV_16SC3), frame;
    picture.convertTo(exposed, CV_16SC3, k < kDimmedFrom ? 1.0 : 0.25);
    cv::randn(noise, 0, k < kDimmedFrom ? 5 : 6);
    cv::Mat(exposed + noise).convertTo(frame, CV_8UC3);
    const auto p = scene.person_at(k / scene.fps);
    h.feed("image", t, image_of(frame));
    h.feed("particles", t, particles_at({{p.u, p.v}, {p.u + 100 > 300 ? p.u - 100 : p.u + 100, p.v}}));
  }
  h.run();
  return h.values<ParticleSet>("scores");
}

// With the gain normalized the picture stays the picture: the person still scores, and the far
// patch sees the grown noise only (measured 0.21 on average; flooded it would score 1).
TEST(MotionCueNode, ALightSwitchToAQuarterNeitherFloodsTheFloorNorLosesThePerson) {
  const auto scores = motion_scores_through_a_light_switch("yes");
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kSwitchFrames));
  double floor_mean = 0;
  for (int k = kDimmedFrom; k < kSwitchFrames; ++k) {
    EXPECT_GT(scores[k].particles[0].weight, 0.9) << "on the person, frame " << k;
    floor_mean += scores[k].particles[1].weight / (kSwitchFrames - kDimmedFrom);
  }
  EXPECT_LT(floor_mean, 0.35) << "100 px away, after the switch";
}

// The counter-check: without the normalization the same switch turns the whole frame foreground.
TEST(MotionCueNode, WithoutGainNormalizationALightSwitchFloodsTheFloor) {
  const auto scores = motion_scores_through_a_light_switch("no");
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kSwitchFrames));
  for (int k = kDimmedFrom; k < kDimmedFrom + 5; ++k) EXPECT_GT(scores[k].particles[1].weight, 0.9) << "100 px away, frame " << k;
}

// A person who walks in and then stands still for 60 frames, twice MOG2's history of 30 frames.
// Returns the scores of a particle on the person; `hold` feeds a track on the person to `hold`.
constexpr int kStillFrom = 40, kStillFrames = 100;
std::vector<ParticleSet> motion_scores_of_a_person_standing_still(bool hold) {
  SyntheticCeiling scene;
  scene.with_robot = false;
  const cv::Mat floor = scene.floor();
  cv::theRNG().state = 7;
  NodeHarness h("motion_cue", {{"patch", "20"}, {"rise", "1"}, {"history", "30"}});
  if (hold) h.back_edge("hold");
  for (int k = 0; k < kStillFrames; ++k) {
    const Timestamp t = seconds_to_ns(k / scene.fps);
    const int pose = std::min(k, kStillFrom);
    cv::Mat frame = k < 20 ? floor.clone() : scene.render(pose, floor, {}), noise(frame.size(), CV_8UC3);
    cv::randu(noise, 0, 6);
    frame += noise;
    const auto p = scene.person_at(pose / scene.fps);
    h.feed("image", t, image_of(frame));
    h.feed("particles", t, particles_at({{p.u, p.v}}));
    if (hold) h.feed("hold", t, Tracks{{Track{1, Box{p.u - 10, p.v - 10, 20, 20}, 0.9}}});
  }
  h.run();
  return h.values<ParticleSet>("scores");
}

// Selective update: the background is not learnt under the held track, so the still person stays
// foreground however long they stand.
TEST(MotionCueNode, APersonStandingStillUnderTheHeldTrackStaysForeground) {
  const auto scores = motion_scores_of_a_person_standing_still(true);
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kStillFrames));
  for (int k = kStillFrom; k < kStillFrames; ++k) EXPECT_GT(scores[k].particles[0].weight, 0.9) << "frame " << k;
}

// The counter-check: without `hold` MOG2 absorbs the still person within its history.
TEST(MotionCueNode, WithoutHoldAPersonStandingStillFadesIntoTheBackground) {
  const auto scores = motion_scores_of_a_person_standing_still(false);
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kStillFrames));
  EXPECT_GT(scores[kStillFrom].particles[0].weight, 0.9) << "walking";
  EXPECT_LT(scores.back().particles[0].weight, 0.2) << "after twice the history standing still";
}

// Furniture moved while no one watched: at frame kTableFrom a table (60 x 40 px) appears at once on
// the person's path, well away from where the person then is; the person walks over it from about
// frame 80. Returns the scores of a particle on the person and of one on the table's far corner.
constexpr int kTableFrom = 50, kTableFrames = 110;
std::vector<ParticleSet> motion_scores_around_a_table_that_appears(const char* sudden_area) {
  SyntheticCeiling scene;
  scene.with_robot = false;
  const cv::Mat floor = scene.floor();
  cv::Mat furnished = floor.clone();
  cv::rectangle(furnished, cv::Rect(140, 25, 60, 40), cv::Scalar(65, 105, 150), cv::FILLED);
  cv::theRNG().state = 8;
  NodeHarness h("motion_cue", {{"patch", "20"}, {"rise", "1"}, {"sudden_area", sudden_area}});
  for (int k = 0; k < kTableFrames; ++k) {
    const Timestamp t = seconds_to_ns(k / scene.fps);
    const cv::Mat frame = k < 30 ? floor.clone() : scene.render(k, k < kTableFrom ? floor : furnished, {});
    const auto p = scene.person_at(k / scene.fps);
    h.feed("image", t, image_of(frame));
    h.feed("particles", t, particles_at({{p.u, p.v}, {150, 30}}));
  }
  h.run();
  return h.values<ParticleSet>("scores");
}

// The table is kept out of the foreground from the frame it appears, and the person stays in it,
// over the table too (the parts of the table they cover differ from its picture).
TEST(MotionCueNode, FurnitureThatAppearsAtOnceIsNotForegroundButAPersonWalkingOverItIs) {
  const auto scores = motion_scores_around_a_table_that_appears("1500");
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kTableFrames));
  for (int k = kTableFrom; k < kTableFrom + 20; ++k) EXPECT_LT(scores[k].particles[1].weight, 0.2) << "on the table, frame " << k;
  for (int k = kTableFrom; k < kTableFrames; ++k) EXPECT_GT(scores[k].particles[0].weight, 0.9) << "on the person, frame " << k;
}

// The counter-check: without it MOG2 calls the table foreground until it has learnt it (12 frames
// here, early in MOG2's schedule; about 2 s at a history of 300 frames).
TEST(MotionCueNode, WithoutSuddenChangesFurnitureThatAppearsAtOnceIsForeground) {
  const auto scores = motion_scores_around_a_table_that_appears("0");
  ASSERT_EQ(scores.size(), static_cast<std::size_t>(kTableFrames));
  for (int k = kTableFrom; k < kTableFrom + 10; ++k) EXPECT_GT(scores[k].particles[1].weight, 0.9) << "on the table, frame " << k;
}

// The error of a motion_cue given another's mask on `foreground` (so it has no background model
// of its own), with `params` and, when `hold` is set, a held track; empty if it ran.
std::string error_with_foreground_connected(std::map<std::string, std::string> params, bool hold) {
  NodeHarness h("motion_cue", std::move(params));
  if (hold) h.back_edge("hold");
  h.feed("image", 0, image_of(cv::Mat(60, 60, CV_8UC3, cv::Scalar(0, 0, 0))));
  h.feed("foreground", 0, Image{ReadOnlyMat(cv::Mat(60, 60, CV_8U, cv::Scalar(0))), 0, "foreground"});
  h.feed("particles", 0, particles_at({{30, 30}}));
  if (hold) h.feed("hold", 0, Tracks{});
  try {
    h.run();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

TEST(MotionCueNode, HoldWithoutItsOwnBackgroundModelIsAnErrorSayingWhichNodeToHold) {
  EXPECT_THAT(error_with_foreground_connected({{"patch", "20"}}, true), HasSubstr("input 'hold' needs this node's own background model"));
}

TEST(MotionCueNode, SuddenAreaWithoutItsOwnBackgroundModelIsAnErrorSayingWhichNodeToSetItOn) {
  EXPECT_THAT(error_with_foreground_connected({{"patch", "20"}, {"sudden_area", "2500"}}, false),
              HasSubstr("parameter 'sudden_area' needs this node's own background model"));
}

TEST(ShapeMemoryNode, LearntKeypointsScoreTheTargetInTheNextFrame) {
  // A textured target (a chessboard patch) on a plain floor moves 3 px between frames.
  auto frame_with_target = [](int dx) {
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar(120, 125, 130));
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if ((r + c) % 2) cv::rectangle(img, cv::Rect(140 + dx + 6 * c, 100 + 6 * r, 6, 6), cv::Scalar(20, 30, 200), cv::FILLED);
    // A different texture elsewhere: seeded random dots (ORB's edge keypoints on a plain dark disc would
    // match a chessboard's outer edges; a different texture is what the memory must tell apart).
    cv::RNG rng(11);
    for (int i = 0; i < 40; ++i)
      cv::circle(img, {rng.uniform(44, 76), rng.uniform(164, 196)}, rng.uniform(1, 3), cv::Scalar(rng.uniform(0, 255), 90, 60), cv::FILLED);
    return img;
  };
  NodeHarness h("shape_memory", {{"patch", "32"}, {"rise", "1"}, {"target_id", "1"}, {"learn_confidence", "0.5"}});
  h.back_edge("estimate");
  Tracks at_target;
  at_target.items.emplace_back(1, Box{140, 100, 24, 24}, 0.9);
  for (int k = 0; k < 3; ++k) {
    const Timestamp t = seconds_to_ns(0.1 * (k + 1));
    // As pf_update would: an estimate stamped with each frame, which the memory learns from in that frame.
    h.feed("estimate", t, at_target);
    h.feed("image", t, image_of(frame_with_target(3 * k)));
    h.feed("particles", t, particles_at({{152.0 + 3 * k, 112}, {60, 180}, {260, 60}}));
  }
  h.run();
  const auto s = h.values<ParticleSet>("scores");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_GT(s[2].particles[0].weight, 0.5) << "on the learnt target";
  EXPECT_LT(s[2].particles[1].weight, s[2].particles[0].weight / 2) << "on another texture";
  EXPECT_DOUBLE_EQ(s[2].particles[2].weight, 0.0) << "on plain floor";
}

class ShapeNetwork : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_temp_dir("shape_nn"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ShapeNetwork, TrainedOnBlobsItScoresABlobAboveTheFloor) {
  cv::theRNG().state = 8;  // the network's initial weights, the same whichever tests ran before
  SyntheticCeiling scene;
  scene.with_robot = false;
  const cv::Mat floor = scene.floor();
  std::vector<float> labels;
  cv::Mat features;
  const cv::Point2d nadir(160, 120);
  for (int k = 0; k < 60; k += 2) {
    const cv::Mat frame = scene.render(k, floor, {});
    const auto p = scene.person_at(k / scene.fps);
    const std::vector<cv::Point2d> centres{{p.u, p.v}, {p.u + 60, p.v + 40}, {p.u - 70, p.v - 30}};
    features.push_back(shape_features(prepare_for_shapes(frame, 32), centres, 32, nadir));
    labels.insert(labels.end(), {1.0f, 0.0f, 0.0f});
  }
  const auto net = train_shape_network(features, labels, 16, 200);
  const cv::Mat test_frame = scene.render(75, floor, {});  // a frame not trained on
  const auto p = scene.person_at(75 / scene.fps);
  const std::vector<cv::Point2d> centres{{p.u, p.v}, {40, 200}};
  const auto s = score_patches(*net, shape_features(prepare_for_shapes(test_frame, 32), centres, 32, nadir));
  EXPECT_GT(s[0], 0.7) << "the person";
  EXPECT_LT(s[1], 0.3) << "the floor";
}

// Through a fish-eye a person lies along the line from the nadir, so the features turn each patch
// until that line points up: the same figure seen on the other side of the nadir, turned by half a
// circle, gives the same values, and an unturned copy would not.
TEST(ShapeFeatures, APatchIsTurnedSoThatTheDirectionAwayFromTheNadirPointsUp) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Point2d nadir(160, 120), right(240, 120), left(80, 120);
  // A wedge pointing away from the nadir on the right, and its half-turn image on the left.
  const std::vector<cv::Point> wedge{{222, 108}, {262, 120}, {222, 132}};
  std::vector<cv::Point> mirrored;
  for (const auto& q : wedge) mirrored.emplace_back(static_cast<int>(2 * nadir.x) - q.x, static_cast<int>(2 * nadir.y) - q.y);
  cv::fillConvexPoly(image, wedge, cv::Scalar(230, 230, 230));
  cv::fillConvexPoly(image, mirrored, cv::Scalar(230, 230, 230));
  const cv::Mat prepared = prepare_for_shapes(image, 48);
  const cv::Mat turned = shape_features(prepared, {right, left}, 48, nadir);
  ASSERT_EQ(turned.cols, shape_feature_count());
  EXPECT_LT(cv::norm(turned.row(0), turned.row(1), cv::NORM_L2), 0.05 * cv::norm(turned.row(0), cv::NORM_L2));
  const cv::Mat unturned = shape_features(prepared, {right, left}, 48, cv::Point2d(160, -1e6));  // nadir far above: both turned alike
  EXPECT_GT(cv::norm(unturned.row(0), unturned.row(1), cv::NORM_L2), 0.3 * cv::norm(unturned.row(0), cv::NORM_L2));
}

TEST_F(ShapeNetwork, ModelFileThatDoesNotMatchTheNetworkIsAnErrorNamingBothLayouts) {
  cv::Mat features(4, 64, CV_32F);
  cv::randu(features, 0, 1);
  const auto net = train_shape_network(features, {1, 0, 1, 0}, 4, 5);
  const auto file = dir_ / "inputs64.yml";
  net->save(file.string());
  NodeHarness h("shape_nn", {{"model", file.string()}});
  try {
    h.run();
    FAIL() << "a 64-input network was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr(fmt::format("has 64 inputs and 1 outputs, but shape_nn gives it {}", shape_feature_count())));
  }
  std::ofstream(dir_ / "garbage.yml") << "%YAML:1.0\nnot_a_network: 3\n";
  NodeHarness g("shape_nn", {{"model", (dir_ / "garbage.yml").string()}});
  EXPECT_THROW(g.run(), std::exception);
}

TEST(PfNodes, ZeroParticlesIsRejectedBeforeAnythingRuns) {
  try {
    NodeHarness("pf_predict", {{"model", "person"}, {"particles", "0"}}).run();
    FAIL() << "particles: 0 was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("particles"));
  }
}

TEST(PfNodes, ThePersonsRandomWalkIsWideWhileTheMotionCueSaysMoving) {
  // 4,000 particles at one point move by N(0, σ²) per axis: the spread of x is σ_still (2 px) after
  // a still frame and σ_moving (8 px) after a moving one (within 5%: the standard error is 1.1%).
  for (const bool moving : {false, true}) {
    NodeHarness h("pf_predict", {{"model", "person"}, {"particles", "4000"}, {"reseed_fraction", "0"}, {"seed", "3"}});
    h.back_edge("posterior");
    h.back_edge("moving");
    std::vector<cv::Point2d> one_point(4000, cv::Point2d(160, 120));
    h.feed("posterior", 0, particles_at(one_point));
    h.feed("moving", 0, Flag{moving});
    h.feed("image", 1, image_of(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 0, 0))));
    h.run();
    const auto out = h.values<ParticleSet>("particles");
    ASSERT_EQ(out.size(), 1u);
    double sum = 0, squares = 0;
    for (const Particle& p : out[0].particles) sum += p.x, squares += p.x * p.x;
    const double n = static_cast<double>(out[0].particles.size()), mean = sum / n;
    const double spread = std::sqrt(squares / n - mean * mean);
    EXPECT_NEAR(spread, moving ? 8.0 : 2.0, moving ? 0.4 : 0.1) << (moving ? "moving" : "still");
  }
}

TEST(PfNodes, WeightsForADifferentParticleSetAreAnError) {
  NodeHarness h("pf_update");
  h.feed("predicted", 0, particles_at({{1, 1}, {2, 2}}));
  h.feed("weights", 0, particles_at({{1, 1}}));
  try {
    h.run();
    FAIL() << "1 weight for 2 particles was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("'weights' has 1 particles but 'predicted' has 2"));
  }
}

// A head camera's calibration would put the floor positions anywhere: refused at open.
TEST(PfNodes, AHeadCameraIsRefusedWhereACeilingCameraIsNeeded) {
  const std::string head = std::string(PERCEPT_SOURCE_DIR) + "/config/cameras/head_camera.yaml";
  NodeHarness h("pf_update", {{"camera", head}});
  h.feed("predicted", 0, particles_at({{1, 1}}));
  h.feed("weights", 0, particles_at({{1, 1}}));
  try {
    h.run();
    FAIL() << "a head camera was accepted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter 'camera': '" + head + "' is not a ceiling camera"));
  }
}

// A lens 2.9 m up maps pixels onto planes below it; tracking heads at 3 m would mirror them.
TEST(PfNodes, ACeilingCameraBelowTheTrackedPlaneIsRefused) {
  const std::string ceiling = std::string(PERCEPT_SOURCE_DIR) + "/config/cameras/ceiling_camera.yaml";
  NodeHarness h("pf_update", {{"camera", ceiling}, {"tracked_height", "3"}});
  h.feed("predicted", 0, particles_at({{1, 1}}));
  h.feed("weights", 0, particles_at({{1, 1}}));
  try {
    h.run();
    FAIL() << "a plane above the lens was accepted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("hangs 2.9 m above the floor, not above parameter 'tracked_height' (3 m)"));
  }
}

TEST(PfNodes, EmptyPredictedSetIsAnError) {
  NodeHarness h("pf_update");
  h.feed("predicted", 0, ParticleSet{});
  h.feed("weights", 0, ParticleSet{});
  try {
    h.run();
    FAIL() << "an empty particle set was accepted";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("predicted particle set is empty"));
  }
}

// Under the default `exact` sync, inputs stamped differently give input sets with one of them
// missing: the run fails naming the port and the time (it crashed before `require`).
TEST(PfNodes, WeightsStampedDifferentlyFromThePredictionAreAnError) {
  NodeHarness h("pf_update");
  h.feed("predicted", seconds_to_ns(0.5), particles_at({{1, 1}, {2, 2}}));
  h.feed("weights", seconds_to_ns(0.6), particles_at({{1, 1}, {2, 2}}));
  try {
    h.run();
    FAIL() << "a set without weights was accepted";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("input 'weights' has no packet at t = 0.5 s"));
    EXPECT_THAT(e.what(), HasSubstr("policy: nearest"));
  }
}

// Two frames of pf_update. First 16 particles on A and 4 on B, those on B weighing a quarter: a
// track on A with 16/17 of the weight in its box. Then half the particles on A and half on B, equally
// weighted, while another filter's track of the given confidence covers A. Returns the second estimate.
Pose2D estimate_with_a_contested_target(double other_confidence, bool exclude_only_surer) {
  NodeHarness h("pf_update", {{"exclude_only_surer", exclude_only_surer ? "true" : "false"}, {"exclusion_margin", "0"}});
  const cv::Point2d a{100, 100}, b{300, 300};
  std::vector<cv::Point2d> mostly_a(16, a);
  mostly_a.insert(mostly_a.end(), 4, b);
  ParticleSet weights = particles_at(mostly_a);
  for (std::size_t i = 16; i < 20; ++i) weights.particles[i].weight /= 4;
  std::vector<cv::Point2d> split(10, a);
  split.insert(split.end(), 10, b);
  h.feed("predicted", 0, particles_at(mostly_a));
  h.feed("weights", 0, weights);
  h.feed("exclude", 0, Tracks{});
  h.feed("predicted", 1, particles_at(split));
  h.feed("weights", 1, particles_at(split));
  h.feed("exclude", 1, Tracks{{Track{100, Box{80, 80, 40, 40}, other_confidence}}});
  h.run();
  return h.values<Pose2D>("pose").at(1);
}

// This filter's last track on A was 94% sure: a less sure track of another filter there does not push
// it off, so the estimate stays between A and B (the mean of both halves).
TEST(PfNodes, ExcludeOnlySurerKeepsATargetAgainstALessConfidentTrackOfAnotherFilter) {
  const Pose2D e = estimate_with_a_contested_target(0.6, true);
  EXPECT_NEAR(e.x, 200, 1e-6);
  EXPECT_NEAR(e.y, 200, 1e-6);
}

TEST(PfNodes, ExcludeOnlySurerGivesWayToATrackAtLeastAsConfident) {
  const Pose2D e = estimate_with_a_contested_target(0.97, true);
  EXPECT_NEAR(e.x, 300, 1e-6);
  EXPECT_NEAR(e.y, 300, 1e-6);
}

TEST(PfNodes, ByDefaultEveryExcludedBoxIsLeftWhateverItsConfidence) {
  const Pose2D e = estimate_with_a_contested_target(0.6, false);
  EXPECT_NEAR(e.x, 300, 1e-6);
  EXPECT_NEAR(e.y, 300, 1e-6);
}

}  // namespace
}  // namespace percept::testing
