// Input synchronization policies (in the spirit of ROS 2 message_filters): small classes that decide,
// from each input's queue and how far that input is known to be complete, which packets form the
// next input set. The executor and the node code never change when the policy does.
//
//   exact    every timestamp present on any input, once all inputs are complete up to it; the
//            inputs without a packet at that timestamp are empty in the set (the default)
//   nearest  one set per packet of the primary input; every other input contributes its packet
//            nearest in time within ±tolerance (ties go to the earlier one), or nothing
//   latest   one set per packet of the primary input; every other input contributes its latest
//            packet at or before that timestamp (zero-order hold), or nothing before its first
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "percept/packet.hpp"

namespace percept {

// What a policy sees of one input.
struct InputQueue {
  std::deque<Packet> queue;                   // delivered and not yet consumed, oldest first
  Timestamp complete_before = kTimestampMin;  // every packet stamped before this has been delivered
  Packet held;                                // the latest consumed packet (latest and nearest policies)
};

struct InputSet {
  Timestamp timestamp = 0;
  std::vector<Packet> packets;  // one per input, possibly empty
};

class SyncPolicy {
 public:
  virtual ~SyncPolicy() = default;
  // The next complete input set, consuming what it uses; nullopt when it must wait.
  virtual std::optional<InputSet> next(std::vector<InputQueue>& inputs) = 0;
  // True when no further input set can ever form (the driving inputs have ended and are empty).
  virtual bool exhausted(const std::vector<InputQueue>& inputs) const = 0;
  virtual std::string describe() const = 0;
};

struct SyncSpec {
  std::string policy = "exact";  // exact, nearest, latest
  Timestamp tolerance = 0;       // nearest only
  int primary = 0;               // nearest and latest: index of the driving input
};

std::unique_ptr<SyncPolicy> make_sync_policy(const SyncSpec& spec);
inline const std::vector<std::string>& sync_policy_names() {
  static const std::vector<std::string> names{"exact", "nearest", "latest"};
  return names;
}

}  // namespace percept
