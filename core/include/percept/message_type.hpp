// Message types: every payload carried by a Packet has a MessageType descriptor with a stable name
// (used for port type checking across plugin libraries) and a field description that the generic
// CSV and JSON-lines sinks use. Plugins may define their own message types the same way.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace percept {

// Receives a message's fields, one record at a time. A message that is a list (detections, tracks,
// particles) writes one record per element; a plain message writes one record.
class FieldWriter {
 public:
  virtual ~FieldWriter() = default;
  virtual void begin_record() = 0;
  virtual void field(std::string_view name, double value) = 0;
  virtual void field(std::string_view name, std::int64_t value) = 0;
  virtual void field(std::string_view name, bool value) = 0;
  virtual void field(std::string_view name, std::string_view value) = 0;
  // A fixed-length vector; CSV writes columns name_0 … name_{n-1}.
  virtual void field(std::string_view name, std::span<const double> values) = 0;
  void field(std::string_view name, int value) { field(name, static_cast<std::int64_t>(value)); }
  void field(std::string_view name, const char* value) { field(name, std::string_view(value)); }
};

struct MessageType {
  std::string name;  // stable, e.g. "AudioFrame"; port types match on it
  std::string doc;
  // Writes the fields of a payload of this type; empty when the type has no text form.
  std::function<void(const void* payload, FieldWriter&)> write_fields;
  bool is_list = false;  // one record per element (detections, tracks, particles)
};

// The descriptor of a C++ payload type. Specialize through PERCEPT_MESSAGE_TYPE.
template <class T>
struct MessageTraits;

// A port that accepts any message type (tee, throttle, the generic sinks).
struct AnyMessage {};
template <>
struct MessageTraits<AnyMessage> {
  static const MessageType& type();
};

template <class T>
constexpr bool is_list_message() {
  return requires { T::kIsList; };
}

template <class T>
const MessageType& message_type() {
  return MessageTraits<T>::type();
}

}  // namespace percept

// Declares T as a message type named NAME; T must have `void describe(percept::FieldWriter&) const`
// and, when it is a list of records, `static constexpr bool kIsList = true;`.
#define PERCEPT_MESSAGE_TYPE(T, NAME, DOC)                                                                                \
  template <>                                                                                                             \
  struct percept::MessageTraits<T> {                                                                                      \
    static const ::percept::MessageType& type() {                                                                         \
      static const ::percept::MessageType descriptor{                                                                     \
          NAME, DOC, [](const void* payload, ::percept::FieldWriter& w) { static_cast<const T*>(payload)->describe(w); }, \
          ::percept::is_list_message<T>()};                                                                               \
      return descriptor;                                                                                                  \
    }                                                                                                                     \
  }
