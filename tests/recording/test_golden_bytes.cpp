// The exact bytes of every format version of every standard message type, so the format cannot drift
// silently: a change that alters them must add a version instead (percept/serialization.hpp). The
// expected bytes were derived from docs/recording-format.md with Python's struct module ('<' codes),
// independently of the C++ writer, and are split by field below.
#include <gtest/gtest.h>

#include <set>

#include "percept/messages.hpp"
#include "percept/serialization.hpp"

namespace percept {
namespace {

std::string hex(std::string_view bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 15]);
  }
  return out;
}

std::string unhex(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i + 1 < text.size(); i += 2)
    out.push_back(static_cast<char>(std::stoi(std::string(text.substr(i, 2)), nullptr, 16)));
  return out;
}

struct Golden {
  Packet packet;
  std::string bytes;  // hex
  std::uint32_t version = 1;
};

std::vector<Golden> goldens() {
  std::vector<Golden> g;
  AudioFrame audio;
  audio.sample_rate = 16000;
  audio.channels = 2;
  audio.first_sample = 1024;
  audio.channel_names = {"l", "r"};
  audio.samples = {0.5f, -1.0f, 0.25f, 0.0f};
  g.push_back({Packet::make(0, audio),
               "803e0000"                             // i32 sample_rate 16000
               "02000000"                             // i32 channels 2
               "0004000000000000"                     // i64 first_sample 1024
               "02000000010000006c0100000072"         // u32 2 names, "l", "r"
               "04000000"                             // u32 4 samples
               "0000003f000080bf0000803e00000000"});  // f32 0.5, -1, 0.25, 0

  cv::Mat pixels(1, 2, CV_16UC1);
  pixels.at<std::uint16_t>(0, 0) = 1;
  pixels.at<std::uint16_t>(0, 1) = 0x0203;
  Image image;
  image.pixels = ReadOnlyMat(std::move(pixels));
  image.capture_time = 7;
  image.camera_id = "c";
  g.push_back({Packet::make(0, std::move(image)),
               "0700000000000000"  // i64 capture_time 7
               "0100000063"        // camera_id "c"
               "01000000"          // i32 rows 1
               "02000000"          // i32 cols 2
               "02"                // u8 depth 2 (CV_16U)
               "01"                // u8 channels 1
               "01000302"});       // pixels, row-major, each element little-endian

  AngleHistogram h;
  h.edges_deg = {0, 90, 180};
  h.probability = {0.25, 0.75};
  h.observed = {1, 0};
  h.has_evidence = true;
  g.push_back({Packet::make(0, h),
               "03000000000000000000000000000000008056400000000000806640"  // edges 0, 90, 180
               "02000000000000000000d03f000000000000e83f"                  // probability 0.25, 0.75
               "020000000100"                                              // observed 1, 0
               "01"});                                                     // has_evidence

  DirectionEstimate d;
  d.azimuth_head_deg = 45.5;
  d.confidence = 0.5;
  d.set_head_pan(10);
  d.evidence = "both";
  g.push_back({Packet::make(0, d),
               "0000000000c04640"     // f64 azimuth_head_deg 45.5
               "00"                   // elevation_head_deg absent
               "000000000000e03f"     // f64 confidence 0.5
               "010000000000002440"   // head_pan_deg 10
               "010000000000c04b40"   // azimuth_body_deg 55.5
               "04000000626f7468"});  // evidence "both"

  FusedEstimate fused;
  fused.posterior = h;
  fused.posterior.observed = {1, 1};
  fused.azimuth_head_deg = 120;
  fused.bin = 1;
  fused.confidence = 0.75;
  fused.evidence = "both";
  fused.set_head_pan(10);
  g.push_back({Packet::make(0, fused),
               "03000000000000000000000000000000008056400000000000806640"  // posterior edges 0, 90, 180
               "02000000000000000000d03f000000000000e83f"                  // probability 0.25, 0.75
               "020000000101"                                              // observed 1, 1
               "01"                                                        // has_evidence
               "0000000000005e40"                                          // f64 azimuth_head_deg 120
               "01000000"                                                  // i32 bin 1
               "000000000000e83f"                                          // f64 confidence 0.75
               "04000000626f7468"                                          // evidence "both"
               "010000000000002440"                                        // head_pan_deg 10
               "010000000000406040"});                                     // azimuth_body_deg 130

  g.push_back({Packet::make(0, TimeDifferences{{TimeDifference{0, 1, 0.000125, 0.5}}}),
               "01000000"                             // u32 1 pair
               "0000000001000000"                     // i32 mic_a 0, mic_b 1
               "fca9f1d24d62203f000000000000e03f"});  // f64 tau_s 0.000125, score 0.5

  g.push_back({Packet::make(0, Detections{{Detection{Box{1, 2, 3, 4}, 0.5, "face"}}}),
               "01000000"                                                          // u32 1 detection
               "000000000000f03f000000000000004000000000000008400000000000001040"  // x y width height
               "000000000000e03f"                                                  // score 0.5
               "0400000066616365"});                                               // label "face"
  Detections sized{{Detection{Box{1, 2, 3, 4}, 0.5, "face"}}};
  sized.image_width = 640;
  sized.image_height = 480;
  g.push_back({Packet::make(0, sized),
               "01000000"                                                          // u32 1 detection
               "000000000000f03f000000000000004000000000000008400000000000001040"  // x y width height
               "000000000000e03f"                                                  // score 0.5
               "0400000066616365"                                                  // label "face"
               "80020000e0010000",                                                 // i32 image 640 × 480
               2});

  g.push_back({Packet::make(0, Tracks{{Track{7, Box{1, 2, 3, 4}, 0.5}}}),
               "01000000"                                                          // u32 1 track
               "07000000"                                                          // i32 id 7
               "000000000000f03f000000000000004000000000000008400000000000001040"  // x y width height
               "000000000000e03f"});                                               // confidence 0.5
  g.push_back({Packet::make(0, Tracks{{Track{7, Box{1, 2, 3, 4}, 0.5, FloorPosition{1.5, -2}}}}),
               "01000000"                                                          // u32 1 track
               "07000000"                                                          // i32 id 7
               "000000000000f03f000000000000004000000000000008400000000000001040"  // x y width height
               "000000000000e03f"                                                  // confidence 0.5
               "01000000000000f83f00000000000000c0",                               // floor: yes, x 1.5, y -2
               2});

  g.push_back({Packet::make(0, Pose2D{1.5, -2, 0.25, "floor"}),
               "000000000000f83f00000000000000c0000000000000d03f"  // x 1.5, y -2, heading 0.25
               "05000000666c6f6f72"});                             // frame "floor"

  g.push_back({Packet::make(0, ParticleSet{{Particle{1, 2, 0.5, 0.25}}, "image"}),
               "05000000696d616765"                                                   // frame "image"
               "01000000"                                                             // u32 1 particle
               "000000000000f03f0000000000000040000000000000e03f000000000000d03f"});  // x y heading weight

  g.push_back({Packet::make(0, Flag{true}), "01"});

  g.push_back({Packet::make(0, HeadCommand{30, -5, 90}), "0000000000003e4000000000000014c00000000000805640"});

  g.push_back({Packet::make(0, BaseVelocity{0.5, -0.25}), "000000000000e03f000000000000d0bf"});

  g.push_back({Packet::make(0, Event{"start", "go"}), "05000000737461727402000000676f"});  // name "start", detail "go"
  return g;
}

