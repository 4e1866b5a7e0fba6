#include "percept/serialization.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include "standard_serializers.hpp"

namespace percept {

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559, "the formats store IEEE 754 floats");

void ByteWriter::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}

void ByteWriter::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
}

void ByteWriter::f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
void ByteWriter::f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }

void ByteWriter::count(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw SerializationError(fmt::format("{} elements do not fit a u32 count", n));
  u32(static_cast<std::uint32_t>(n));
}

void ByteWriter::string(std::string_view s) {
  count(s.size());
  out_.append(s);
}

void ByteWriter::optional_f64(const std::optional<double>& v) {
  boolean(v.has_value());
  if (v) f64(*v);
}

void ByteWriter::f32_array(std::span<const float> values) {
  count(values.size());
  if constexpr (std::endian::native == std::endian::little) {
    bytes(values.data(), values.size_bytes());
  } else {
    for (float v : values) f32(v);
  }
}

void ByteWriter::f64_array(std::span<const double> values) {
  count(values.size());
  if constexpr (std::endian::native == std::endian::little) {
    bytes(values.data(), values.size_bytes());
  } else {
    for (double v : values) f64(v);
  }
}

void ByteWriter::u8_array(std::span<const std::uint8_t> values) {
  count(values.size());
  bytes(values.data(), values.size());
}

void ByteWriter::bytes(const void* data, std::size_t n) {
  if (n > 0) out_.append(static_cast<const char*>(data), n);
}

const char* ByteReader::take(std::size_t n) {
  if (n > remaining())
    throw SerializationError(fmt::format("the payload ends after {} bytes, {} more were expected at byte {}", data_.size(), n, position_));
  const char* p = data_.data() + position_;
  position_ += n;
  return p;
}

std::uint8_t ByteReader::u8() { return static_cast<std::uint8_t>(*take(1)); }

std::uint32_t ByteReader::u32() {
  const auto* p = reinterpret_cast<const unsigned char*>(take(4));
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

std::uint64_t ByteReader::u64() {
  const auto* p = reinterpret_cast<const unsigned char*>(take(8));
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

float ByteReader::f32() { return std::bit_cast<float>(u32()); }
double ByteReader::f64() { return std::bit_cast<double>(u64()); }

bool ByteReader::boolean() {
  const std::size_t at = position_;
  const std::uint8_t v = u8();
  if (v > 1) throw SerializationError(fmt::format("byte {} is {}, not a boolean (0 or 1)", at, v));
  return v == 1;
}

std::size_t ByteReader::count(std::size_t min_element_bytes) {
  const std::size_t at = position_;
  const std::size_t n = u32();
  if (min_element_bytes > 0 && n > remaining() / min_element_bytes)
    throw SerializationError(
        fmt::format("byte {} counts {} elements of at least {} bytes, but only {} bytes are left", at, n, min_element_bytes, remaining()));
  return n;
}

std::string ByteReader::string() {
  const std::size_t n = count(1);
  return std::string(bytes(n));
}

std::optional<double> ByteReader::optional_f64() {
  if (!boolean()) return std::nullopt;
  return f64();
}

std::vector<float> ByteReader::f32_array() {
  std::vector<float> out(count(4));
  if constexpr (std::endian::native == std::endian::little) {
    if (!out.empty()) std::memcpy(out.data(), take(out.size() * 4), out.size() * 4);
  } else {
    for (float& v : out) v = f32();
  }
  return out;
}

std::vector<double> ByteReader::f64_array() {
  std::vector<double> out(count(8));
  if constexpr (std::endian::native == std::endian::little) {
    if (!out.empty()) std::memcpy(out.data(), take(out.size() * 8), out.size() * 8);
  } else {
    for (double& v : out) v = f64();
  }
  return out;
}

std::vector<std::uint8_t> ByteReader::u8_array() {
  const std::size_t n = count(1);
  const auto* p = reinterpret_cast<const std::uint8_t*>(take(n));
  return std::vector<std::uint8_t>(p, p + n);
}

std::string_view ByteReader::bytes(std::size_t n) { return std::string_view(take(n), n); }

void ByteReader::expect_end() const {
  if (remaining() != 0) throw SerializationError(fmt::format("{} bytes are left over after byte {}", remaining(), position_));
}

namespace {

// Entries are never removed, so the pointers find_serializer() hands out stay valid.
struct SerializerTable {
  std::mutex mutex;
  std::map<std::string, std::unique_ptr<Serializer>, std::less<>> by_type;

  SerializerTable() {
    for (auto& s : standard_serializers()) {
      std::string type = s.type;  // s is moved from below, maybe before the key is built
      by_type.emplace(std::move(type), std::make_unique<Serializer>(std::move(s)));
    }
  }
};

SerializerTable& table() {
  static SerializerTable* t = new SerializerTable();  // never destroyed: plugins may register during exit
  return *t;
}

}  // namespace

bool register_serializer(Serializer serializer) {
  if (serializer.type.empty() || serializer.version == 0 || !serializer.write || !serializer.read) return false;
  SerializerTable& t = table();
  std::lock_guard<std::mutex> lock(t.mutex);
  if (t.by_type.count(serializer.type)) return false;
  std::string type = serializer.type;
  t.by_type.emplace(std::move(type), std::make_unique<Serializer>(std::move(serializer)));
  return true;
}

const Serializer* find_serializer(std::string_view type) {
  SerializerTable& t = table();
  std::lock_guard<std::mutex> lock(t.mutex);
  auto it = t.by_type.find(type);
  return it == t.by_type.end() ? nullptr : it->second.get();
}

std::vector<std::string> serializable_types() {
  SerializerTable& t = table();
  std::lock_guard<std::mutex> lock(t.mutex);
  std::vector<std::string> out;
  for (const auto& [type, s] : t.by_type) out.push_back(type);
  return out;
}

std::string serialize(const Packet& packet) {
  if (packet.empty()) throw SerializationError("cannot serialize an empty packet");
  const Serializer* s = find_serializer(packet.type().name);
  if (s == nullptr)
    throw SerializationError(
        fmt::format("message type {} has no serializer; the library defining it must register one with "
                    "PERCEPT_REGISTER_SERIALIZER (percept/serialization.hpp)",
                    packet.type().name));
  std::string out;
  ByteWriter w(out);
  s->write(packet, w);
  return out;
}

Packet deserialize(std::string_view type, std::uint32_t version, Timestamp t, std::string_view bytes) {
  const Serializer* s = find_serializer(type);
  if (s == nullptr)
    throw SerializationError(
        fmt::format("message type {} has no serializer here: load the plugin library that defines it (PERCEPT_PLUGIN_PATH)", type));
  if (version == 0 || version > s->version)
    throw SerializationError(fmt::format("{} payload in format version {}, this build reads versions 1 to {}{}", type, version, s->version,
                                         version > s->version ? ": it was written by a newer Percept" : ""));
  ByteReader r(bytes);
  try {
    Packet p = s->read(t, r, version);
    r.expect_end();
    return p;
  } catch (const std::exception& e) {  // cv::Exception and std::bad_alloc too: the bytes are the cause
    throw SerializationError(fmt::format("{} payload (format version {}, {} bytes): {}", type, version, bytes.size(), e.what()));
  }
}

}  // namespace percept
