// visual_histogram and detections_to_histogram through the camera model: a skin disc at a known column
// lands in the bin of θ = 90° + atan((cx − u)/fx) (conventions.md, written out in the test support),
// histograms are stamped at the periods' ends, the observed mask is the field of view, nothing seen is
// the explicit "no evidence", and the head pan keeps a target fixed in the room in one body-frame bin.
#include <fmt/format.h>

#include <fstream>

#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::VisionTest;

class VisualHistogram : public VisionTest {};

Detections one_box(double u, double v, double score, double size = 20) {
  Detections d;
  d.items.push_back({{u - size / 2 + 0.5, v - size / 2 + 0.5, size, size}, score, "proto_object"});
  return d;
}

std::string mask_of(const AngleHistogram& h) {
  std::string m;
  for (auto o : h.observed) m += o ? '1' : '0';
  return m;
}

// 60° of view centred ahead: bins 6–11 (60°–120°) have their centres inside.
const std::string kFovMask = "000000111111000000";

TEST_F(VisualHistogram, ASkinDiscAtAKnownColumnLandsInItsBin) {
  for (const double truth : {65.0, 75.0, 85.0, 95.0, 105.0, 115.0}) {
    SCOPED_TRACE(truth);
    const double u = vision_test::column_of_azimuth(truth);
    NodeHarness objects("proto_objects", {{"calibration", "0"}});
    for (int k = 0; k < 10; ++k)
      objects.feed("image", seconds_to_ns(0.1 * k), vision_test::image_of(vision_test::frame_with_skin_disc(u, 240, 28, k)));
    objects.run();
    NodeHarness hist("visual_histogram", {{"camera", vision_test::kHeadCamera}});
    for (const Packet& p : objects.outputs("objects")) hist.feed("objects", p);
    hist.run();
    const auto h = hist.values<AngleHistogram>("histogram");
    ASSERT_EQ(h.size(), 1u);
    ASSERT_TRUE(h[0].has_evidence);
    const int expected = static_cast<int>(truth / 10);
    int peak = 0;
    for (int b = 0; b < h[0].bins(); ++b)
      if (h[0].probability[static_cast<std::size_t>(b)] > h[0].probability[static_cast<std::size_t>(peak)]) peak = b;
    EXPECT_EQ(peak, expected);
    EXPECT_GT(h[0].probability[static_cast<std::size_t>(expected)], 0.9) << "the disc is the only salient thing";
    EXPECT_EQ(mask_of(h[0]), kFovMask);
    EXPECT_EQ(hist.outputs("histogram")[0].timestamp(), kNanosPerSecond);
  }
}

TEST_F(VisualHistogram, WeightsBySaliencyStampsAtPeriodEndsAndSaysNoEvidence) {
  NodeHarness h("visual_histogram", {{"camera", vision_test::kHeadCamera}});
  const double u70 = vision_test::column_of_azimuth(75), u110 = vision_test::column_of_azimuth(105);
  // Second 0: saliency 150 at 75° and 50 at 105° in each of 30 frames; second 1: nothing; 2: one box.
  for (int k = 0; k < 30; ++k) {
    Detections d = one_box(u70, 240, 150);
    d.items.push_back(one_box(u110, 240, 50).items[0]);
    h.feed("objects", k * kNanosPerSecond / 30, d);
  }
  for (int k = 30; k < 60; ++k) h.feed("objects", k * kNanosPerSecond / 30, Detections{});
  h.feed("objects", seconds_to_ns(2.5), one_box(vision_test::column_of_azimuth(95), 100, 10));
  h.run();
  const auto& out = h.outputs("histogram");
  ASSERT_EQ(out.size(), 3u);
  for (std::size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].timestamp(), static_cast<Timestamp>(i + 1) * kNanosPerSecond);
  const auto& h0 = out[0].get<AngleHistogram>();
  EXPECT_TRUE(h0.has_evidence);
  EXPECT_NEAR(h0.probability[7], 0.75, 1e-12);
  EXPECT_NEAR(h0.probability[10], 0.25, 1e-12);
  const auto& h1 = out[1].get<AngleHistogram>();
  EXPECT_FALSE(h1.has_evidence);
  for (double p : h1.probability) EXPECT_EQ(p, 0.0);
  EXPECT_EQ(mask_of(h1), kFovMask) << "the camera looked there and saw nothing";
  EXPECT_NEAR(out[2].get<AngleHistogram>().probability[9], 1.0, 1e-12);
}