Golden golden(std::string_view type, std::uint32_t version) {
  for (Golden& g : goldens())
    if (g.packet.type().name == type && g.version == version) return std::move(g);
  ADD_FAILURE() << "no golden bytes for " << type << " version " << version;
  return {Packet::make(0, Flag{}), "", version};
}

TEST(GoldenBytes, EveryStandardTypeIsCovered) {
  std::set<std::string> covered;
  for (const auto& g : goldens()) covered.insert(g.packet.type().name);
  const std::set<std::string> standard{
      message_type<AudioFrame>().name,        message_type<Image>().name,         message_type<AngleHistogram>().name,
      message_type<DirectionEstimate>().name, message_type<FusedEstimate>().name, message_type<TimeDifferences>().name,
      message_type<Detections>().name,        message_type<Tracks>().name,        message_type<Pose2D>().name,
      message_type<ParticleSet>().name,       message_type<Flag>().name,          message_type<HeadCommand>().name,
      message_type<BaseVelocity>().name,      message_type<Event>().name};
  EXPECT_EQ(covered, standard);
  for (const auto& type : standard) EXPECT_NE(find_serializer(type), nullptr) << type;
}

TEST(GoldenBytes, TheWriterProducesTheCurrentVersionsBytes) {
  std::set<std::string> current;
  for (const auto& g : goldens()) {
    SCOPED_TRACE(g.packet.type().name);
    if (find_serializer(g.packet.type().name)->version != g.version) continue;
    current.insert(g.packet.type().name);
    EXPECT_EQ(hex(serialize(g.packet)), g.bytes);
  }
  EXPECT_EQ(current.size(), 14u) << "every type's current version needs its golden bytes, next to the older ones";
}

