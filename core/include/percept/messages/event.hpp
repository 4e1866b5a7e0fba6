// A named happening (task state changes, "speaker lost", ...), with free-text detail.
#pragma once

#include <string>

#include "percept/message_type.hpp"

namespace percept {

struct Event {
  std::string name;
  std::string detail;

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("name", name);
    w.field("detail", detail);
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Event, "Event", "a named event with detail text");
