// Tracked objects with persistent ids (MOTChallenge: ids are positive integers).
#pragma once

#include <vector>

#include "percept/message_type.hpp"
#include "percept/messages/detections.hpp"

namespace percept {

struct Track {
  int id = 0;
  Box box;
  double confidence = 0.0;
};

struct Tracks {
  static constexpr bool kIsList = true;
  std::vector<Track> items;

  void describe(FieldWriter& w) const {
    for (const auto& t : items) {
      w.begin_record();
      w.field("id", t.id);
      w.field("x", t.box.x);
      w.field("y", t.box.y);
      w.field("width", t.box.width);
      w.field("height", t.box.height);
      w.field("confidence", t.confidence);
    }
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Tracks, "Tracks", "tracked boxes with ids and confidences");
