#include "percept/recording.hpp"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "percept/serialization.hpp"

namespace percept {

namespace {

constexpr std::string_view kMagic{"\x89PERCEPT", 8};
constexpr std::size_t kPreambleSize = 12;  // magic, format version
constexpr std::size_t kFrameSize = 9;      // body size, kind, checksum
constexpr std::uint8_t kStreamRecord = 1, kPacketRecord = 2, kEndRecord = 3;
constexpr std::size_t kPacketHead = 12;  // stream id, timestamp

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();

std::string le32(std::uint32_t v) {
  std::string out;
  ByteWriter(out).u32(v);
  return out;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  crc = ~crc;
  for (unsigned char b : bytes) crc = kCrcTable[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::string_view to_string(RecordingEnd end) {
  switch (end) {
    case RecordingEnd::kEndRecord:
      return "closed";
    case RecordingEnd::kCutShort:
      return "cut short";
    case RecordingEnd::kDamaged:
      return "damaged";
  }
  return "?";
}

std::string_view to_string(CloseReason reason) {
  switch (reason) {
    case CloseReason::kEndOfStream:
      return "end of stream";
    case CloseReason::kStopped:
      return "stopped";
    case CloseReason::kFailed:
      return "failed";
  }
  return "?";
}

RecordingWriter::RecordingWriter(std::string path) : path_(std::move(path)) {
  const std::filesystem::path p(path_);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw RecordingError(fmt::format("cannot create the folder of '{}': {}", path_, ec.message()));
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) throw RecordingError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
  std::string preamble(kMagic);
  ByteWriter(preamble).u32(kRecordingFormatVersion);
  try {
    put({preamble});
  } catch (...) {
    std::fclose(file_);
    throw;
  }
}

RecordingWriter::~RecordingWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void RecordingWriter::put(std::initializer_list<std::string_view> pieces) {
  if (file_ == nullptr) throw RecordingError(fmt::format("write to '{}' after it was finished", path_));
  for (std::string_view piece : pieces) {
    if (!piece.empty() && std::fwrite(piece.data(), 1, piece.size(), file_) != piece.size())
      throw RecordingError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
    bytes_ += piece.size();
  }
  // Handing every record to the operating system at once is what lets a killed recorder's file replay.
  if (std::fflush(file_) != 0) throw RecordingError(fmt::format("cannot write '{}': {}", path_, std::strerror(errno)));
}

void RecordingWriter::record(std::uint8_t kind, std::string_view head, std::string_view payload) {
  const std::size_t body = head.size() + payload.size();
  if (body > 0xFFFFFFFFu - kFrameSize)
    throw RecordingError(fmt::format("a record of {} bytes is too large for '{}' (at most 4 GiB)", body, path_));
  std::string frame = le32(static_cast<std::uint32_t>(body));
  frame.push_back(static_cast<char>(kind));
  frame.append(head);
  const std::string checksum = le32(crc32(payload, crc32(frame)));
  put({frame, payload, checksum});
}

std::uint32_t RecordingWriter::add_stream(const std::string& name, const std::string& type, std::uint32_t type_version) {
  const auto id = static_cast<std::uint32_t>(streams_.size());
  std::string head;
  ByteWriter w(head);
  w.u32(id);
  w.string(name);
  w.string(type);
  w.u32(type_version);
  record(kStreamRecord, head, {});
  streams_.push_back(StreamInfo{id, name, type, type_version});
  last_.push_back(kTimestampMin);
  return id;
}

void RecordingWriter::write(std::uint32_t stream, Timestamp t, std::string_view payload) {
  if (stream >= streams_.size()) throw RecordingError(fmt::format("stream {} of '{}' was never declared", stream, path_));
  const StreamInfo& s = streams_[stream];
  if (t < last_any_)
    throw RecordingError(fmt::format("a packet of stream '{}' stamped {} s comes after one stamped {} s: a recording is in time order",
                                     s.name, format_seconds(t), format_seconds(last_any_)));
  if (t <= last_[stream])
    throw RecordingError(fmt::format("stream '{}' has a packet stamped {} s after one stamped {} s: a stream's timestamps must increase",
                                     s.name, format_seconds(t), format_seconds(last_[stream])));
  std::string head;
  ByteWriter w(head);
  w.u32(stream);
  w.i64(t);
  record(kPacketRecord, head, payload);
  last_[stream] = t;
  last_any_ = t;
}

void RecordingWriter::write(std::uint32_t stream, const Packet& packet) { write(stream, packet.timestamp(), serialize(packet)); }

void RecordingWriter::finish(CloseReason reason) {
  if (file_ == nullptr) return;
  std::string head;
  ByteWriter(head).u8(static_cast<std::uint8_t>(reason));
  record(kEndRecord, head, {});
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw RecordingError(fmt::format("cannot close '{}': {}", path_, std::strerror(errno)));
}

Packet RecordedPacket::decode() const { return deserialize(stream->type, stream->type_version, timestamp, payload()); }

RecordingReader::RecordingReader(const std::string& path) : name_(path) {
  if (std::error_code ec; std::filesystem::is_directory(path, ec))
    throw RecordingError(
        fmt::format("'{}' is a folder, not a recording file (.prec, written by `percept record` or a recorder node)", path));
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) throw RecordingError(fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
  in_ = std::move(file);
  open();
}

RecordingReader::RecordingReader(std::unique_ptr<std::istream> in, std::string name) : in_(std::move(in)), name_(std::move(name)) {
  open();
}

void RecordingReader::open() {
  in_->seekg(0, std::ios::end);
  const auto end = in_->tellg();
  in_->seekg(0, std::ios::beg);
  if (end < 0 || !*in_) throw RecordingError(fmt::format("cannot read '{}'", name_));
  size_ = static_cast<std::uint64_t>(end);
  std::string preamble(kPreambleSize, '\0');
  in_->read(preamble.data(), static_cast<std::streamsize>(preamble.size()));
  if (size_ < kPreambleSize || in_->gcount() != static_cast<std::streamsize>(kPreambleSize) || !preamble.starts_with(kMagic))
    throw RecordingError(fmt::format("'{}' is not a Percept recording (it does not start with the recording magic bytes)", name_));
  ByteReader r(std::string_view(preamble).substr(kMagic.size()));
  version_ = r.u32();
  if (version_ != kRecordingFormatVersion)
    throw RecordingError(fmt::format("'{}' is a recording in format version {}; this build reads version {}{}", name_, version_,
                                     kRecordingFormatVersion, version_ > kRecordingFormatVersion ? " (it is newer)" : ""));
  position_ = kPreambleSize;
}

bool RecordingReader::fail(RecordingEnd end, std::string problem) {
  done_ = true;
  end_ = end;
  problem_ = std::move(problem);
  return false;
}

const StreamInfo* RecordingReader::find_stream(const std::string& name) const {
  for (const auto& s : streams_)
    if (s.name == name) return &s;
  return nullptr;
}

bool RecordingReader::next(RecordedPacket& packet, bool with_payload) {
  while (!done_) {
    const std::uint64_t at = position_, left = size_ - position_;
    if (left == 0)
      return fail(RecordingEnd::kCutShort,
                  fmt::format("'{}' ends after {} records without an end record: its recorder did not close it (it was killed, or is "
                              "still writing)",
                              name_, records_));
    if (left < kFrameSize)
      return fail(RecordingEnd::kCutShort,
                  fmt::format("'{}' is cut short in the record at byte {} ({} of its bytes are there)", name_, at, left));
    std::string frame(5, '\0');
    if (seek_) in_->seekg(static_cast<std::streamoff>(at));  // seeking drops the stream's buffer: only after a skip
    seek_ = false;
    in_->read(frame.data(), 5);
    if (in_->gcount() != 5) return fail(RecordingEnd::kDamaged, fmt::format("'{}' cannot be read at byte {}", name_, at));
    ByteReader fr(frame);
    const std::uint64_t body_size = fr.u32();
    const std::uint8_t kind = fr.u8();
    if (body_size > left - kFrameSize)
      return fail(RecordingEnd::kCutShort, fmt::format("'{}' is cut short in the record at byte {}: it has {} bytes, {} are there", name_,
                                                       at, body_size + kFrameSize, left));
    const std::uint64_t next_record = at + kFrameSize + body_size;

    if (kind == kPacketRecord && !with_payload) {
      if (body_size < kPacketHead)
        return fail(RecordingEnd::kDamaged, fmt::format("'{}' has a packet record too short at byte {}", name_, at));
      packet.body_.resize(kPacketHead);
      in_->read(packet.body_.data(), kPacketHead);
      if (in_->gcount() != static_cast<std::streamsize>(kPacketHead))
        return fail(RecordingEnd::kDamaged, fmt::format("'{}' cannot be read at byte {}", name_, at));
      seek_ = true;
    } else {
      packet.body_.resize(static_cast<std::size_t>(body_size) + 4);
      in_->read(packet.body_.data(), static_cast<std::streamsize>(packet.body_.size()));
      if (in_->gcount() != static_cast<std::streamsize>(packet.body_.size()))
        return fail(RecordingEnd::kDamaged, fmt::format("'{}' cannot be read at byte {}", name_, at));
      ByteReader crc_reader(std::string_view(packet.body_).substr(static_cast<std::size_t>(body_size)));
      const std::uint32_t stored = crc_reader.u32();
      packet.body_.resize(static_cast<std::size_t>(body_size));
      if (crc32(packet.body_, crc32(frame)) != stored)
        return fail(RecordingEnd::kDamaged,
                    fmt::format("'{}' is damaged: the checksum of the record at byte {} does not match", name_, at));
    }

    ByteReader r(packet.body_);
    try {
      if (kind == kStreamRecord) {
        StreamInfo s;
        s.id = r.u32();
        s.name = r.string();
        s.type = r.string();
        s.type_version = r.u32();
        r.expect_end();
        if (by_id_.count(s.id))
          return fail(RecordingEnd::kDamaged, fmt::format("'{}' declares stream {} twice (the second time at byte {})", name_, s.id, at));
        by_id_[s.id] = streams_.size();
        streams_.push_back(std::move(s));
        last_.push_back(kTimestampMin);
      } else if (kind == kPacketRecord) {
        const std::uint32_t id = r.u32();
        const Timestamp t = r.i64();
        auto it = by_id_.find(id);
        if (it == by_id_.end())
          return fail(RecordingEnd::kDamaged, fmt::format("'{}' has a packet of undeclared stream {} at byte {}", name_, id, at));
        const StreamInfo& s = streams_[it->second];
        if (t < last_any_ || t <= last_[it->second])
          return fail(RecordingEnd::kDamaged, fmt::format("'{}' has a packet of stream '{}' out of time order at byte {} ({} s)", name_,
                                                          s.name, at, format_seconds(t)));
        last_[it->second] = t;
        last_any_ = t;
        packet.stream = &s;
        packet.timestamp = t;
        packet.offset = at;
        packet.payload_size = static_cast<std::size_t>(body_size) - kPacketHead;
        packet.payload_offset_ = with_payload ? kPacketHead : packet.body_.size();
        position_ = next_record;
        ++records_;
        return true;
      } else if (kind == kEndRecord) {
        const std::uint8_t reason = r.u8();
        r.expect_end();
        if (reason > static_cast<std::uint8_t>(CloseReason::kFailed))
          return fail(RecordingEnd::kDamaged, fmt::format("'{}' has an end record with unknown reason {} at byte {}", name_, reason, at));
        position_ = next_record;
        ++records_;
        end_reason_ = static_cast<CloseReason>(reason);
        return fail(RecordingEnd::kEndRecord, position_ == size_ ? std::string()
                                                                 : fmt::format("'{}' has {} bytes after its end record; they were ignored",
                                                                               name_, size_ - position_));
      } else {
        ++unknown_;
      }
    } catch (const SerializationError& e) {
      return fail(RecordingEnd::kDamaged, fmt::format("'{}' has a malformed record at byte {}: {}", name_, at, e.what()));
    }
    position_ = next_record;
    ++records_;
  }
  return false;
}

}  // namespace percept
