// overlay_writer: the video comes back with every frame, the fused estimate is a red circle at the
// column of its azimuth, faces are blue circles, the histogram strips are along the bottom, the stills
// are written every `still_every` seconds, and the shared input frames are left untouched; for a
// ceiling view, tracks, ground truth and both particle clouds (the robot's with headings).
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::VisionTest;

class OverlayWriter : public VisionTest {};

bool reddish(const cv::Vec3b& p) { return p[2] > 150 && p[1] < 100 && p[0] < 100; }
bool bluish(const cv::Vec3b& p) { return p[0] > 150 && p[1] < 100 && p[2] < 100; }

TEST_F(OverlayWriter, DrawsTheEstimateFacesAndStripsOnACopy) {
  const auto dir = testing::fresh_temp_dir("overlay");
  NodeHarness h("overlay_writer",
                {{"path", (dir / "overlay.avi").string()}, {"camera", vision_test::kHeadCamera}, {"fps", "10"}, {"still_every", "0.5"}});
  std::vector<Image> fed;
  for (int k = 0; k < 10; ++k) {
    fed.push_back(vision_test::image_of(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
    h.feed("image", seconds_to_ns(0.1 * k), fed.back());
  }
  DirectionEstimate e;
  e.azimuth_head_deg = 75;  // u = 468
  h.feed("estimate", 0, e);
  Detections faces;
  faces.items.push_back({{120, 200, 60, 60}, 5, "face"});
  h.feed("faces", 0, faces);
  AngleHistogram visual = AngleHistogram::uniform();
  visual.probability[7] = 1;
  visual.has_evidence = true;
  h.feed("visual", 0, visual);
  AngleHistogram audio = AngleHistogram::uniform(), fused = AngleHistogram::uniform();
  audio.probability[3] = 1;
  fused.probability[12] = 1;
  audio.has_evidence = fused.has_evidence = true;
  h.feed("audio", 0, audio);
  h.feed("fused", 0, fused);
  h.run();

  cv::VideoCapture cap((dir / "overlay.avi").string());
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat first, f;
  while (cap.read(f)) {
    if (frames++ == 0) first = f.clone();
  }
  EXPECT_EQ(frames, 10);
  ASSERT_FALSE(first.empty());
  // The red ring (radius 480/16 = 30) around column 468, row 240; the blue ring (radius 30) around (150, 230).
  EXPECT_TRUE(reddish(first.at<cv::Vec3b>(240, 468 + 30)) || reddish(first.at<cv::Vec3b>(240, 468 + 29)));
  EXPECT_TRUE(reddish(first.at<cv::Vec3b>(240 - 30, 468)) || reddish(first.at<cv::Vec3b>(240 - 29, 468)));
  EXPECT_FALSE(reddish(first.at<cv::Vec3b>(240, 468)));
  EXPECT_TRUE(bluish(first.at<cv::Vec3b>(230, 150 - 30)) || bluish(first.at<cv::Vec3b>(230, 150 - 29)));
  // Three strips of 480/12 = 40 rows from the bottom up: fused (red), visual (yellow), audio (green).
  // Bin b spans x = (180 − edge_{b+1})/180·640 … (180 − edge_b)/180·640: the fused bin 12 (120°–130°)
  // 178 … 213, the visual bin 7 (70°–80°) 355 … 391, the audio bin 3 (30°–40°) 497 … 533.
  const cv::Vec3b fused_bar = first.at<cv::Vec3b>(475, 195), visual_bar = first.at<cv::Vec3b>(435, 373),
                  audio_bar = first.at<cv::Vec3b>(395, 515);
  EXPECT_TRUE(reddish(fused_bar)) << fused_bar;
  EXPECT_GT(visual_bar[1], 150);
  EXPECT_GT(visual_bar[2], 150);
  EXPECT_LT(visual_bar[0], 100);
  EXPECT_GT(audio_bar[1], 150);
  EXPECT_LT(audio_bar[2], 100);
  EXPECT_LT(audio_bar[0], 100);
  // Elsewhere in a strip, no bar: the grey frame darkened behind it (128 × 0.35).
  for (const cv::Point at : {cv::Point(373, 475), cv::Point(515, 435), cv::Point(195, 395)})
    EXPECT_LT(first.at<cv::Vec3b>(at)[1], 80) << "a bar where its strip has no mass, at " << at;
  // The time in white at the top left (t = 0.000 s in the first frame).
  cv::Mat text_grey;
  cv::cvtColor(first(cv::Rect(0, 0, 160, 24)), text_grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(text_grey > 220), 40) << "no time stamp drawn";
  for (const Image& img : fed) EXPECT_EQ(cv::mean(img.pixels.input()), cv::Scalar(128, 128, 128, 0)) << "the shared frame was drawn on";
  std::vector<std::string> stills;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".png") stills.push_back(entry.path().filename().string());
  std::sort(stills.begin(), stills.end());
  EXPECT_THAT(stills, ::testing::ElementsAre("overlay_000000.000.png", "overlay_000000.500.png"));
}

TEST_F(OverlayWriter, DrawsTracksTruthAndBothParticleClouds) {
  const auto dir = testing::fresh_temp_dir("overlay_tracks");
  NodeHarness h("overlay_writer",
                {{"path", (dir / "ceiling.avi").string()}, {"camera", vision_test::kHeadCamera}, {"fps", "15"}, {"still_every", "1"}});
  h.feed("image", 0, vision_test::image_of(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
  h.feed("particles", 0, ParticleSet{{Particle{100, 100, 0, 1}}, "image"});
  h.feed("robot_particles", 0, ParticleSet{{Particle{300, 200, 0, 1}, Particle{500, 200, M_PI / 2, 1}}, "image"});
  h.feed("tracks", 0, Tracks{{Track{1, Box{400, 300, 40, 40}, 0.9}}});
  h.feed("truth", 0, Tracks{{Track{1, Box{100, 300, 40, 40}, 1.0}}});
  h.run();
  const cv::Mat still = cv::imread((dir / "ceiling_000000.000.png").string());  // PNG: the exact pixels
  ASSERT_FALSE(still.empty());
  EXPECT_EQ(still.at<cv::Vec3b>(100, 100), cv::Vec3b(0, 220, 255)) << "the person's particle, yellow";
  // The robot's particles, cyan, each with a 6-px line along its heading: +u for 0, up (-v) for pi/2.
  EXPECT_EQ(still.at<cv::Vec3b>(200, 305), cv::Vec3b(255, 220, 0));
  EXPECT_EQ(still.at<cv::Vec3b>(195, 500), cv::Vec3b(255, 220, 0));
  EXPECT_EQ(still.at<cv::Vec3b>(205, 500), cv::Vec3b(128, 128, 128)) << "nothing behind a heading";
  EXPECT_TRUE(reddish(still.at<cv::Vec3b>(320, 400))) << "the track's box edge";
  EXPECT_EQ(still.at<cv::Vec3b>(320, 420), cv::Vec3b(128, 128, 128)) << "inside the box";
  const cv::Vec3b truth = still.at<cv::Vec3b>(320, 100);
  EXPECT_GT(truth[1], 150) << "the ground-truth box edge, green";
  EXPECT_LT(truth[2], 100);
}

TEST_F(OverlayWriter, WritesMp4) {
  const auto path = testing::fresh_temp_dir("overlay_mp4") / "o.mp4";
  NodeHarness h("overlay_writer", {{"path", path.string()}, {"camera", vision_test::kHeadCamera}});
  for (int k = 0; k < 5; ++k)
    h.feed("image", seconds_to_ns(k / 30.0), vision_test::image_of(cv::Mat(240, 320, CV_8UC3, cv::Scalar(10, 20, 30))));
  h.run();
  cv::VideoCapture cap(path.string());
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_COUNT), 5);
}

// The encoders crop odd sizes and write nothing for tiny frames: an odd frame gains one black column
// and row (every pixel kept), a tiny one is refused.
TEST_F(OverlayWriter, AnOddFrameSizeIsPaddedNotCroppedAndATinyOneIsRefused) {
  for (const std::string ext : {".avi", ".mp4"}) {
    SCOPED_TRACE(ext);
    const auto path = testing::fresh_temp_dir("overlay_odd") / ("o" + ext);
    NodeHarness h("overlay_writer", {{"path", path.string()}, {"camera", vision_test::kHeadCamera}});
    for (int k = 0; k < 3; ++k)
      h.feed("image", seconds_to_ns(k / 30.0), vision_test::image_of(cv::Mat(239, 321, CV_8UC3, cv::Scalar(200, 200, 200))));
    h.run();
    cv::VideoCapture cap(path.string());
    ASSERT_TRUE(cap.isOpened());
    cv::Mat first;
    ASSERT_TRUE(cap.read(first));
    EXPECT_EQ(first.cols, 322);
    EXPECT_EQ(first.rows, 240);
    // MJPG and MPEG-4 blur edges a little: read the last real column and row, and the padding, inside.
    EXPECT_GT(cv::mean(first(cv::Rect(316, 0, 5, 239)))[0], 150) << "column 320, the last real one, is kept";
    EXPECT_GT(cv::mean(first(cv::Rect(0, 234, 321, 5)))[0], 150) << "row 238, the last real one, is kept";
    EXPECT_LT(cv::mean(first(cv::Rect(321, 0, 1, 230)))[0], 100) << "column 321 is the black padding";
    EXPECT_LT(cv::mean(first(cv::Rect(0, 239, 310, 1)))[0], 100) << "row 239 is the black padding";
  }
  NodeHarness tiny("overlay_writer",
                   {{"path", (testing::fresh_temp_dir("overlay_tiny") / "o.avi").string()}, {"camera", vision_test::kHeadCamera}});
  tiny.feed("image", 0, vision_test::image_of(cv::Mat(1, 1, CV_8UC3, cv::Scalar(0, 0, 0))));
  vision_test::expect_run_error(tiny, "the frame at t = 0 s is 1×1: the video encoders need frames of at least 16×16");
}

// The estimate's column comes from the camera: a 16:9 video through a 4:3 calibration would put it in
// the wrong place, so it is refused; with only boxes to draw, the camera is not used and any size goes.
TEST_F(OverlayWriter, AnEstimateOnAVideoOfAnotherAspectRatioIsRefused) {
  const auto dir = testing::fresh_temp_dir("overlay_aspect");
  NodeHarness h("overlay_writer", {{"path", (dir / "overlay.avi").string()}, {"camera", vision_test::kHeadCamera}});
  h.feed("image", 0, vision_test::image_of(cv::Mat(360, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
  h.feed("estimate", 0, DirectionEstimate{});
  vision_test::expect_run_error(h, "is 640×360, but param 'camera'");

  NodeHarness boxes_only("overlay_writer", {{"path", (dir / "boxes.avi").string()}, {"camera", vision_test::kHeadCamera}});
  boxes_only.feed("image", 0, vision_test::image_of(cv::Mat(360, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
  boxes_only.feed("faces", 0, Detections{});
  boxes_only.run();
  EXPECT_TRUE(std::filesystem::exists(dir / "boxes.avi"));
}

}  // namespace
}  // namespace percept
