// Face-detector scoring of `percept eval` (apps/percept/eval_faces.hpp) on hand-made boxes whose
// IoUs are worked out by hand, and its bad-input errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "eval_faces.hpp"
#include "pipeline_runner.hpp"

namespace {

using namespace percept::cli;
using ::testing::HasSubstr;

class EvalFaces : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = percept::testing::fresh_temp_dir("eval_faces");
    // Three video frames at 10 fps.
    std::ofstream(dir_ / "truth.csv") << "t,speaker_azimuth_head_deg,speaker_elevation_head_deg,speaker_azimuth_body_deg,speaking,in_view,"
                                         "head_pan_deg\n0,90,0,90,0,1,0\n0.1,90,0,90,0,1,0\n0.2,90,0,90,0,1,0\n";
    // Frame 0: two faces; frame 1: one face; frame 2: none.
    std::ofstream(dir_ / "faces.csv") << "frame,id,x,y,w,h\n0,1,0,0,10,10\n0,2,100,100,20,20\n1,1,0,0,10,10\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path detections(const std::string& rows) {
    std::ofstream(dir_ / "detections.csv") << "t,x,y,width,height,score,label\n" << rows;
    return dir_ / "detections.csv";
  }
  std::filesystem::path dir_;
};

TEST_F(EvalFaces, MatchesOneToOneAtHalfIoUAndCountsTheRest) {
  // Frame 0: a box shifted by 2 px on a 10×10 face (IoU 80/120 = 0.667, a match) and a second box
  // on the same face with a lower score (the face is taken: a false positive); the 20×20 face is
  // missed. Frame 1: a 10×5 box inside the face (IoU 0.5 exactly, a match). Frame 2: a detection
  // where there is no face.
  const auto file = detections("0,2,0,10,10,0.9,face\n0,0,1,10,10,0.5,face\n0.1,0,0,10,5,0.7,face\n0.2,50,50,10,10,0.8,face\n");
  const FaceScore s = score_faces(file, dir_);
  EXPECT_EQ(s.frames, 3);
  EXPECT_EQ(s.true_faces, 3);
  EXPECT_EQ(s.detections, 4);
  EXPECT_EQ(s.matched, 2);
  EXPECT_DOUBLE_EQ(s.recall(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.precision(), 0.5);
}

TEST_F(EvalFaces, TheHigherScoreTakesTheFaceFirst) {
  // Both boxes overlap the face enough; only the surer one is a match, whatever the file's order.
  const auto file = detections("0,0,3,10,10,0.2,face\n0,1,0,10,10,0.9,face\n");
  const FaceScore s = score_faces(file, dir_);
  EXPECT_EQ(s.matched, 1);
  EXPECT_EQ(s.detections, 2);
}

TEST_F(EvalFaces, BadFilesAreErrorsAtTheirPosition) {
  EXPECT_THAT([&] { score_faces(detections("0.15,0,0,10,10,0.5,face\n"), dir_); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("detections.csv:2:1: t = 0.15 s is the time of no video frame")));
  EXPECT_THAT([&] { score_faces(detections("0,0,x,10,10,0.5,face\n"), dir_); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("detections.csv:2:5: y must be a number, got 'x'")));
  std::ofstream(dir_ / "faces.csv") << "frame,id,x,y,w\n";
  EXPECT_THAT([&] { score_faces(detections(""), dir_); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("faces.csv:1:1: no `h` column")));
  std::ofstream(dir_ / "faces.csv") << "frame,id,x,y,w,h\n7,1,0,0,1,1\n";
  EXPECT_THAT([&] { score_faces(detections(""), dir_); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("faces.csv:2:1: frame must be a video frame 0..2")));
}

}  // namespace
