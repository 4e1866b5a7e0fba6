// Bad input across the vision nodes: a missing file, an unreadable codec, zero-size frames, a
// grey-scale video where colour is needed, a camera index that does not exist, a missing or invalid
// cascade. Each is a clear error naming the parameter or input; none crashes.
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

TEST_F(BadVisionInput, AnUnwritableOverlayVideoIsNamed) {
  NodeHarness h("overlay_writer", {{"path", "/proc/percept_cannot_write/o.txt"}, {"camera", vision_test::kHeadCamera}});
  expect_run_error(h, "must end in .mp4 or .avi");
}

}  // namespace
}  // namespace percept
