// Commands to actuators. A head command is an absolute target (conventions.md: stopping means
// holding the current pan); a base command is a velocity.
#pragma once

#include "percept/message_type.hpp"

namespace percept {

struct HeadCommand {
  double pan_deg = 0.0;  // positive turns the head left
  double tilt_deg = 0.0;
  double max_rate_deg_s = 90.0;

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("pan_deg", pan_deg);
    w.field("tilt_deg", tilt_deg);
    w.field("max_rate_deg_s", max_rate_deg_s);
  }
};

struct BaseVelocity {
  double speed = 0.0;      // forward, m/s (pixels/s in image-frame simulations)
  double turn_rate = 0.0;  // rad/s, positive turns left

  void describe(FieldWriter& w) const {
    w.begin_record();
    w.field("speed", speed);
    w.field("turn_rate", turn_rate);
  }
};

}  // namespace percept

PERCEPT_MESSAGE_TYPE(percept::HeadCommand, "HeadCommand", "absolute head pan/tilt target with a rate limit");
PERCEPT_MESSAGE_TYPE(percept::BaseVelocity, "BaseVelocity", "forward speed and turn rate of a mobile base");
