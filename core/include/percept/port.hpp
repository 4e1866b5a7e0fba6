// Typed ports. A node declares them as constants and uses the same constants to read and write:
//
//   static constexpr Input<AudioFrame> kAudio{"audio", "frames from the microphones"};
//   static constexpr Output<DirectionEstimate> kDirection{"direction", "one estimate per frame"};
//
// Ports of type AnyMessage accept every message type (tee, throttle, the generic sinks).
#pragma once

#include <functional>
#include <string>

#include "percept/message_type.hpp"
#include "percept/packet.hpp"

namespace percept {

template <class T>
struct Input {
  const char* name;
  const char* doc = "";
};

template <class T>
struct Output {
  const char* name;
  const char* doc = "";
};

struct PortSpec {
  std::string name;
  std::string type;  // MessageType::name, or "Any"
  std::string doc;
  bool optional = false;     // inputs: may be left unconnected
  std::string type_follows;  // outputs: carries the type of this input (for Any outputs)
  // Inputs on a back-edge: the value seen before the first packet arrives (conventions.md).
  std::function<Packet()> initial;
};

inline constexpr const char* kAnyType = "Any";

}  // namespace percept
