// Serialization of messages: every standard type survives a round trip field for field (edge cases
// included: empty lists, absent optionals, NaN, extreme values, every pixel depth); damaged bytes are
// refused with SerializationError, never read out of bounds; plugins add their own types.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "percept/messages.hpp"
#include "percept/serialization.hpp"

namespace percept {
namespace {

// Same type, size and bytes (NaN-safe, and valid for CV_16F, which cv::norm does not take).
bool same_pixels(const ReadOnlyMat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  const std::size_t row = static_cast<std::size_t>(b.cols) * b.elemSize();
  for (int y = 0; y < b.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}

template <class T>
T round_trip(const T& value, Timestamp t = 123) {
  const Packet p = Packet::make(t, value);
  const std::string bytes = serialize(p);
  const Packet back = deserialize(p.type().name, find_serializer(p.type().name)->version, t, bytes);
  EXPECT_EQ(back.timestamp(), t);
  EXPECT_EQ(serialize(back), bytes) << "the bytes of the copy differ";
  return back.get<T>();
}

TEST(Serialization, AudioFrameRoundTrips) {
  AudioFrame f;
  f.sample_rate = 48000;
  f.channels = 3;
  f.first_sample = std::numeric_limits<std::int64_t>::max();
  f.channel_names = {"left", "", "ünïcødé"};
  for (int i = 0; i < 300; ++i) f.samples.push_back(static_cast<float>(std::sin(i * 0.1)));
  f.samples[7] = std::numeric_limits<float>::quiet_NaN();
  f.samples[8] = -std::numeric_limits<float>::infinity();
  f.samples[9] = std::numeric_limits<float>::denorm_min();
  const AudioFrame b = round_trip(f);
  EXPECT_EQ(b.sample_rate, 48000);
  EXPECT_EQ(b.channels, 3);
  EXPECT_EQ(b.first_sample, f.first_sample);
  EXPECT_EQ(b.channel_names, f.channel_names);
  ASSERT_EQ(b.samples.size(), f.samples.size());
  EXPECT_TRUE(std::isnan(b.samples[7]));
  EXPECT_EQ(b.samples[8], f.samples[8]);
  EXPECT_EQ(b.samples[9], f.samples[9]);
  EXPECT_EQ(b.samples[299], f.samples[299]);
  EXPECT_TRUE(round_trip(AudioFrame{}).samples.empty());
}

TEST(Serialization, ImagesOfEveryDepthRoundTripLosslessly) {
  for (int depth : {CV_8U, CV_8S, CV_16U, CV_16S, CV_32S, CV_32F, CV_64F, CV_16F}) {
    for (int channels : {1, 3, 4}) {
      SCOPED_TRACE(fmt::format("depth {} channels {}", depth, channels));
      cv::Mat random(5, 7, CV_MAKETYPE(CV_64F, channels)), m;
      cv::randu(random, cv::Scalar::all(-100), cv::Scalar::all(100));
      random.convertTo(m, depth);
      const cv::Mat original = m.clone();
      Image image;
      image.pixels = ReadOnlyMat(std::move(m));
      image.capture_time = -5;
      image.camera_id = "ceiling";
      const Image b = round_trip(image);
      EXPECT_TRUE(same_pixels(b.pixels, original));
      EXPECT_EQ(b.capture_time, -5);
      EXPECT_EQ(b.camera_id, "ceiling");
    }
  }
}

TEST(Serialization, ImageRegionsAndEmptyImagesRoundTrip) {
  cv::Mat big(20, 30, CV_8UC3);
  cv::randu(big, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::Mat region = big(cv::Rect(3, 4, 10, 5));  // not continuous: rows are 90 bytes apart
  ASSERT_FALSE(region.isContinuous());
  const cv::Mat expected = region.clone();
  Image image;
  image.pixels = ReadOnlyMat(std::move(region));
  const Image b = round_trip(image);
  EXPECT_TRUE(same_pixels(b.pixels, expected));

  const Image empty = round_trip(Image{});
  EXPECT_TRUE(empty.pixels.empty());
}

TEST(Serialization, HistogramDirectionAndListsRoundTrip) {
  AngleHistogram h = AngleHistogram::uniform(18);
  h.probability[3] = 1.0;
  h.observed[17] = 0;
  h.has_evidence = true;
  const AngleHistogram hb = round_trip(h);
  EXPECT_EQ(hb.edges_deg, h.edges_deg);
  EXPECT_EQ(hb.probability, h.probability);
  EXPECT_EQ(hb.observed, h.observed);
  EXPECT_TRUE(hb.has_evidence);
  EXPECT_FALSE(round_trip(AngleHistogram{}).has_evidence);

  DirectionEstimate d;
  d.elevation_head_deg = -12.5;
  d.evidence = "none";
  const DirectionEstimate db = round_trip(d);
  EXPECT_EQ(db.elevation_head_deg, -12.5);
  EXPECT_FALSE(db.head_pan_deg.has_value());
  EXPECT_FALSE(db.azimuth_body_deg.has_value());
  EXPECT_EQ(db.evidence, "none");

  const auto td = round_trip(TimeDifferences{{{0, 1, -1e-4, 0.9}, {2, 3, 5e-5, 0.1}}});
  ASSERT_EQ(td.pairs.size(), 2u);
  EXPECT_EQ(td.pairs[1].mic_a, 2);
  EXPECT_EQ(td.pairs[1].tau_s, 5e-5);

  const auto dets = round_trip(Detections{{{{1, 2, 3, 4}, 0.5, "face"}, {{-1, 0, 0, 0}, 0, ""}}});
  ASSERT_EQ(dets.items.size(), 2u);
  EXPECT_EQ(dets.items[0].label, "face");
  EXPECT_EQ(dets.items[1].box.x, -1);
  EXPECT_TRUE(round_trip(Detections{}).items.empty());

  const auto tracks = round_trip(Tracks{{{std::numeric_limits<int>::min(), {1, 2, 3, 4}, 1.0}}});
  EXPECT_EQ(tracks.items.at(0).id, std::numeric_limits<int>::min());

  const auto particles = round_trip(ParticleSet{{{1, 2, 3, 0.5}, {4, 5, 6, 0.5}}, "floor"});
  EXPECT_EQ(particles.frame, "floor");
  EXPECT_EQ(particles.particles.at(1).heading, 6);
}

TEST(Serialization, SmallMessagesRoundTrip) {
  EXPECT_EQ(round_trip(Pose2D{1, 2, -3.5, "floor"}).heading, -3.5);
  EXPECT_TRUE(round_trip(Flag{true}).value);
  EXPECT_FALSE(round_trip(Flag{false}).value);
  EXPECT_EQ(round_trip(HeadCommand{-30, 5, 45}).max_rate_deg_s, 45);
  EXPECT_EQ(round_trip(BaseVelocity{0.3, -0.1}).turn_rate, -0.1);
  const Event e = round_trip(Event{"speaker lost", std::string("a\0b", 3)});
  EXPECT_EQ(e.name, "speaker lost");
  EXPECT_EQ(e.detail, std::string("a\0b", 3));
}

TEST(Serialization, EveryCutShortPayloadIsRefusedCleanly) {
  AudioFrame f;
  f.channels = 1;
  f.channel_names = {"mono"};
  f.samples = {1, 2, 3};
  cv::Mat m(2, 2, CV_32FC2, cv::Scalar(1, 2));
  Image image;
  image.pixels = ReadOnlyMat(std::move(m));
  image.camera_id = "c";
  DirectionEstimate d;
  d.set_head_pan(3);
  const std::vector<Packet> packets{Packet::make(0, f),
                                    Packet::make(0, std::move(image)),
                                    Packet::make(0, AngleHistogram::uniform(4)),
                                    Packet::make(0, d),
                                    Packet::make(0, TimeDifferences{{{0, 1, 0, 0}}}),
                                    Packet::make(0, Detections{{{{1, 2, 3, 4}, 0.5, "x"}}}),
                                    Packet::make(0, Tracks{{{1, {1, 2, 3, 4}, 1}}}),
                                    Packet::make(0, Pose2D{}),
                                    Packet::make(0, ParticleSet{{{1, 2, 3, 4}}, "image"}),
                                    Packet::make(0, Flag{true}),
                                    Packet::make(0, HeadCommand{}),
                                    Packet::make(0, BaseVelocity{}),
                                    Packet::make(0, Event{"a", "b"})};
  for (const auto& p : packets) {
    SCOPED_TRACE(p.type().name);
    const std::string bytes = serialize(p);
    const std::uint32_t version = find_serializer(p.type().name)->version;  // what serialize() wrote
    for (std::size_t n = 0; n < bytes.size(); ++n)
      EXPECT_THROW(deserialize(p.type().name, version, 0, bytes.substr(0, n)), SerializationError);
    EXPECT_THROW(deserialize(p.type().name, version, 0, bytes + "x"), SerializationError) << "bytes left over";
    EXPECT_NO_THROW(deserialize(p.type().name, version, 0, bytes));
  }
}

TEST(Serialization, DamagedCountsAndValuesAreRefusedBeforeAnythingIsAllocated) {
  // A detection list claiming 2^32 - 1 elements in a 4-byte payload.
  EXPECT_THROW(deserialize("Detections", 1, 0, std::string("\xff\xff\xff\xff", 4)), SerializationError);
  // An image claiming 2^31 - 1 rows and columns.
  std::string image;
  ByteWriter w(image);
  w.i64(0);
  w.string("");
  w.i32(0x7fffffff);
  w.i32(0x7fffffff);
  w.u8(CV_64F);
  w.u8(4);
  EXPECT_THROW(deserialize("Image", 1, 0, image), SerializationError);
  std::string negative;
  ByteWriter(negative).i64(0);
  ByteWriter(negative).string("");
  ByteWriter(negative).i32(-1);
  ByteWriter(negative).i32(1);
  ByteWriter(negative).u8(0);
  ByteWriter(negative).u8(1);
  EXPECT_THROW(deserialize("Image", 1, 0, negative), SerializationError);
  EXPECT_THROW(deserialize("Flag", 1, 0, "\x02"), SerializationError) << "a boolean is 0 or 1";
}

TEST(Serialization, VersionsAndTypesAreChecked) {
  try {
    deserialize("Flag", 2, 0, "\x01");
    FAIL() << "a newer version was accepted";
  } catch (const SerializationError& e) {
    EXPECT_NE(std::string(e.what()).find("written by a newer Percept"), std::string::npos) << e.what();
  }
  EXPECT_THROW(deserialize("Flag", 0, 0, "\x01"), SerializationError);
  EXPECT_THROW(deserialize("NoSuchType", 1, 0, ""), SerializationError);
  EXPECT_THROW(serialize(Packet{}), SerializationError);
}

// A message type of a "plugin": registered by name, as PERCEPT_REGISTER_SERIALIZER does.
struct Temperature {
  double kelvin = 0;
  std::string sensor;
  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("kelvin", kelvin);
  }
};

}  // namespace
}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Temperature, "Temperature", "a test-only message type");

