// Recording files: many streams of packets in one file, written by the `recorder` node and replayed by
// the `player` node (plugins/io), described by `percept info`. docs/recording-format.md specifies the
// bytes; in short:
//
//   file    := "\x89PERCEPT" u32 format_version(=1) record*
//   record  := u32 body_size, u8 kind, body[body_size], u32 crc32(body_size, kind, body)
//   stream  (kind 1): u32 id, string name, string type, u32 type_version      before the stream's packets
//   packet  (kind 2): u32 stream id, i64 timestamp, payload (percept/serialization.hpp)
//   end     (kind 3): u8 reason (0 end of stream, 1 stopped, 2 failed)        written by close()
//
// Every record carries its length and checksum, and is written whole, so a recording cut short (the
// process killed mid-write, a full disk) reads up to its last complete record. Records are in
// non-decreasing timestamp order and each stream's timestamps strictly increase; readers skip record
// kinds they do not know, so later versions can add kinds (an index, metadata) without breaking them.
#pragma once

#include <cstdint>
#include <cstdio>
#include <deque>
#include <initializer_list>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "percept/node.hpp"
#include "percept/packet.hpp"

namespace percept {

inline constexpr std::uint32_t kRecordingFormatVersion = 1;

// A file that cannot be opened, is not a recording, or is written out of order.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StreamInfo {
  std::uint32_t id = 0;
  std::string name;
  std::string type;  // MessageType name; empty for a stream that never had a packet
  std::uint32_t type_version = 0;
};

// Writes a recording. Each record goes to the operating system as it is written, so a killed process
// leaves every record it wrote complete.
class RecordingWriter {
 public:
  // Creates `path` (and its folder), truncating it; throws RecordingError naming the path.
  explicit RecordingWriter(std::string path);
  ~RecordingWriter();  // closes without an end record, as a killed process would
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Declares a stream; returns its id (0, 1, ... in order).
  std::uint32_t add_stream(const std::string& name, const std::string& type, std::uint32_t type_version);
  // Writes one packet of a declared stream; throws RecordingError when `t` is earlier than the last
  // packet written, or not later than the stream's last packet.
  void write(std::uint32_t stream, Timestamp t, std::string_view payload);
  // Serializes and writes `packet` (percept/serialization.hpp).
  void write(std::uint32_t stream, const Packet& packet);
  // Writes the end record and closes the file.
  void finish(CloseReason reason);

  const std::string& path() const { return path_; }
  std::uint64_t bytes_written() const { return bytes_; }

 private:
  void put(std::initializer_list<std::string_view> pieces);
  void record(std::uint8_t kind, std::string_view head, std::string_view payload);
  std::string path_;
  std::FILE* file_ = nullptr;
  std::uint64_t bytes_ = 0;
  std::vector<StreamInfo> streams_;
  std::vector<Timestamp> last_;  // per stream
  Timestamp last_any_ = kTimestampMin;
};

struct RecordedPacket {
  const StreamInfo* stream = nullptr;  // owned by the reader
  Timestamp timestamp = 0;
  std::uint64_t offset = 0;  // of its record in the file
  std::size_t payload_size = 0;
  std::string_view payload() const { return std::string_view(body_).substr(payload_offset_); }
  // The payload as a packet (percept/serialization.hpp); throws SerializationError.
  Packet decode() const;

 private:
  friend class RecordingReader;
  std::string body_;
  std::size_t payload_offset_ = 0;
};

// How a recording ended, as far as it was read.
enum class RecordingEnd {
  kEndRecord,  // an end record: the recorder closed it (see end_reason())
  kCutShort,   // the file stops without one (the recorder was killed, or is still writing)
  kDamaged,    // a record that does not parse or whose checksum fails; reading stopped before it
};

// Reads a recording front to back. Damage never throws: reading stops at the last good record and
// problem() says what is wrong and where.
class RecordingReader {
 public:
  // Opens `path`; throws RecordingError when it cannot be read or does not start like a recording.
  explicit RecordingReader(const std::string& path);
  // Reads from `in` (a file, or memory in tests and fuzzing); `name` is used in messages.
  RecordingReader(std::unique_ptr<std::istream> in, std::string name);

  // The next packet, taking in the stream records on the way; false at the end or at damage.
  // `with_payload` false skips payloads, and their checksums, for a quick scan of streams and times.
  bool next(RecordedPacket& packet, bool with_payload = true);

  // The streams declared so far, in file order (a deque: RecordedPacket::stream points into it).
  const std::deque<StreamInfo>& streams() const { return streams_; }
  const StreamInfo* find_stream(const std::string& name) const;
  std::uint32_t format_version() const { return version_; }

  // Once next() returned false: how the file ends.
  RecordingEnd end() const { return end_; }
  std::optional<CloseReason> end_reason() const { return end_reason_; }
  // Why reading stopped early ("cut short in a record at byte 1234 of 2000", ...); empty when it did not.
  const std::string& problem() const { return problem_; }
  std::uint64_t position() const { return position_; }  // bytes read and accepted so far
  std::uint64_t size() const { return size_; }
  std::uint64_t unknown_records() const { return unknown_; }

 private:
  void open();
  bool fail(RecordingEnd end, std::string problem);
  std::unique_ptr<std::istream> in_;
  std::string name_;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = 0;
  std::uint32_t version_ = 0;
  std::deque<StreamInfo> streams_;
  std::map<std::uint32_t, std::size_t> by_id_;  // stream id -> index in streams_
  std::vector<Timestamp> last_;                 // per stream, the last packet's timestamp
  Timestamp last_any_ = kTimestampMin;
  std::uint64_t records_ = 0;
  bool done_ = false;
  bool seek_ = false;  // the stream is not at position_ (a payload was skipped)
  RecordingEnd end_ = RecordingEnd::kCutShort;
  std::optional<CloseReason> end_reason_;
  std::string problem_;
  std::uint64_t unknown_ = 0;
};

std::string_view to_string(RecordingEnd end);
std::string_view to_string(CloseReason reason);

// The CRC-32 of zlib and PNG (polynomial 0xEDB88320), continued from `crc` (0 to start).
std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

}  // namespace percept
