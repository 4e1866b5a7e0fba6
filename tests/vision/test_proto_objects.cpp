// proto_objects on synthetic frames: a skin disc is the strongest proto-object and its box is where it
// was drawn; the calibration threshold (the mean saliency of the first 0.5 s's proto-objects) drops
// the weaker ones; a frame yields its `max_objects` most salient regions, strongest first; motion
// raises a region's saliency; the weights are parameters.
#include <algorithm>

#include "saliency.hpp"
#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::VisionTest;

class ProtoObjects : public VisionTest {};

// A skin disc and a saturated blue square (colour and intensity contrast, no skin).
cv::Mat two_objects(int seed) {
  cv::Mat img = vision_test::frame_with_skin_disc(200, 240, 30, seed);
  cv::rectangle(img, cv::Rect(440, 200, 60, 60), cv::Scalar(220, 40, 20), cv::FILLED);
  return img;
}

std::vector<Detections> run(const std::map<std::string, std::string>& params, const std::vector<cv::Mat>& frames, double rate = 30) {
  NodeHarness h("proto_objects", params);
  for (std::size_t k = 0; k < frames.size(); ++k)
    h.feed("image", seconds_to_ns(static_cast<double>(k) / rate), vision_test::image_of(frames[k].clone()));
  h.run();
  EXPECT_EQ(h.outputs("objects").size(), frames.size()) << "one list per frame, calibration frames included";
  return h.values<Detections>("objects");
}

TEST_F(ProtoObjects, TheSkinDiscIsTheStrongestAndItsBoxIsWhereItWasDrawn) {
  const auto out = run({{"calibration", "0"}, {"max_objects", "0"}}, {two_objects(1)});
  ASSERT_EQ(out.size(), 1u);
  ASSERT_GE(out[0].items.size(), 2u) << "the disc and the square";
  const Detection* best = &out[0].items[0];
  for (const auto& d : out[0].items)
    if (d.score > best->score) best = &d;
  EXPECT_NEAR(best->box.x + best->box.width / 2, 200, 6);
  EXPECT_NEAR(best->box.y + best->box.height / 2, 240, 6);
  EXPECT_NEAR(best->box.width, 61, 10);
  EXPECT_GT(best->score, 100);
  EXPECT_LE(best->score, 255);
  EXPECT_EQ(best->label, "proto_object");
}

TEST_F(ProtoObjects, TheCalibrationThresholdDropsTheWeakerObject) {
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 30; ++k) frames.push_back(two_objects(k));
  const auto all = run({{"calibration", "0"}, {"max_objects", "0"}}, frames);
  const auto kept = run({{"calibration", "0.5"}, {"max_objects", "0"}}, frames);
  // The threshold: the mean saliency of every object found in the frames before 0.5 s.
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 15; ++k)
    for (const auto& d : all[static_cast<std::size_t>(k)].items) sum += d.score, ++n;
  ASSERT_GT(n, 0);
  const double threshold = sum / n;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::size_t expected = 0;
    for (const auto& d : all[k].items) expected += d.score >= threshold;
    EXPECT_EQ(kept[k].items.size(), expected) << "frame " << k;
    EXPECT_LT(kept[k].items.size(), all[k].items.size()) << "frame " << k << ": the weaker object is dropped";
    for (const auto& d : kept[k].items) EXPECT_GE(d.score, threshold);
    ASSERT_FALSE(kept[k].items.empty());
    EXPECT_NEAR(kept[k].items[0].box.x + kept[k].items[0].box.width / 2, 200, 6) << "the skin disc stays";
  }
}

TEST_F(ProtoObjects, AFrameYieldsItsMostSalientRegionsStrongestFirst) {
  const auto all = run({{"calibration", "0"}, {"max_objects", "0"}}, {two_objects(1)})[0].items;
  ASSERT_GE(all.size(), 2u);
  std::vector<double> scores;
  for (const auto& d : all) scores.push_back(d.score);
  std::sort(scores.rbegin(), scores.rend());
  const auto one = run({{"calibration", "0"}}, {two_objects(1)})[0].items;  // the default: 1
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].score, scores[0]);
  EXPECT_NEAR(one[0].box.x + one[0].box.width / 2, 200, 6) << "the skin disc";
  const auto two = run({{"calibration", "0"}, {"max_objects", "2"}}, {two_objects(1)})[0].items;
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].score, scores[0]);
  EXPECT_EQ(two[1].score, scores[1]);
}

TEST_F(ProtoObjects, MotionRaisesTheSaliencyOfAMovingRegion) {
  // A dark square on the background, still in one sequence, moving 8 px per frame in the other.
  auto frame = [](int x) {
    cv::Mat img = vision_test::frame_with_skin_disc(0, 0, 0, 3);
    cv::rectangle(img, cv::Rect(x, 200, 50, 50), cv::Scalar(30, 30, 30), cv::FILLED);
    return img;
  };
  std::vector<cv::Mat> still, moving;
  for (int k = 0; k < 5; ++k) still.push_back(frame(300)), moving.push_back(frame(300 + 8 * k));
  auto strongest = [](const Detections& d) {
    double s = 0;
    for (const auto& i : d.items) s = std::max(s, i.score);
    return s;
  };
  const auto a = run({{"calibration", "0"}}, still), b = run({{"calibration", "0"}}, moving);
  EXPECT_GT(strongest(b[4]), strongest(a[4]) + 2);
  // Without the motion weight, moving and still are alike again.
  const auto c = run({{"calibration", "0"}, {"motion_weight", "0"}}, moving),
             d = run({{"calibration", "0"}, {"motion_weight", "0"}}, still);
  EXPECT_NEAR(strongest(c[4]), strongest(d[4]), 1.0);
}

TEST_F(ProtoObjects, WithoutTheSkinWeightTheSquareWins) {
  const auto out = run({{"calibration", "0"}, {"skin_weight", "0"}, {"max_objects", "0"}}, {two_objects(1)});
  ASSERT_FALSE(out[0].items.empty());
  const Detection* best = &out[0].items[0];
  for (const auto& d : out[0].items)
    if (d.score > best->score) best = &d;
  EXPECT_NEAR(best->box.x + best->box.width / 2, 470, 8);
}

TEST_F(ProtoObjects, AllWeightsZeroIsRefused) {
  NodeHarness h("proto_objects", {{"skin_weight", "0"}, {"colour_weight", "0"}, {"intensity_weight", "0"}, {"motion_weight", "0"}});
  h.feed("image", 0, vision_test::image_of(two_objects(1)));
  vision_test::expect_run_error(h, "at least one weight must be positive");
}

}  // namespace
}  // namespace percept