namespace percept {
namespace {

// Version 2 added the sensor name; version 1 payloads still read, with an empty name.
PERCEPT_REGISTER_SERIALIZER(
    Temperature, 2,
    [](const Temperature& t, ByteWriter& w) {
      w.f64(t.kelvin);
      w.string(t.sensor);
    },
    [](ByteReader& r, std::uint32_t version) {
      Temperature t;
      t.kelvin = r.f64();
      if (version >= 2) t.sensor = r.string();
      return t;
    });

TEST(Serialization, PluginsRegisterTheirOwnTypesWithVersions) {
  const Serializer* s = find_serializer("Temperature");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->version, 2u);
  const Temperature t = round_trip(Temperature{300.5, "hall"});
  EXPECT_EQ(t.kelvin, 300.5);
  EXPECT_EQ(t.sensor, "hall");
  std::string v1;
  ByteWriter(v1).f64(250);
  const auto old = deserialize("Temperature", 1, 0, v1).get<Temperature>();
  EXPECT_EQ(old.kelvin, 250);
  EXPECT_EQ(old.sensor, "");
}

TEST(Serialization, TheFirstRegistrationOfATypeWins) {
  EXPECT_FALSE(register_serializer<Temperature>(
      9, [](const Temperature&, ByteWriter&) {}, [](ByteReader&, std::uint32_t) { return Temperature{}; }));
  EXPECT_EQ(find_serializer("Temperature")->version, 2u);
  EXPECT_FALSE(register_serializer<Flag>(
      2, [](const Flag&, ByteWriter&) {}, [](ByteReader&, std::uint32_t) { return Flag{}; }))
      << "a standard type cannot be replaced";
  EXPECT_EQ(find_serializer("Flag")->version, 1u);
}

}  // namespace
}  // namespace percept