TEST(GoldenBytes, TheReaderReadsEveryVersionsBytesBack) {
  for (const auto& g : goldens()) {
    SCOPED_TRACE(g.packet.type().name + " version " + std::to_string(g.version));
    const Packet back = deserialize(g.packet.type().name, g.version, 42, unhex(g.bytes));
    EXPECT_EQ(back.timestamp(), 42);
    EXPECT_EQ(back.type().name, g.packet.type().name);
    if (find_serializer(g.packet.type().name)->version == g.version) {
      EXPECT_EQ(hex(serialize(back)), g.bytes);
    }
  }
  const auto v1 = deserialize("Tracks", 1, 0, unhex(golden("Tracks", 1).bytes)).get<Tracks>();
  ASSERT_EQ(v1.items.size(), 1u);
  EXPECT_EQ(v1.items[0].id, 7);
  EXPECT_FALSE(v1.items[0].floor.has_value());
  const auto v2 = deserialize("Tracks", 2, 0, unhex(golden("Tracks", 2).bytes)).get<Tracks>();
  ASSERT_TRUE(v2.items[0].floor.has_value());
  EXPECT_EQ(v2.items[0].floor->x, 1.5);
  EXPECT_EQ(v2.items[0].floor->y, -2.0);
  const auto unsized = deserialize("Detections", 1, 0, unhex(golden("Detections", 1).bytes)).get<Detections>();
  EXPECT_EQ(unsized.items.size(), 1u);
  EXPECT_EQ(unsized.image_width, 0);
  const auto sized = deserialize("Detections", 2, 0, unhex(golden("Detections", 2).bytes)).get<Detections>();
  EXPECT_EQ(sized.image_width, 640);
  EXPECT_EQ(sized.image_height, 480);
  EXPECT_THROW(deserialize("Detections", 2, 0, unhex("00000000ffffffffe0010000")), SerializationError);  // width −1
  const auto d = deserialize("DirectionEstimate", 1, 0, unhex(golden("DirectionEstimate", 1).bytes)).get<DirectionEstimate>();
  EXPECT_EQ(d.azimuth_head_deg, 45.5);
  EXPECT_FALSE(d.elevation_head_deg.has_value());
  EXPECT_EQ(d.azimuth_body_deg, 55.5);
  EXPECT_EQ(d.evidence, "both");
  const auto image = deserialize("Image", 1, 0, unhex(golden("Image", 1).bytes)).get<Image>();
  EXPECT_EQ(image.pixels.at<std::uint16_t>(0, 1), 0x0203);
}

}  // namespace
}  // namespace percept
