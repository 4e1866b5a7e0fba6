// Packets and the standard message types.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "percept/angles.hpp"
#include "percept/messages.hpp"
#include "percept/packet.hpp"
#include "percept/text_quoting.hpp"

namespace percept {
namespace {

TEST(Packet, ConsumersShareOneImmutablePayload) {
  Packet p = Packet::make(10, Event{"name", "detail"});
  Packet copy = p;
  EXPECT_EQ(copy.raw(), p.raw());
  static_assert(std::is_same_v<decltype(p.get<Event>()), const Event&>, "payloads are read-only");
  EXPECT_EQ(p.at(20).raw(), p.raw());
  EXPECT_EQ(p.at(20).timestamp(), 20);
}

TEST(Packet, ReadingTheWrongTypeNamesBothTypes) {
  Packet p = Packet::make(0, Flag{true});
  try {
    (void)p.get<Event>();
    FAIL();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "packet holds Flag, read as Event");
  }
  EXPECT_TRUE(p.holds<Flag>());
  EXPECT_FALSE(Packet().holds<Flag>());
}

TEST(Image, PixelsAreReadOnlyAndCloneGivesAWritableCopy) {
  cv::Mat m(4, 4, CV_8UC1, cv::Scalar(7));
  Packet p = Packet::make(0, Image{ReadOnlyMat(std::move(m)), 0, "head"});
  const Image& img = p.get<Image>();
  static_assert(std::is_same_v<decltype(img.pixels.at<uchar>(0, 0)), const uchar&>);
  cv::Mat drawn = img.pixels.clone();
  cv::rectangle(drawn, cv::Rect(0, 0, 2, 2), cv::Scalar(255), cv::FILLED);
  EXPECT_EQ(img.pixels.at<uchar>(0, 0), 7) << "drawing on the clone leaves the shared frame alone";
  cv::Mat sum;
  cv::add(img.pixels.input(), img.pixels.input(), sum);
  EXPECT_EQ(sum.at<uchar>(3, 3), 14);
}

TEST(AngleHistogram, EighteenTenDegreeBinsWithTheLastClosedAt180) {
  auto h = AngleHistogram::uniform();
  ASSERT_EQ(h.bins(), 18);
  EXPECT_DOUBLE_EQ(h.centre_deg(0), 5.0);
  EXPECT_DOUBLE_EQ(h.centre_deg(17), 175.0);
  EXPECT_EQ(h.bin_of(0.0), 0);
  EXPECT_EQ(h.bin_of(9.999), 0);
  EXPECT_EQ(h.bin_of(10.0), 1);
  EXPECT_EQ(h.bin_of(180.0), 17);
  EXPECT_EQ(h.bin_of(180.5), -1);
  EXPECT_EQ(h.bin_of(-0.1), -1);
  EXPECT_FALSE(h.has_evidence) << "a new histogram says 'no evidence', never a flat vector";
}

TEST(DirectionEstimate, BodyAzimuthIsHeadAzimuthPlusPanWrapped) {
  DirectionEstimate d;
  d.azimuth_head_deg = 170;
  d.set_head_pan(30);
  EXPECT_DOUBLE_EQ(*d.azimuth_body_deg, -160.0);
  d.set_head_pan(-80);
  EXPECT_DOUBLE_EQ(*d.azimuth_body_deg, 90.0);
  EXPECT_DOUBLE_EQ(wrap_deg(-180), 180.0);
}

TEST(Angles, DegreesAheadIsCounterClockwiseInZeroTo360) {
  EXPECT_DOUBLE_EQ(degrees_ahead(150, 210), 60.0);
  EXPECT_DOUBLE_EQ(degrees_ahead(150, -150), 60.0) << "across ±180°";
  EXPECT_DOUBLE_EQ(degrees_ahead(210, 150), 300.0);
  EXPECT_LT(degrees_ahead(0.1 + 0.2, 0.3), 360.0) << "a rounding below zero is not a full turn";
  EXPECT_LT(degrees_ahead(10, 10 - 1e-15), 360.0);
}

TEST(Time, SecondsAreFormattedExactly) {
  EXPECT_EQ(format_seconds(0), "0");
  EXPECT_EQ(format_seconds(1'250'000'000), "1.25");
  EXPECT_EQ(format_seconds(1), "0.000000001");
  EXPECT_EQ(format_seconds(-500'000'000), "-0.5");
  EXPECT_EQ(seconds_to_ns(0.1), 100'000'000);
  EXPECT_EQ(seconds_to_ns(-0.1), -100'000'000);
}

TEST(Time, SampleTimesAreRoundedDownAndDoNotOverflow) {
  EXPECT_EQ(sample_time(0, 16000), 0);
  EXPECT_EQ(sample_time(1, 16000), 62'500);
  EXPECT_EQ(sample_time(1, 44100), 22'675);  // 22675.73 ns
  EXPECT_EQ(sample_time(44100, 44100), kNanosPerSecond);
  // A year at 48 kHz: 1.5e12 samples, whose product with 1e9 is beyond 64 bits.
  const std::int64_t year = 365LL * 86'400 * 48'000;
  EXPECT_EQ(sample_time(year, 48'000), 365LL * 86'400 * kNanosPerSecond);
}

// RFC 8259 §7: quote, backslash and the control characters below 0x20 must be escaped; RFC 4180 §2:
// a cell holding a comma, a quote or a line break is enclosed in quotes, its quotes doubled.
TEST(TextQuoting, JsonAndCsvEscapeWhatTheirStandardsRequire) {
  EXPECT_EQ(json_quote("plain"), R"("plain")");
  EXPECT_EQ(json_quote(R"(say "hi" \ bye)"), R"("say \"hi\" \\ bye")");
  EXPECT_EQ(json_quote("a\tb\nc\rd"), R"("a\tb\nc\rd")");
  EXPECT_EQ(json_quote(std::string("\x01\x1f", 2)), R"("\u0001\u001f")");
  EXPECT_EQ(json_quote("héllo"), "\"héllo\"");  // UTF-8 passes through
  EXPECT_EQ(csv_quote("plain"), "plain");
  EXPECT_EQ(csv_quote("a,b"), R"("a,b")");
  EXPECT_EQ(csv_quote(R"(say "hi")"), R"("say ""hi""")");
  EXPECT_EQ(csv_quote("two\nlines"), "\"two\nlines\"");
}

TEST(MessageTypes, ListMessagesAreMarkedAndPlainOnesAreNot) {
  EXPECT_TRUE(message_type<Detections>().is_list);
  EXPECT_TRUE(message_type<Tracks>().is_list);
  EXPECT_TRUE(message_type<ParticleSet>().is_list);
  EXPECT_FALSE(message_type<AngleHistogram>().is_list);
  EXPECT_EQ(message_type<AudioFrame>().name, "AudioFrame");
}

}  // namespace
}  // namespace percept