// The head turns 20° to the left halfway through the second while the target stays put in the room:
// its head-frame azimuth falls from 95° to 75°. In the body frame every vote is in one bin; in the head
// frame at the period's end the votes are moved to where the target is now (75°), and the mask is the
// union of the two views (60°–120° and, seen from the end pan, 40°–100°).
TEST_F(VisualHistogram, TheHeadPanKeepsAFixedTargetInOneBin) {
  for (const std::string frame : {"head", "body"}) {
    SCOPED_TRACE(frame);
    NodeHarness h("visual_histogram", {{"camera", vision_test::kHeadCamera}, {"frame", frame}});
    for (int k = 0; k < 10; ++k) {
      const double pan = k < 5 ? 0.0 : 20.0, head_azimuth = 95.0 - pan;
      h.feed("head_pan", seconds_to_ns(0.1 * k), HeadCommand{pan, 0, 90});
      h.feed("objects", seconds_to_ns(0.1 * k), one_box(vision_test::column_of_azimuth(head_azimuth), 240, 100));
    }
    h.run();
    const auto out = h.values<AngleHistogram>("histogram");
    ASSERT_EQ(out.size(), 1u);
    const std::size_t bin = frame == "body" ? 9 : 7;
    EXPECT_NEAR(out[0].probability[bin], 1.0, 1e-12);
    EXPECT_EQ(mask_of(out[0]), frame == "body" ? "000000111111110000" : "000011111111000000");
  }
}

// The mask holds every bin the view overlaps, so a vote never lands in a bin called unobserved (the
// fusion rules would drop it): a 45° camera spans 67.5°–112.5°, partly into bins 6 and 11; and a view
// across ±180° (a camera turned 90° to the left, 150°–210°) is not read as its complement.
TEST_F(VisualHistogram, EveryVoteLandsInABinTheMaskCallsObserved) {
  const auto dir = testing::fresh_temp_dir("masks");
  auto camera = [&](const std::string& name, double fov, double yaw) {
    const auto path = dir / (name + ".yaml");
    std::ofstream(path) << fmt::format(
        "# {}\ncamera: head\nimage_size: [640, 480]\nhorizontal_fov_deg: {}\ndistortion: {{model: none}}\n"
        "mounting: {{position: [0, 0, 0], yaw_deg: {}, pitch_deg: 0}}\n",
        name, fov, yaw);
    return path.string();
  };
  NodeHarness narrow("visual_histogram", {{"camera", camera("narrow", 45, 0)}});
  narrow.feed("objects", 0, one_box(0.0, 240, 100, 2));  // the leftmost column: 112.4°, bin 11
  narrow.run();
  const auto n = narrow.values<AngleHistogram>("histogram");
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NEAR(n[0].probability[11], 1.0, 1e-12);
  EXPECT_EQ(mask_of(n[0]), "000000111111000000");
  NodeHarness behind("visual_histogram", {{"camera", camera("behind", 60, 90)}});
  behind.feed("objects", 0, one_box(480.0, 240, 100, 2));  // 165°, bin 16
  behind.run();
  const auto b = behind.values<AngleHistogram>("histogram");
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].probability[16], 1.0, 1e-9);
  EXPECT_EQ(mask_of(b[0]), "000000000000000111");
}

TEST_F(VisualHistogram, DetectionsToHistogramCountsFacesOrWeighsThem) {
  NodeHarness count("detections_to_histogram", {{"camera", vision_test::kHeadCamera}});
  NodeHarness area("detections_to_histogram", {{"camera", vision_test::kHeadCamera}, {"weighting", "area"}});
  for (NodeHarness* h : {&count, &area}) {
    Detections d = one_box(vision_test::column_of_azimuth(65), 240, 3, 10);
    d.items.push_back(one_box(vision_test::column_of_azimuth(115), 240, 7, 30).items[0]);
    h->feed("detections", 0, d);
    h->run();
  }
  const auto c = count.values<AngleHistogram>("histogram"), a = area.values<AngleHistogram>("histogram");
  ASSERT_EQ(c.size(), 1u);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(c[0].probability[6], 0.5, 1e-12);
  EXPECT_NEAR(c[0].probability[11], 0.5, 1e-12);
  EXPECT_NEAR(a[0].probability[6], 100.0 / 1000.0, 1e-12);
  EXPECT_NEAR(a[0].probability[11], 900.0 / 1000.0, 1e-12);
}

