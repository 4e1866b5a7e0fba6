// A Packet is a timestamp plus an immutable, shared payload. Copying a packet copies a pointer, never
// the payload; every consumer sees the same const object. Timestamps are strictly increasing on
// each stream (the executor checks this and fails the run naming the node and port otherwise).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "percept/message_type.hpp"
#include "percept/time.hpp"

namespace percept {

class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet make(Timestamp t, T value) {
    return Packet(t, std::make_shared<const T>(std::move(value)), &message_type<T>());
  }
  template <class T>
  static Packet share(Timestamp t, std::shared_ptr<const T> value) {
    return Packet(t, std::move(value), &message_type<T>());
  }

  bool empty() const { return data_ == nullptr; }
  Timestamp timestamp() const { return timestamp_; }
  const MessageType& type() const { return *type_; }
  const void* raw() const { return data_.get(); }

  // The payload as T; throws std::logic_error naming both types if it is something else.
  template <class T>
  const T& get() const {
    check_type(message_type<T>());
    return *static_cast<const T*>(data_.get());
  }
  template <class T>
  bool holds() const {
    return data_ && is_type(message_type<T>());
  }

  // The same payload at another timestamp (tee, throttle, resampling): no copy.
  Packet at(Timestamp t) const {
    Packet p = *this;
    p.timestamp_ = t;
    return p;
  }

  // Steady-clock time (ns) at which the source packet this one derives from was emitted; set by the
  // runtime for latency measurements, kTimestampMin until then. Never part of any output.
  Timestamp origin() const { return origin_; }
  Packet with_origin(Timestamp wall_ns) const {
    Packet p = *this;
    p.origin_ = wall_ns;
    return p;
  }

 private:
  Packet(Timestamp t, std::shared_ptr<const void> data, const MessageType* type) : timestamp_(t), data_(std::move(data)), type_(type) {}
  bool is_type(const MessageType& expected) const;
  void check_type(const MessageType& expected) const;

  Timestamp timestamp_ = 0;
  Timestamp origin_ = kTimestampMin;
  std::shared_ptr<const void> data_;
  const MessageType* type_ = nullptr;
};

}  // namespace percept
