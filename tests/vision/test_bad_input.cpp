// Bad input across the vision nodes: a missing file, an unreadable codec, zero-size frames, a
// grey-scale video where colour is needed, a camera index that does not exist, a missing or invalid
// cascade. Each is a clear error naming the parameter or input; none crashes.
#include <fmt/format.h>

#include <opencv2/videoio.hpp>

#include "vision_test_support.hpp"

namespace percept {
namespace {

using vision_test::expect_run_error;
using vision_test::VisionTest;

class BadVisionInput : public VisionTest {};

TEST_F(BadVisionInput, AMissingVideoFileIsNamed) {
  NodeHarness h("video_source", {{"source", "/nonexistent/video.avi"}});
  expect_run_error(h, "param 'source': '/nonexistent/video.avi' does not exist");
}

TEST_F(BadVisionInput, AFileThatIsNoVideoCannotBeOpened) {
  const auto dir = testing::fresh_temp_dir("codec");
  std::ofstream(dir / "noise.avi", std::ios::binary) << "RIFF\x10\0\0\0AVI LIST" << std::string(4000, '\x5a');
  std::ofstream(dir / "text.mp4") << "this is not a video\n";
  for (const std::string name : {"noise.avi", "text.mp4"}) {
    NodeHarness h("video_source", {{"source", (dir / name).string()}});
    try {
      h.run();
      ADD_FAILURE() << name;
    } catch (const std::exception& e) {
      EXPECT_THAT(e.what(), ::testing::AnyOf(::testing::HasSubstr("cannot open '" + (dir / name).string() + "' as video"),
                                             ::testing::HasSubstr("not one frame could be decoded")));
    }
    EXPECT_TRUE(h.outputs("image").empty());
  }
}

// A video cut short (an interrupted copy or recording) keeps its container's frame count: the frames
// that are there come out, with a warning that says how many were announced.
TEST_F(BadVisionInput, AVideoCutShortGivesTheFramesItHoldsAndSaysSo) {
  const auto dir = testing::fresh_temp_dir("cut_video");
  {
    cv::VideoWriter w((dir / "full.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 15, cv::Size(64, 48));
    for (int k = 0; k < 40; ++k) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(5 * k, 100, 200 - 4 * k)));
  }
  const std::string bytes = testing::read_file(dir / "full.avi");
  std::ofstream(dir / "cut.avi", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  NodeHarness cut("video_source", {{"source", (dir / "cut.avi").string()}});
  ::testing::internal::CaptureStderr();
  cut.run();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  const std::size_t frames = cut.outputs("image").size();
  EXPECT_GT(frames, 5u);
  EXPECT_LT(frames, 40u);
  EXPECT_THAT(warnings, ::testing::HasSubstr(fmt::format("ended after {} of the 40 frames its container announces", frames)));
  NodeHarness whole("video_source", {{"source", (dir / "full.avi").string()}});
  ::testing::internal::CaptureStderr();
  whole.run();
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), ::testing::Not(::testing::HasSubstr("cut short")));
  EXPECT_EQ(whole.outputs("image").size(), 40u);
}

// A frame whose data is damaged (a bad sector, a torn copy) fails to decode; the frames after it are
// still read, stamped by the container, so the damage costs those frames, not the rest of the file:
// one frame in the middle, the first three, or a stretch longer than 64 frames.
TEST_F(BadVisionInput, DamagedFramesAreSkippedAndTheFramesAfterThemKeepTheirTimes) {
  struct Case {
    int first, last;  // the damaged frames, of 100 at 10 fps
    const char* first_warning;
    const char* last_warning;
  };
  for (const Case c :
       {Case{20, 20, "is damaged after 1.9 s", "ended after 99 frames; 1 damaged stretch was skipped, the first after 1.9 s"},
        Case{0, 2, "is damaged at its start", "ended after 97 frames; 1 damaged stretch was skipped, the first at its start"},
        Case{10, 79, "is damaged after 0.9 s", "ended after 30 frames; 1 damaged stretch was skipped, the first after 0.9 s"}}) {
    SCOPED_TRACE(c.first_warning);
    const auto dir = testing::fresh_temp_dir("damaged_video");
    {
      cv::VideoWriter w((dir / "whole.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48));
      for (int k = 0; k < 100; ++k) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(2 * k + 20)));
    }
    // AVI keeps each MJPG frame in a "00dc" chunk: 4 bytes of id, 4 of size, then the JPEG. The
    // damaged frames' JPEGs are zeroed (no start-of-image marker), the chunk structure left intact.
    std::string bytes = testing::read_file(dir / "whole.avi");
    std::size_t chunk = bytes.find("movi");
    for (int k = 0; k <= c.last; ++k) {
      chunk = bytes.find("00dc", chunk + 4);
      ASSERT_NE(chunk, std::string::npos);
      if (k < c.first) continue;
      const std::uint32_t size = static_cast<unsigned char>(bytes[chunk + 4]) | static_cast<unsigned char>(bytes[chunk + 5]) << 8 |
                                 static_cast<unsigned char>(bytes[chunk + 6]) << 16;
      std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(chunk + 8), size, '\0');
    }
    std::ofstream(dir / "damaged.avi", std::ios::binary) << bytes;

    NodeHarness h("video_source", {{"source", (dir / "damaged.avi").string()}});
    ::testing::internal::CaptureStderr();
    h.run();
    const std::string warnings = ::testing::internal::GetCapturedStderr();
    const auto& out = h.outputs("image");
    ASSERT_EQ(out.size(), static_cast<std::size_t>(100 - (c.last - c.first + 1))) << warnings;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const int k = static_cast<int>(i) < c.first ? static_cast<int>(i) : static_cast<int>(i) + c.last - c.first + 1;
      EXPECT_NEAR(static_cast<double>(out[i].timestamp()), k * 1e8, 1e3) << "frame " << k;
      EXPECT_NEAR(cv::mean(out[i].get<Image>().pixels.input())[0], 2 * k + 20, 4) << "frame " << k;
    }
    EXPECT_THAT(warnings, ::testing::HasSubstr(std::string("damaged.avi' ") + c.first_warning + ": what could not be decoded was skipped"));
    EXPECT_THAT(warnings, ::testing::HasSubstr(c.last_warning));
    EXPECT_THAT(warnings, ::testing::Not(::testing::HasSubstr("cut short")));
  }
}

