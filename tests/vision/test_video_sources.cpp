// video_source and image_sequence_source: videos written here with cv::VideoWriter (MJPG AVI, mp4v MP4,
// H.264 MKV when an encoder is there) come back with every frame, in order, stamped from the container
// at k / fps (MKV to the millisecond); `timestamps: fps` restamps; sizes and colour are converted; a GStreamer pipeline ends
// cleanly, and the same pipeline declared live is a camera that vanished.
#include <opencv2/videoio.hpp>

#include "skin_model.hpp"
#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::VisionTest;

class VideoSources : public VisionTest {};

// Frame k is uniformly grey at level 4k + 20 (a value MJPG keeps within a few levels), 320×240.
std::filesystem::path write_video(const std::string& name, int fourcc, int frames, double fps, bool colour = true) {
  const auto path = testing::fresh_temp_dir("video") / name;
  cv::VideoWriter w(path.string(), fourcc, fps, cv::Size(320, 240), colour);
  if (!w.isOpened()) return {};
  for (int k = 0; k < frames; ++k) {
    cv::Mat f(240, 320, colour ? CV_8UC3 : CV_8UC1, cv::Scalar::all(4 * k + 20));
    w.write(f);
  }
  return path;
}

TEST_F(VideoSources, VideosRoundTripWithEveryFrameStampedByTheContainer) {
  struct Case {
    const char* name;
    int fourcc;
    double tolerance_ns;  // Matroska stores times to the millisecond
  };
  for (const Case c : {Case{"clip.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 1e3},
                       Case{"clip.mp4", cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 1e3},
                       Case{"clip.mkv", cv::VideoWriter::fourcc('H', '2', '6', '4'), 0.5e6}}) {
    SCOPED_TRACE(c.name);
    const auto path = write_video(c.name, c.fourcc, 45, 30);
    if (path.empty()) {
      if (std::string(c.name) == "clip.mkv") continue;  // H.264 encoding is optional in OpenCV builds
      FAIL() << "OpenCV cannot write " << c.name;
    }
    NodeHarness h("video_source", {{"source", path.string()}});
    ::testing::internal::CaptureStderr();
    h.run();
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "an intact video is neither damaged nor cut short";
    const auto& out = h.outputs("image");
    ASSERT_EQ(out.size(), 45u);
    for (std::size_t k = 0; k < out.size(); ++k) {
      EXPECT_NEAR(static_cast<double>(out[k].timestamp()), static_cast<double>(k) * 1e9 / 30, c.tolerance_ns) << "frame " << k;
      const Image& img = out[k].get<Image>();
      EXPECT_EQ(img.capture_time, out[k].timestamp());
      ASSERT_EQ(img.pixels.size(), cv::Size(320, 240));
      ASSERT_EQ(img.pixels.channels(), 3);
      EXPECT_NEAR(cv::mean(img.pixels.input())[1], 4.0 * static_cast<double>(k) + 20, 4) << "frame " << k << " out of order?";
    }
  }
}

TEST_F(VideoSources, FpsTimestampsSizeAndGreyConversion) {
  const auto path = write_video("clip.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 12, 30);
  NodeHarness h("video_source", {{"source", path.string()},
                                 {"timestamps", "fps"},
                                 {"fps", "10"},
                                 {"width", "160"},
                                 {"height", "100"},
                                 {"color", "gray"},
                                 {"max_frames", "7"}});
  h.run();
  const auto& out = h.outputs("image");
  ASSERT_EQ(out.size(), 7u);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].timestamp(), static_cast<Timestamp>(k) * 100'000'000);
    EXPECT_EQ(out[k].get<Image>().pixels.size(), cv::Size(160, 100));
    EXPECT_EQ(out[k].get<Image>().pixels.channels(), 1);
  }
}

TEST_F(VideoSources, AGreyVideoIsExpandedToBgrAndFindsNoSkin) {
  const auto path = write_video("grey.avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 5, 30, false);
  ASSERT_FALSE(path.empty());
  NodeHarness h("video_source", {{"source", path.string()}});
  h.run();
  ASSERT_EQ(h.outputs("image").size(), 5u);
  const Image& frame = h.outputs("image")[4].get<Image>();
  ASSERT_EQ(frame.pixels.channels(), 3);
  // R = G = B: neutral chroma, which the skin model never takes for skin.
  double lo = 0, hi = 0;
  cv::minMaxLoc(vision::SkinModel().likelihood(frame.pixels.clone()), &lo, &hi);
  EXPECT_EQ(hi, 0.0);
}

const char* kTestPattern =
    "videotestsrc num-buffers=30 ! video/x-raw,width=320,height=240,framerate=30/1 ! videoconvert ! appsink sync=false";

TEST_F(VideoSources, AGStreamerPipelineEndsCleanly) {
  NodeHarness h("video_source", {{"source", kTestPattern}});
  h.run();
  const auto& out = h.outputs("image");
  ASSERT_EQ(out.size(), 30u);
  for (std::size_t k = 0; k < out.size(); ++k)
    EXPECT_EQ(out[k].timestamp(), std::llround(static_cast<double>(k) * 1e9 / 30)) << "stamped frame / fps (30 from the caps)";
  EXPECT_EQ(out[0].get<Image>().pixels.size(), cv::Size(320, 240));
}

TEST_F(VideoSources, ALiveSourceThatStopsDeliveringIsAClearError) {
  NodeHarness h("video_source", {{"source", kTestPattern}, {"live", "yes"}});
  vision_test::expect_run_error(h, "stopped delivering frames after 30 frames (disconnected?)");
  EXPECT_EQ(h.outputs("image").size(), 30u) << "the frames before it were delivered";
}

TEST_F(VideoSources, AnImageSequenceFromAFolderOrAGlobAtItsRate) {
  const auto dir = testing::fresh_temp_dir("sequence");
  for (int k = 0; k < 6; ++k)
    cv::imwrite((dir / ("f" + std::to_string(k) + ".png")).string(), cv::Mat(40, 60, CV_8UC3, cv::Scalar::all(30 * k)));
  std::ofstream(dir / "notes.txt") << "not an image";
  NodeHarness folder("image_sequence_source", {{"path", dir.string()}, {"rate", "4"}});
  folder.run();
  const auto& out = folder.outputs("image");
  ASSERT_EQ(out.size(), 6u);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].timestamp(), static_cast<Timestamp>(k) * 250'000'000);
    EXPECT_NEAR(cv::mean(out[k].get<Image>().pixels.input())[0], 30.0 * static_cast<double>(k), 1e-9);
  }
  NodeHarness glob("image_sequence_source", {{"path", (dir / "f[2-4].png").string()}});
  glob.run();
  EXPECT_EQ(glob.outputs("image").size(), 3u);
}

}  // namespace
}  // namespace percept
