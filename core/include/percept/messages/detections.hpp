// Boxes found in one image (pixels, top-left origin), with scores and labels, and the size of that
// image: a box means nothing to a camera model calibrated for another resolution, so consumers that
// map boxes to directions check it.
#pragma once

#include <string>
#include <vector>

#include "percept/message_type.hpp"

namespace percept {

struct Box {
  double x = 0, y = 0, width = 0, height = 0;
};

struct Detection {
  Box box;
  double score = 0.0;
  std::string label;
};

struct Detections {
  static constexpr bool kIsList = true;
  std::vector<Detection> items;
  int image_width = 0, image_height = 0;  // pixels; 0 × 0: the producer did not say

  void describe(FieldWriter& w) const {
    for (const auto& d : items) {
      w.begin_record();
      w.field("x", d.box.x);
      w.field("y", d.box.y);
      w.field("width", d.box.width);
      w.field("height", d.box.height);
      w.field("score", d.score);
      w.field("label", d.label);
    }
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::Detections, "Detections", "boxes with scores and labels");
