// One row of a recording's ground truth (truth.csv, conventions.md "Recording folders"), stamped at
// its `t`: where the target speaker is in the head frame, whether they speak, whether the head
// camera sees them, and the head pan. A missing value is unknown (an empty cell), never a guess:
// audio-only recordings leave in_view unknown. Trainers and evaluation read it through
// `truth_source`; the simulator writes it.
#pragma once

#include <cmath>
#include <optional>

#include "percept/message_type.hpp"

namespace percept {

struct TruthRow {
  std::optional<double> speaker_azimuth_head_deg;    // 0° right, 90° ahead, 180° left
  std::optional<double> speaker_elevation_head_deg;  // above the microphones' plane
  std::optional<double> speaker_azimuth_body_deg;    // head azimuth + pan, wrapped to (−180°, 180°]
  std::optional<bool> speaking;
  std::optional<bool> in_view;
  std::optional<double> head_pan_deg;  // positive: turned to the left

  // The columns of truth.csv after `t`, in order; a CSV sink of this type writes the same table.
  void describe(FieldWriter& w) const {
    auto flag = [](const std::optional<bool>& b) { return b ? (*b ? 1.0 : 0.0) : NAN; };
    w.begin_record();
    w.field("speaker_azimuth_head_deg", speaker_azimuth_head_deg.value_or(NAN));
    w.field("speaker_elevation_head_deg", speaker_elevation_head_deg.value_or(NAN));
    w.field("speaker_azimuth_body_deg", speaker_azimuth_body_deg.value_or(NAN));
    w.field("speaking", flag(speaking));
    w.field("in_view", flag(in_view));
    w.field("head_pan_deg", head_pan_deg.value_or(NAN));
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::TruthRow, "TruthRow",
                     "one truth.csv row: target speaker azimuth/elevation (head frame), body azimuth, speaking, in view, head pan");
