// Small definitions of the SDK headers: time formatting, packet type checks, contract look-ups.
#include <fmt/format.h>

#include "percept/message_type.hpp"
#include "percept/node.hpp"
#include "percept/packet.hpp"
#include "percept/time.hpp"

namespace percept {

std::string format_seconds(Timestamp t) {
  const bool negative = t < 0;
  const auto magnitude = negative ? -static_cast<unsigned long long>(t) : static_cast<unsigned long long>(t);
  std::string fraction = fmt::format("{:09d}", magnitude % 1'000'000'000ULL);
  while (!fraction.empty() && fraction.back() == '0') fraction.pop_back();
  std::string out = fmt::format("{}{}", negative ? "-" : "", magnitude / 1'000'000'000ULL);
  if (!fraction.empty()) out += "." + fraction;
  return out;
}

const MessageType& MessageTraits<AnyMessage>::type() {
  static const MessageType any{kAnyType, "any message type", {}};
  return any;
}

// Types are compared by name: each plugin library has its own copy of a descriptor.
bool Packet::is_type(const MessageType& expected) const { return type_ == &expected || (type_ != nullptr && type_->name == expected.name); }

void Packet::check_type(const MessageType& expected) const {
  if (data_ == nullptr) throw std::logic_error("read of an empty packet as " + expected.name);
  if (!is_type(expected)) throw std::logic_error("packet holds " + type_->name + ", read as " + expected.name);
}

std::string Context::missing_input_message(std::string_view port) const {
  return fmt::format(
      "input '{}' has no packet at t = {} s, and this node needs one in every input set. Under the default sync (exact) every input "
      "must carry a packet at each timestamp: stamp the upstream streams alike, or give the node `sync: {{policy: nearest, tolerance: "
      "...}}` or `sync: {{policy: latest, primary: ...}}`",
      port, format_seconds(timestamp()));
}

std::string Context::wrong_type_message(std::string_view port, std::string_view got, std::string_view expected) const {
  return fmt::format(
      "input '{}' received a {} at t = {} s, but it takes {}: an untyped output (a player's out<N>) is connected to it; connect "
      "the stream recorded as {} (`percept info RECORDING` lists each stream's type), or give the player's `types:` the type it "
      "must hold",
      port, got, format_seconds(timestamp()), expected, expected);
}

namespace {
template <class Specs>
auto find_named(const Specs& specs, std::string_view name) -> decltype(&specs.front()) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}
}  // namespace

const PortSpec* NodeContract::find_input(std::string_view name) const { return find_named(inputs_, name); }
const PortSpec* NodeContract::find_output(std::string_view name) const { return find_named(outputs_, name); }
const ParamSpec* NodeContract::find_param(std::string_view name) const { return find_named(params_, name); }

}  // namespace percept
