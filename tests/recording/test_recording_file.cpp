// The recording file format: what the writer writes is what the reader reads, byte for byte as
// docs/recording-format.md says; a file cut at any byte reads up to its last complete packet; damage
// stops reading at the damaged record; unknown record kinds are skipped.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "percept/messages.hpp"
#include "percept/recording.hpp"
#include "percept/serialization.hpp"

namespace percept {
namespace {

namespace fs = std::filesystem;

// A message type nobody registered a serializer for.
struct Unrecordable {
  void describe(FieldWriter&) const {}
};

}  // namespace
}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Unrecordable, "Unrecordable", "a type without a serializer");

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

class RecordingFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("percept_recording_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static RecordingReader from_bytes(const std::string& bytes) {
    return RecordingReader(std::make_unique<std::istringstream>(bytes), "memory");
  }
  // Flags on stream "a" at 0, 1, 2 ms and events on "b" at 1, 3 ms, closed normally.
  fs::path write_sample() {
    const fs::path path = dir_ / "sub" / "sample.prec";
    RecordingWriter w(path.string());
    const auto a = w.add_stream("a", "Flag", 1);
    w.write(a, Packet::make(0, Flag{true}));
    const auto b = w.add_stream("b", "Event", 1);
    w.write(a, Packet::make(1'000'000, Flag{false}));
    w.write(b, Packet::make(1'000'000, Event{"x", "y"}));
    w.write(a, Packet::make(2'000'000, Flag{true}));
    w.write(b, Packet::make(3'000'000, Event{"z", ""}));
    w.finish(CloseReason::kEndOfStream);
    return path;
  }
  fs::path dir_;
};

struct Read {
  std::vector<std::pair<std::string, Timestamp>> packets;  // stream name, timestamp
  RecordingEnd end = RecordingEnd::kCutShort;
  std::string problem;
};

Read read_all(RecordingReader reader) {
  Read r;
  RecordedPacket p;
  while (reader.next(p)) {
    r.packets.emplace_back(p.stream->name, p.timestamp);
    p.decode();  // every packet read is complete
  }
  r.end = reader.end();
  r.problem = reader.problem();
  return r;
}

TEST_F(RecordingFile, ReadsBackWhatWasWritten) {
  RecordingReader reader(write_sample().string());
  RecordedPacket p;
  std::vector<std::string> events;
  int flags = 0;
  while (reader.next(p)) {
    const Packet packet = p.decode();
    if (packet.holds<Event>()) events.push_back(packet.get<Event>().name);
    if (packet.holds<Flag>()) ++flags;
  }
  EXPECT_EQ(flags, 3);
  EXPECT_EQ(events, (std::vector<std::string>{"x", "z"}));
  EXPECT_EQ(reader.end(), RecordingEnd::kEndRecord);
  EXPECT_EQ(reader.end_reason(), CloseReason::kEndOfStream);
  EXPECT_EQ(reader.problem(), "");
  ASSERT_EQ(reader.streams().size(), 2u);
  EXPECT_EQ(reader.streams()[1].name, "b");
  EXPECT_EQ(reader.streams()[1].type, "Event");
  EXPECT_EQ(reader.position(), reader.size());
}

TEST_F(RecordingFile, HasTheDocumentedBytes) {
  const fs::path path = dir_ / "tiny.prec";
  RecordingWriter w(path.string());
  w.write(w.add_stream("s", "Flag", 1), Packet::make(5, Flag{true}));
  w.finish(CloseReason::kStopped);
  // CRC-32 values from Python's zlib.crc32 over each record's size, kind and body.
  const std::string expected =
      "895045524345505401000000"                            // magic \x89PERCEPT, u32 format 1
      "1500000001"                                          // stream record: body size 21, kind 1
      "00000000010000007304000000466c61670100000089ac63af"  // id 0, name "s", type "Flag", type version 1, crc
      "0d00000002"                                          // packet record: body size 13, kind 2
      "00000000050000000000000001d2b14e48"                  // stream 0, timestamp 5, payload 01 (true), crc
      "010000000301"                                        // end record: body size 1, kind 3, reason 1 (stopped)
      "5311b426";                                           // crc
  EXPECT_EQ(hex(slurp(path)), expected);
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u) << "the standard CRC-32 check value";
}

TEST_F(RecordingFile, ACutAtAnyByteReadsUpToTheLastCompletePacket) {
  const std::string bytes = slurp(write_sample());
  const Read whole = read_all(from_bytes(bytes));
  ASSERT_EQ(whole.packets.size(), 5u);
  // The end offset of every packet record, in order.
  std::vector<std::uint64_t> ends;
  {
    RecordingReader reader = from_bytes(bytes);
    RecordedPacket p;
    while (reader.next(p)) ends.push_back(reader.position());
  }
  for (std::size_t cut = 12; cut < bytes.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    const Read r = read_all(from_bytes(bytes.substr(0, cut)));
    const auto complete = static_cast<std::size_t>(std::count_if(ends.begin(), ends.end(), [&](std::uint64_t e) { return e <= cut; }));
    EXPECT_EQ(r.packets.size(), complete);
    EXPECT_EQ(r.end, RecordingEnd::kCutShort);
    EXPECT_FALSE(r.problem.empty());
    EXPECT_TRUE(std::equal(r.packets.begin(), r.packets.end(), whole.packets.begin()));
  }
  for (std::size_t cut = 0; cut < 12; ++cut) EXPECT_THROW(from_bytes(bytes.substr(0, cut)), RecordingError) << cut;
}

