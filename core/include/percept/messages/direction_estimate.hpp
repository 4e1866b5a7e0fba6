// A direction of arrival in the head frame (conventions.md: 0° right, 90° ahead, 180° left), with
// the head pan it was measured at and, when that pan is known, the body-frame azimuth.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "percept/angles.hpp"
#include "percept/message_type.hpp"

namespace percept {

struct DirectionEstimate {
  double azimuth_head_deg = 90.0;
  std::optional<double> elevation_head_deg;
  double confidence = 0.0;                 // 0..1
  std::optional<double> head_pan_deg;      // the pan the estimate was made at
  std::optional<double> azimuth_body_deg;  // head azimuth + pan, wrapped to (−180°, 180°]
  std::string evidence = "audio";          // audio, vision, both, none

  void set_head_pan(double pan_deg) {
    head_pan_deg = pan_deg;
    azimuth_body_deg = wrap_deg(azimuth_head_deg + pan_deg);
  }

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("azimuth_head_deg", azimuth_head_deg);
    w.field("azimuth_body_deg", azimuth_body_deg.value_or(NAN));
    w.field("confidence", confidence);
    w.field("evidence", evidence);
    w.field("elevation_head_deg", elevation_head_deg.value_or(NAN));
    w.field("head_pan_deg", head_pan_deg.value_or(NAN));
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::DirectionEstimate, "DirectionEstimate",
                     "head-frame azimuth/elevation, confidence, head pan and body-frame azimuth");
