// Tracked objects with persistent ids (MOTChallenge: ids are positive integers).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "percept/message_type.hpp"
#include "percept/messages/detections.hpp"

namespace percept {

// Where a tracked object stands, in metres on the floor of the room frame (conventions.md), for
// trackers that know it (a ceiling-camera filter with a calibration); the floor-distance matching
// rule of CLEAR MOT compares these against the ground truth's floor points.
struct FloorPosition {
  double x = 0, y = 0;
};

struct Track {
  Track() = default;
  Track(int id_, Box box_, double confidence_, std::optional<FloorPosition> floor_ = std::nullopt)
      : id(id_), box(box_), confidence(confidence_), floor(floor_) {}

  int id = 0;
  Box box;
  double confidence = 0.0;
  std::optional<FloorPosition> floor;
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
      constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
      w.field("floor_x", t.floor ? t.floor->x : kUnknown);
      w.field("floor_y", t.floor ? t.floor->y : kUnknown);
    }
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Tracks, "Tracks", "tracked boxes with ids and confidences");
