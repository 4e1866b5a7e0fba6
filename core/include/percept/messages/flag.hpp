// A boolean state that holds from its timestamp on: voice activity, motion, "head moving".
#pragma once

#include "percept/message_type.hpp"

namespace percept {

struct Flag {
  bool value = false;

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("value", value);
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Flag, "Flag", "a boolean state (voice activity, motion, ...)");
