// The MOTChallenge text format: what a valid line means, and errors that name the file, the line
// and what was expected.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tracking/mot_file.hpp"

namespace percept::tracking {
namespace {

using ::testing::HasSubstr;

std::string error_of(std::string_view text) {
  try {
    parse_mot(text, "gt.txt");
  } catch (const MotFormatError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MotFile, ReadsTenColumnsAndDefaultsTheOptionalOnes) {
  const auto rows = parse_mot("1,3,113.84,274.5,57.307,130.05,-1,-1,-1,-1\n\n 2 , 4 , 1, 2, 3, 4\r\n", "test.txt");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].frame, 1);
  EXPECT_EQ(rows[0].id, 3);
  EXPECT_DOUBLE_EQ(rows[0].box.x, 113.84);
  EXPECT_DOUBLE_EQ(rows[0].box.y, 274.5);
  EXPECT_DOUBLE_EQ(rows[0].box.width, 57.307);
  EXPECT_DOUBLE_EQ(rows[0].box.height, 130.05);
  EXPECT_DOUBLE_EQ(rows[0].confidence, -1);
  EXPECT_EQ(rows[1].frame, 2);
  EXPECT_EQ(rows[1].id, 4);
  EXPECT_DOUBLE_EQ(rows[1].box.height, 4);
  EXPECT_DOUBLE_EQ(rows[1].confidence, 1) << "a six-column line is a certain box";
  EXPECT_DOUBLE_EQ(rows[1].x, -1);
}

TEST(MotFile, ErrorsNameTheFileTheLineAndWhatWasExpected) {
  EXPECT_EQ(error_of("1,1,1,1,1,1\n1,2,abc,1,1,1\n"), "gt.txt:2: field 3 (left): expected a number, got 'abc'");
  EXPECT_THAT(error_of("1,1,1,1,1,1\n\n1,2,3,4\n"), HasSubstr("gt.txt:3: expected at least 6 comma-separated numbers"));
  EXPECT_THAT(error_of("1,1,1,1,1,1\n\n1,2,3,4\n"), HasSubstr("got 4: '1,2,3,4'"));
  EXPECT_THAT(error_of("0,1,1,1,1,1\n"), HasSubstr("gt.txt:1: frame must be 1 or more"));
  EXPECT_EQ(error_of("1,1.5,1,1,1,1\n"), "gt.txt:1: field 2 (id): expected a whole number, got '1.5'");
  EXPECT_THAT(error_of("1,1,1,1,-2,1\n"), HasSubstr("gt.txt:1: width must not be negative, got '-2'"));
  EXPECT_EQ(error_of("1,1,1,1,1,1,,\n"), "gt.txt:1: field 7 (conf) is empty; expected a number");
  EXPECT_EQ(error_of("3,7,1,1,1,1\n4,7,1,1,1,1\n3,7,2,2,2,2\n"), "gt.txt:3: id 7 appears twice in frame 3 (first on line 1)");
}

TEST(MotFile, MissingFileIsNamed) {
  try {
    read_mot_file("/nonexistent/gt.txt");
    FAIL() << "no error";
  } catch (const MotFormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'/nonexistent/gt.txt'"));
  }
}

TEST(MotFile, WrittenLinesReadBackToTheSameRows) {
  const MotRow row{12, 5, Box{1.25, 300.5, 0.1, 88}, 0.75};
  const std::string line = format_mot_row(row);
  EXPECT_EQ(line, "12,5,1.25,300.5,0.1,88,0.75,-1,-1,-1");
  const auto back = parse_mot(line, "x");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].frame, 12);
  EXPECT_EQ(back[0].box.x, 1.25);
  EXPECT_EQ(back[0].box.width, 0.1);
  EXPECT_EQ(back[0].confidence, 0.75);
}

TEST(MotFile, FrameOneIsAtTimeZeroAndFramesAreOnePeriodApart) {
  EXPECT_EQ(mot_frame_time(1, 25), 0);
  EXPECT_EQ(mot_frame_time(26, 25), kNanosPerSecond);
  EXPECT_EQ(mot_frame_time(2, 30), 33'333'333);
  for (int f = 1; f < 10000; f += 7) EXPECT_EQ(mot_frame_at(mot_frame_time(f, 29.97), 29.97), f);
  EXPECT_NEAR(std::fabs(mot_frame_offset(20'000'000, 25)), 0.5, 1e-12) << "20 ms is half a frame at 25 fps";
}

TEST(MotFile, GroupsRowsByFrameInIncreasingOrder) {
  const auto frames = group_by_frame(parse_mot("3,1,0,0,1,1\n1,1,0,0,1,1\n3,2,0,0,1,1\n", "x"));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames.begin()->first, 1);
  ASSERT_EQ(frames.at(3).size(), 2u);
  EXPECT_EQ(frames.at(3)[1].id, 2);
}

}  // namespace
}  // namespace percept::tracking