// opencv-doc's tree.avi counts 444 frames in its index, 376 of them empty "drop" chunks (a variable
// frame rate): 68 frames come out and reach the end of its 29.6 s, so it is not taken for cut short.
TEST_F(BadVisionInput, AnAviWithDroppedFramesIsNotTakenForCutShort) {
  const std::string tree = "/usr/share/doc/opencv-doc/examples/data/tree.avi";
  if (!std::filesystem::exists(tree)) GTEST_SKIP() << tree << " is absent (Debian package opencv-doc)";
  NodeHarness h("video_source", {{"source", tree}});
  ::testing::internal::CaptureStderr();
  h.run();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(h.outputs("image").size(), 68u) << warnings;
  EXPECT_GT(static_cast<double>(h.outputs("image").back().timestamp()), 29.4e9);
  EXPECT_THAT(warnings, ::testing::Not(::testing::HasSubstr("cut short"))) << warnings;
}

TEST_F(BadVisionInput, ACameraIndexThatDoesNotExist) {
  NodeHarness h("video_source", {{"source", "57"}});
  expect_run_error(h, "param 'source': camera index 57 cannot be opened");
}

TEST_F(BadVisionInput, ZeroSizeFramesAreRefusedByEveryImageNode) {
  for (const std::string type : {"proto_objects", "face_detector", "overlay_writer"}) {
    SCOPED_TRACE(type);
    std::map<std::string, std::string> params;
    if (type == "overlay_writer")
      params = {{"path", (testing::fresh_temp_dir("zero") / "o.avi").string()}, {"camera", vision_test::kHeadCamera}};
    NodeHarness h(type, params);
    h.feed("image", seconds_to_ns(0.5), vision_test::image_of(cv::Mat()));
    expect_run_error(h, "input 'image' at t = 0.5 s is an empty image (0×0)");
  }
}

