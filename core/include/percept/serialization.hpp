// Stable binary forms of messages, for recordings (percept/recording.hpp). A message type that can be
// recorded has a Serializer: a format version and two functions that write and read its payload as
// explicit little-endian bytes (docs/recording-format.md lists the layout of every standard type).
//
// Versions. A reader understands every version of its type up to its own, so old recordings stay
// readable: a change of layout adds a version and keeps reading the old ones; what an existing version
// means is never edited (tests/recording/test_golden_bytes.cpp pins every standard type's bytes).
//
// The core registers the standard message types. A plugin registers its own, by MessageType name,
// in the library that defines the type (the registration runs when the library is loaded):
//
//   PERCEPT_REGISTER_SERIALIZER(Loudness, 1,
//       [](const Loudness& m, ByteWriter& w) { w.f64(m.db); w.string(m.label); },
//       [](ByteReader& r, std::uint32_t /*version*/) { return Loudness{r.f64(), r.string()}; });
//
// A braced initializer reads its fields left to right; function arguments have no such order, so
// never read two fields as arguments of one call.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "percept/packet.hpp"

namespace percept {

// A payload that cannot be written or read: no serializer for its type, a newer format version than
// this build reads, or bytes that do not parse.
class SerializationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Appends values to a byte string, little-endian whatever the host.
class ByteWriter {
 public:
  explicit ByteWriter(std::string& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v);
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void u64(std::uint64_t v);
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f32(float v);   // IEEE 754 binary32 bits
  void f64(double v);  // IEEE 754 binary64 bits
  void boolean(bool v) { u8(v ? 1 : 0); }
  // A u32 element count; throws SerializationError beyond 2^32 - 1.
  void count(std::size_t n);
  void string(std::string_view s);                    // count, then the bytes
  void optional_f64(const std::optional<double>& v);  // u8 0 (absent) or 1 then the value
  void f32_array(std::span<const float> values);      // count, then the elements
  void f64_array(std::span<const double> values);
  void u8_array(std::span<const std::uint8_t> values);
  void bytes(const void* data, std::size_t n);  // n bytes as they are (the caller fixes their order)

 private:
  std::string& out_;
};

// Reads what ByteWriter wrote. Every read past the end, and every count larger than what is left,
// throws SerializationError, so damaged bytes never make it read out of bounds or allocate more than
// the input holds.
class ByteReader {
 public:
  explicit ByteReader(std::string_view data) : data_(data) {}

  std::uint8_t u8();
  std::uint32_t u32();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::uint64_t u64();
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  float f32();
  double f64();
  bool boolean();  // throws unless the byte is 0 or 1
  // A u32 element count whose elements take at least `min_element_bytes` each: checked against what
  // is left before anything is allocated.
  std::size_t count(std::size_t min_element_bytes);
  std::string string();
  std::optional<double> optional_f64();
  std::vector<float> f32_array();
  std::vector<double> f64_array();
  std::vector<std::uint8_t> u8_array();
  std::string_view bytes(std::size_t n);

  std::size_t remaining() const { return data_.size() - position_; }
  std::size_t position() const { return position_; }
  // Throws unless every byte was read: a payload with bytes left over is not the format it claims.
  void expect_end() const;

 private:
  const char* take(std::size_t n);
  std::string_view data_;
  std::size_t position_ = 0;
};

// How one message type is written and read.
struct Serializer {
  std::string type;           // MessageType::name
  std::uint32_t version = 1;  // what write() produces; read() accepts every version from 1 to this
  std::function<void(const Packet& packet, ByteWriter& w)> write;
  std::function<Packet(Timestamp t, ByteReader& r, std::uint32_t version)> read;
};

// Registers a serializer for its type, for the life of the process. Returns false, and changes
// nothing, when the type already has one (the first registration wins, the standard types included).
bool register_serializer(Serializer serializer);
// The serializer of `type`, or nullptr. The pointer stays valid for the life of the process.
const Serializer* find_serializer(std::string_view type);
std::vector<std::string> serializable_types();  // sorted

// The payload of `packet` in the current format version of its type.
std::string serialize(const Packet& packet);
// A packet of `type` stamped `t`, from a payload written in format `version` of that type. Throws
// SerializationError naming the type when there is no serializer, the version is 0 or newer than this
// build reads, or the bytes do not parse or are not all used.
Packet deserialize(std::string_view type, std::uint32_t version, Timestamp t, std::string_view bytes);

// A Serializer for T from typed functions; read returns T by value.
template <class T>
Serializer make_serializer(std::uint32_t version, std::function<void(const T&, ByteWriter&)> write,
                           std::function<T(ByteReader&, std::uint32_t version)> read) {
  Serializer s;
  s.type = message_type<T>().name;
  s.version = version;
  s.write = [write = std::move(write)](const Packet& p, ByteWriter& w) { write(p.get<T>(), w); };
  s.read = [read = std::move(read)](Timestamp t, ByteReader& r, std::uint32_t v) { return Packet::make<T>(t, read(r, v)); };
  return s;
}

template <class T>
bool register_serializer(std::uint32_t version, std::function<void(const T&, ByteWriter&)> write,
                         std::function<T(ByteReader&, std::uint32_t version)> read) {
  return register_serializer(make_serializer<T>(version, std::move(write), std::move(read)));
}

}  // namespace percept

#define PERCEPT_SERIALIZER_CONCAT_INNER(a, b) a##b
#define PERCEPT_SERIALIZER_CONCAT(a, b) PERCEPT_SERIALIZER_CONCAT_INNER(a, b)
// Registers a serializer for message type T when its library is loaded: the version, then the write
// function (const T&, ByteWriter&) and the read function (ByteReader&, std::uint32_t version) -> T.
#define PERCEPT_REGISTER_SERIALIZER(T, VERSION, ...)                                                       \
  [[maybe_unused]] static const bool PERCEPT_SERIALIZER_CONCAT(percept_serializer_registered_, __LINE__) = \
      ::percept::register_serializer<T>(VERSION, __VA_ARGS__)