// The branch as a pipeline through the real executor: image_sequence_source → proto_objects →
// visual_histogram → csv_sink, 2.5 s of frames at 10 Hz with the disc at 105° (bin 10).
TEST_F(VisualHistogram, TheBranchRunsAsAPipeline) {
  const auto frames = testing::fresh_temp_dir("branch_frames");
  for (int k = 0; k < 25; ++k)
    cv::imwrite((frames / cv::format("f%03d.png", k)).string(),
                vision_test::frame_with_skin_disc(vision_test::column_of_azimuth(105), 240, 28, k));
  const auto run = testing::run_yaml(fmt::format(R"(pipeline: visual_branch
nodes:
  camera: {{type: image_sequence_source, params: {{path: "{}", rate: 10}}}}
  objects: {{type: proto_objects, inputs: {{image: camera.image}}}}
  visual: {{type: visual_histogram, inputs: {{objects: objects.objects}}, params: {{camera: "{}"}}}}
  csv: {{type: csv_sink, inputs: {{in: visual.histogram}}, params: {{path: "${{out}}/histograms.csv", stream: visual}}}}
)",
                                                 frames.string(), vision_test::kHeadCamera));
  const auto lines = testing::read_lines(run.out / "histograms.csv");
  ASSERT_EQ(lines.size(), 4u) << run.files.at("histograms.csv");  // header, 1 s, 2 s, 3 s
  EXPECT_THAT(lines[1], ::testing::StartsWith("1,visual,0,0,0,0,0,0,0,0,0,0,1,0,"));
  EXPECT_THAT(lines[2], ::testing::StartsWith("2,visual,"));
  EXPECT_THAT(lines[3], ::testing::StartsWith("3,visual,"));
  EXPECT_THAT(lines[1], ::testing::HasSubstr("000000111111000000"));
}

// The same lens at half the resolution: the disc's column halves and its angle does not change. A
// 16:9 crop is another camera and is refused, naming both sizes.
TEST_F(VisualHistogram, AResizedVideoScalesToTheCalibrationAndAnotherAspectRatioFails) {
  const double truth = 105;
  NodeHarness objects("proto_objects", {{"calibration", "0"}, {"min_area", "100"}});
  for (int k = 0; k < 10; ++k) {
    cv::Mat half;
    cv::resize(vision_test::frame_with_skin_disc(vision_test::column_of_azimuth(truth), 240, 28, k), half, cv::Size(320, 240), 0, 0,
               cv::INTER_AREA);
    objects.feed("image", seconds_to_ns(0.1 * k), vision_test::image_of(half));
  }
  objects.run();
  ASSERT_EQ(objects.values<Detections>("objects").front().image_width, 320);
  NodeHarness hist("visual_histogram", {{"camera", vision_test::kHeadCamera}});
  for (const Packet& p : objects.outputs("objects")) hist.feed("objects", p);
  hist.run();
  const auto h = hist.values<AngleHistogram>("histogram");
  ASSERT_EQ(h.size(), 1u);
  EXPECT_GT(h[0].probability[static_cast<std::size_t>(truth / 10)], 0.9);

  NodeHarness wide("visual_histogram", {{"camera", vision_test::kHeadCamera}});
  Detections boxes = one_box(320, 180, 100);
  boxes.image_width = 640, boxes.image_height = 360;
  wide.feed("objects", 0, boxes);
  vision_test::expect_run_error(wide, "is 640×360, but param 'camera' ('" + std::string(vision_test::kHeadCamera) +
                                          "') is calibrated for 640×480, another aspect ratio");
}

TEST_F(VisualHistogram, AMissingCameraFileIsNamed) {
  NodeHarness h("visual_histogram", {{"camera", "/nonexistent/head_camera.yaml"}});
  h.feed("objects", 0, Detections{});
  vision_test::expect_run_error(h, "param 'camera'");
}

}  // namespace
}  // namespace percept