TEST_F(RecordingFile, DamageStopsReadingAtTheDamagedRecord) {
  const std::string bytes = slurp(write_sample());
  std::vector<std::uint64_t> starts;
  {
    RecordingReader reader = from_bytes(bytes);
    RecordedPacket p;
    while (reader.next(p)) starts.push_back(p.offset);
  }
  ASSERT_EQ(starts.size(), 5u);
  // Flip one bit inside the third packet's payload: the checksum catches it.
  std::string damaged = bytes;
  damaged[starts[2] + 5 + 12] ^= 0x10;
  const Read r = read_all(from_bytes(damaged));
  EXPECT_EQ(r.packets.size(), 2u);
  EXPECT_EQ(r.end, RecordingEnd::kDamaged);
  EXPECT_NE(r.problem.find("checksum"), std::string::npos) << r.problem;
  // Every single-byte change after the preamble is caught (CRC-32 detects every burst of up to 32 bits,
  // and a changed length cuts the file short or misframes the next record): reading stops before the
  // record it is in, with the packets before it intact, and never crashes.
  const Read original = read_all(from_bytes(bytes));
  std::mt19937 rng(7);
  for (std::size_t i = 12; i < bytes.size(); ++i) {
    std::string changed = bytes;
    changed[i] = static_cast<char>(changed[i] ^ static_cast<char>(1 + rng() % 255));
    const Read c = read_all(from_bytes(changed));
    EXPECT_NE(c.end, RecordingEnd::kEndRecord) << "a change at byte " << i << " went unnoticed";
    ASSERT_LE(c.packets.size(), original.packets.size());
    for (std::size_t k = 0; k < c.packets.size(); ++k) EXPECT_EQ(c.packets[k], original.packets[k]) << "byte " << i << ", packet " << k;
  }
}

TEST_F(RecordingFile, UnknownRecordKindsAreSkipped) {
  std::string bytes = slurp(write_sample());
  // A record of kind 200 with a 3-byte body, after the preamble.
  std::string record = std::string("\x03\x00\x00\x00", 4) + std::string(1, static_cast<char>(200)) + "abc";
  std::string crc;
  ByteWriter(crc).u32(crc32(record));
  bytes.insert(12, record + crc);
  RecordingReader reader = from_bytes(bytes);
  const Read r = read_all(std::move(reader));
  EXPECT_EQ(r.packets.size(), 5u);
  EXPECT_EQ(r.end, RecordingEnd::kEndRecord);
}

TEST_F(RecordingFile, RefusesFilesThatAreNotRecordingsOrNewer) {
  EXPECT_THROW(from_bytes("pipeline: x\nnodes: {}\n"), RecordingError);
  std::string newer = std::string("\x89PERCEPT", 8) + std::string("\x02\x00\x00\x00", 4);
  try {
    from_bytes(newer);
    FAIL();
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RecordingReader((dir_ / "missing.prec").string()), RecordingError);
}

TEST_F(RecordingFile, WriterKeepsTimeOrder) {
  RecordingWriter w((dir_ / "order.prec").string());
  const auto a = w.add_stream("a", "Flag", 1), b = w.add_stream("b", "Flag", 1);
  w.write(a, Packet::make(10, Flag{}));
  w.write(b, Packet::make(10, Flag{}));  // another stream may share a timestamp
  EXPECT_THROW(w.write(a, Packet::make(10, Flag{})), RecordingError) << "a stream's timestamps increase";
  EXPECT_THROW(w.write(b, Packet::make(9, Flag{})), RecordingError) << "the file is in time order";
  EXPECT_THROW(w.write(7, Packet::make(11, Flag{})), RecordingError) << "undeclared stream";
  EXPECT_THROW(w.write(a, Packet::make(11, Unrecordable{})), SerializationError);
  w.finish(CloseReason::kFailed);
  RecordingReader reader((dir_ / "order.prec").string());
  EXPECT_EQ(read_all(std::move(reader)).packets.size(), 2u);
}

TEST_F(RecordingFile, AQuickScanSkipsPayloadsButSeesEveryStreamAndTime) {
  RecordingReader reader(write_sample().string());
  RecordedPacket p;
  std::vector<Timestamp> times;
  while (reader.next(p, false)) {
    times.push_back(p.timestamp);
    EXPECT_TRUE(p.payload().empty());
  }
  EXPECT_EQ(times, (std::vector<Timestamp>{0, 1'000'000, 1'000'000, 2'000'000, 3'000'000}));
  EXPECT_EQ(reader.streams().size(), 2u);
  EXPECT_EQ(reader.end(), RecordingEnd::kEndRecord);
}

}  // namespace
}  // namespace percept