TEST_F(BadVisionInput, GreyFramesWhereColourIsNeeded) {
  NodeHarness h("proto_objects");
  h.feed("image", 0, vision_test::image_of(cv::Mat(48, 64, CV_8UC1, cv::Scalar(90))));
  expect_run_error(h, "is a grey-scale image, and this node needs colour");
  // The face detector works on grey frames.
  NodeHarness faces("face_detector");
  faces.feed("image", 0, vision_test::image_of(cv::Mat(48, 64, CV_8UC1, cv::Scalar(90))));
  faces.run();
  EXPECT_EQ(faces.outputs("faces").size(), 1u);
}

TEST_F(BadVisionInput, FramesTooFarApartForTheCalibrationNameIt) {
  // Frames every 2 s (a time-lapse), the threshold measured over the first 0.5 s: the first frame is
  // held until the next one, later than the node may stamp it.
  NodeHarness h("proto_objects", {{"calibration", "0.5"}});
  for (int k = 0; k < 3; ++k)
    h.feed("image", seconds_to_ns(2.0 * k), vision_test::image_of(cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 120, 200))));
  expect_run_error(h, "the frame at 2 s comes 2 s after the first one, but parameter 'calibration' (0.5 s) holds frames for at most");
  expect_run_error(h, "expected calibration of at least 1 s");
}

TEST_F(BadVisionInput, AMissingOrInvalidCascadeIsAnErrorAtOpen) {
  NodeHarness missing("face_detector", {{"cascade", "/nonexistent/cascade.xml"}});
  expect_run_error(missing, "param 'cascade': the cascade file '/nonexistent/cascade.xml' does not exist");
  const auto bad = testing::fresh_temp_dir("cascade") / "bad.xml";
  std::ofstream(bad) << "<?xml version=\"1.0\"?>\n<opencv_storage><nothing/></opencv_storage>\n";
  NodeHarness invalid("face_detector", {{"cascade", bad.string()}});
  expect_run_error(invalid, "param 'cascade': '" + bad.string() + "' is not a valid OpenCV cascade");
}

TEST_F(BadVisionInput, AnEmptyFolderOrGlobIsNamed) {
  const auto dir = testing::fresh_temp_dir("empty_sequence");
  NodeHarness h("image_sequence_source", {{"path", dir.string()}});
  expect_run_error(h, "param 'path': '" + dir.string() + "' names no image");
}

// Refused with the other parameters, before any node opens (and truncates its outputs).
TEST_F(BadVisionInput, AnOverlayVideoOfAnotherKindIsRefusedBeforeTheRun) {
  NodeHarness h("overlay_writer", {{"path", "/tmp/o.txt"}, {"camera", vision_test::kHeadCamera}});
  try {
    h.run();
    FAIL() << "an overlay path ending in .txt was accepted";
  } catch (const InvalidPipeline& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'/tmp/o.txt' does not end in .mp4 or .avi: expected a path ending in .mp4 or .avi"));
  }
}

TEST_F(BadVisionInput, AnUnwritableOverlayVideoIsNamed) {
  NodeHarness h("overlay_writer", {{"path", "/proc/percept_cannot_write/o.avi"}, {"camera", vision_test::kHeadCamera}});
  h.feed("image", 0, vision_test::image_of(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128))));
  expect_run_error(h, "param 'path': cannot create the folder '/proc/percept_cannot_write' for the video");
}

}  // namespace
}  // namespace percept
